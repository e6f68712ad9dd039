#!/bin/bash
# docs/findings.md "Deinterleaved taps (#31)": Table 1 at 1024×768 with every configuration also
# deinterleaved in the same rounds (k = 11, 21, both layouts, the full forms and the cross forms),
# then the trade-off at 512×384 on the default scene and the interior with every configuration
# also deinterleaved. From the repository's root:
#   cargo build --release && tools/quiet.sh bash docs/results/lavapipe/deinterleave/run.sh
set -euo pipefail
SEPAO=${SEPAO:-target/release/sepao}
OUT=docs/results/lavapipe/deinterleave
"$SEPAO" table1 --quiet --sizes 11,21 --variants full,cross-polar,cross-naive --deinterleave --out "$OUT/table1" > /dev/null
trade() { local dir=$1; shift; echo "== $dir"; /usr/bin/time -f "$dir: %e s" "$SEPAO" tradeoff --quiet --sizes 11,21 --deinterleave --rounds 3 --error-frames 4 "$@" --out "$OUT/$dir" > /dev/null; }
trade default
trade interior --scene interior
