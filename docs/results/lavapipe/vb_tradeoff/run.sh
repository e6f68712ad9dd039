#!/bin/bash
# docs/findings.md "Visibility bitmask AO (#30)": vb beside GTAO against the four references, on
# the default scene and the interior, k = 5, 11, 21 (interior 11, 21), 256×192, vb at bevy's
# T = 0.25 and (default scene) at T = 0.5 R, the depth truth's shell. From the repository's root:
#   cargo build --release && tools/quiet.sh bash docs/results/lavapipe/vb_tradeoff/run.sh
# The stored reports were written before a report recorded T: it was added to their tradeoff.json
# from the settings below, and their tradeoff.md rewritten from it (sepao tradeoff --from).
set -euo pipefail
SEPAO=${SEPAO:-target/release/sepao}
OUT=docs/results/lavapipe/vb_tradeoff
run() { local dir=$1; shift; echo "== $dir"; /usr/bin/time -f "$dir: %e s" "$SEPAO" tradeoff --quiet --width 256 --height 192 --techniques gtao,vb --rounds 3 --error-frames 4 "$@" --out "$OUT/$dir" > /dev/null; }
run default_T0.25 --sizes 5,11,21 --thickness 0.25
run default_T0.5 --sizes 5,11,21 --thickness 0.5
run interior_T0.25 --scene interior --sizes 11,21 --thickness 0.25
# at equal samples a pixel: the presets (every technique and variant at the k its preset maps it to)
run default_presets --presets low,medium,high,ultra --thickness 0.25
