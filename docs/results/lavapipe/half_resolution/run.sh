#!/bin/bash
# docs/findings.md "Half resolution (#31)": the AO at --ao-scale 1/2 against full resolution.
# Table 1 at 1024×768 (k = 11, 21, the full forms and the cross forms, both scales in the same
# rounds), then the trade-off at 512×384 on the default scene and the interior (every technique ×
# variant, k = 11, 21, both scales; the errors against full-resolution `full`, at and off edges),
# and the controls: the bilinear upsample, and the farthest and checker downsample rules. From the
# repository's root:
#   cargo build --release && tools/quiet.sh bash docs/results/lavapipe/half_resolution/run.sh
set -euo pipefail
SEPAO=${SEPAO:-target/release/sepao}
OUT=docs/results/lavapipe/half_resolution
"$SEPAO" table1 --quiet --sizes 11,21 --layouts world --variants full,cross-polar,cross-naive --ao-scales 1,1/2 --out "$OUT/table1" > /dev/null
trade() { local dir=$1; shift; echo "== $dir"; /usr/bin/time -f "$dir: %e s" "$SEPAO" tradeoff --quiet --sizes 11,21 --ao-scales 1,1/2 --rounds 3 --error-frames 4 "$@" --out "$OUT/$dir" > /dev/null; }
trade default
trade interior --scene interior
trade default_bilinear --techniques crytek,gtao --upsample bilinear
trade interior_bilinear --scene interior --techniques crytek,gtao --upsample bilinear
trade default_farthest --techniques crytek,gtao --downsample farthest
trade default_checker --techniques crytek,gtao --downsample checker
