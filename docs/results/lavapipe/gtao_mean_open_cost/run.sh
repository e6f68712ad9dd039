#!/bin/bash
# docs/findings.md "Visibility bitmask AO (#30)": what dividing a GTAO line by D(P) costs. Two
# binaries cannot share interleaved rounds, so the one before the change (BEFORE, built from
# commit 36c1186) and the one after (AFTER) run table1 in turn, three times each, on GTAO's
# line forms (the star is unchanged), world layout, 1024×768. From the repository's root:
#   tools/quiet.sh bash docs/results/lavapipe/gtao_mean_open_cost/run.sh
set -euo pipefail
BEFORE=${BEFORE:?the sepao binary of commit 36c1186}
AFTER=${AFTER:-target/release/sepao}
OUT=docs/results/lavapipe/gtao_mean_open_cost
for i in 1 2 3; do
  for which in before after; do
    bin=$BEFORE; [ $which = after ] && bin=$AFTER
    "$bin" table1 --quiet --techniques gtao --sizes 11,21 --variants cross-naive,single-axis --layouts world \
      --rounds 3 --out "$OUT/${which}_$i" > /dev/null
  done
done
