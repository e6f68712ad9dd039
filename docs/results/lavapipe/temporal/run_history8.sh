#!/bin/bash
# The runs with a short history only (the last four of run.sh), as they were made.
set -euo pipefail
SEPAO=${SEPAO:-target/release/sepao}
OUT=docs/results/lavapipe/temporal
run() { local dir=$1; shift; echo "== $dir: sepao temporal $*"; /usr/bin/time -f "$dir: %e s" "$SEPAO" temporal --quiet "$@" --out "$OUT/$dir" > /dev/null; }
subset=(--sizes 11 --techniques crytek,vo,hbao,gtao --variants full,separable-polar,separable-naive,single-axis)
run orbit_history8 --path orbit --history 8 --sizes 11
run dolly_history8 --path dolly --history 8 --sizes 11
run orbit_history8_clamp --path orbit --history 8 --clamp "${subset[@]}"
run orbit_history8_blur_after --path orbit --history 8 --blur-order after "${subset[@]}"
