#!/bin/bash
# docs/findings.md "Visibility bitmask AO (#30)", its cost: Table 1 for GTAO and vb side by side
# in the same interleaved rounds (the default scene, 1024×768, both layouts), with the floors (the
# same taps without the estimator's maths), so the mask's arithmetic shows apart from its taps.
#   cargo build --release && tools/quiet.sh bash docs/results/lavapipe/vb_table1/run.sh
set -euo pipefail
SEPAO=${SEPAO:-target/release/sepao}
/usr/bin/time -f "table1: %e s" "$SEPAO" table1 --quiet --techniques gtao,vb --sizes 11,21 \
  --variants full,separable,cross-naive,single-axis --floors --out docs/results/lavapipe/vb_table1 > /dev/null
