#!/bin/bash
# The passes of run.sh's first set that came out slower in every after-run, timed again on their
# own: four alternations of five rounds (BEFORE=… AFTER=… tools/quiet.sh bash …/focused.sh), then
# `python3 ../restructure_ab/summarise.py focused 4` in this folder.
set -euo pipefail
OUT=docs/results/lavapipe/declared_passes_ab/focused
for n in 1 2 3 4; do
    for which in before after; do
        if [ $which = before ]; then bin=$BEFORE; else bin=$AFTER; fi
        echo "== $which run $n ($(date -u +%H:%M:%S))"
        "$bin" table1 --sizes 21 --techniques hbao,gtao --variants full,separable --layouts world --rounds 5 --quiet --out "$OUT/${which}_run$n" > /dev/null
    done
done
