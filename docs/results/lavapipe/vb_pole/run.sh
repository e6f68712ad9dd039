#!/bin/bash
# docs/findings.md "Visibility bitmask AO (#30)", the thin object: sepao tradeoff on the built-in
# pole-before-wall scene (a pole 0.1 thick, 0.3 before a wall, R = 1) for HBAO, GTAO and vb at
# k = 11 and 21, vb's thickness T swept (0.1 is the pole's own). From the repository's root:
#   cargo build --release && tools/quiet.sh bash docs/results/lavapipe/vb_pole/run.sh
# The stored reports were written before a report recorded T: it was added to their tradeoff.json
# from the settings below, and their tradeoff.md rewritten from it (sepao tradeoff --from).
set -euo pipefail
SEPAO=${SEPAO:-target/release/sepao}
OUT=docs/results/lavapipe/vb_pole
for t in 0.05 0.1 0.25 0.5 1.0; do
  echo "== T = $t"
  /usr/bin/time -f "T $t: %e s" "$SEPAO" tradeoff --quiet --scene pole-before-wall --width 256 --height 192 --sizes 11,21 \
    --techniques hbao,gtao,vb --thickness "$t" --rounds 3 --error-frames 4 --out "$OUT/T$t" > /dev/null
done
