#!/bin/bash
# The stored runs of docs/findings.md's "Accuracy across frames", from the repository's root:
#   cargo build --release && tools/quiet.sh bash docs/results/lavapipe/temporal/run.sh
# (any sepao binary: SEPAO=path/to/sepao). 256×192, default scene, R = 1; each run's
# temporal.md states its settings. Every run keeps the bilateral blur these runs were first made
# with (before the separable blur became the default), so their errors are those of the first
# runs; the taps read the r32f depth image (the default; the same AO as the G-buffer taps').
# Run it with nothing else on the machine: the times are medians of each configuration's frames,
# not interleaved with the others. Every run keeps the classic accumulator these runs were made
# with (`--classic`: bilinear history, fixed rejection, one N; `--clip minmax` is their
# `--clamp`). ONLY="orbit dolly" runs only the runs named.
set -euo pipefail
SEPAO=${SEPAO:-target/release/sepao}
OUT=docs/results/lavapipe/temporal
run() { local dir=$1; shift; if [ -n "${ONLY:-}" ] && [[ " $ONLY " != *" $dir "* ]]; then return; fi; echo "== $dir: sepao temporal $*"; /usr/bin/time -f "$dir: %e s" "$SEPAO" temporal --quiet --classic --blur bilateral "$@" --out "$OUT/$dir" > /dev/null; }
run static --sizes 5,11,21
run static_no_blur --sizes 11,21 --no-blur
run orbit --path orbit --sizes 11
run dolly --path dolly --sizes 11
# the blur order and the clamp, on the orbit and the still camera
subset=(--sizes 11 --techniques crytek,vo,hbao,gtao --variants full,separable-polar,separable-naive,single-axis)
run orbit_blur_after --path orbit --blur-order after "${subset[@]}"
run orbit_clamp --path orbit --clip minmax "${subset[@]}"
run static_blur_after --blur-order after "${subset[@]}"
run static_clamp --clip minmax "${subset[@]}"
# a moving camera with a short history: N = 8
run orbit_history8 --path orbit --history 8 --sizes 11
run dolly_history8 --path dolly --history 8 --sizes 11
run orbit_history8_clamp --path orbit --history 8 --clip minmax "${subset[@]}"
run orbit_history8_blur_after --path orbit --history 8 --blur-order after "${subset[@]}"
# the built-in interior (a closed room seen from inside), still and orbiting with the short clamped history
run interior_static --scene interior --sizes 11
# (past 32 frames the orbit about a target 11 units ahead takes the camera into the hall's wall)
run interior_orbit_history8_clamp --scene interior --path orbit --history 8 --clip minmax --sizes 11 --frames 1,2,4,8,16,32
