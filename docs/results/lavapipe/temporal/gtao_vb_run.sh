#!/bin/bash
# docs/findings.md, "Accuracy across frames" and "Visibility bitmask AO (#30)": GTAO after its
# lines were divided by D(P) (slice.glsl), and vb, on the still camera without the blur, with the
# settings of run.sh's static_no_blur (256×192, default scene, R = 1, the bilateral blur's
# setting kept though the blur is off). From the repository's root:
#   cargo build --release && tools/quiet.sh bash docs/results/lavapipe/temporal/gtao_vb_run.sh
set -euo pipefail
SEPAO=${SEPAO:-target/release/sepao}
OUT=docs/results/lavapipe/temporal
/usr/bin/time -f "gtao_vb_static_no_blur: %e s" "$SEPAO" temporal --quiet --classic --blur bilateral --sizes 11,21 --no-blur \
  --techniques gtao,vb --out "$OUT/gtao_vb_static_no_blur" > /dev/null
