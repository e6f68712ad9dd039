#!/bin/bash
# Table 1 before and after #23's declared passes, overrides and reports, alternating on one machine:
#   BEFORE=path/to/old/sepao AFTER=path/to/new/sepao tools/quiet.sh bash docs/results/lavapipe/declared_passes_ab/run.sh
# then `python3 ../restructure_ab/summarise.py .` in this folder writes the comparison.
set -euo pipefail
OUT=docs/results/lavapipe/declared_passes_ab
for n in 1 2 3; do
    for which in before after; do
        if [ $which = before ]; then bin=$BEFORE; else bin=$AFTER; fi
        echo "== $which run $n ($(date -u +%H:%M:%S))"
        "$bin" table1 --sizes 11,21 --variants full,separable,cross-polar,cross-naive --layouts world --rounds 3 --quiet --out "$OUT/${which}_run$n" > /dev/null
    done
done
