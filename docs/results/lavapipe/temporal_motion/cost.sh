#!/bin/bash
# The accumulation pass's GPU time with each accumulator, side by side: VO's polar cross at
# k = 11, 256×192, 32 frames of the default scene's orbit, each accumulator in turn, five rounds
# (so that a slow spell of the machine falls on every accumulator alike); cost.py takes each
# accumulator's median over the rounds of its runs' median frame. From the repository's root:
#   cargo build --release && tools/quiet.sh bash docs/results/lavapipe/temporal_motion/cost.sh
set -euo pipefail
SEPAO=${SEPAO:-target/release/sepao}
OUT=docs/results/lavapipe/temporal_motion/cost
declare -A flags=(
  [classic]="--classic"
  [classic_history8_minmax]="--classic --history 8 --clip minmax"
  [catmull_rom]="--classic --history-filter catmull-rom"
  [variance_clip]="--classic --clip variance"
  [footprint]="--classic --rejection footprint"
  [adaptive]="--classic --blend adaptive"
  [engine]=""
  [engine_catmull_rom]="--history-filter catmull-rom"
)
for round in 1 2 3 4 5; do
  for name in classic classic_history8_minmax catmull_rom variance_clip footprint adaptive engine engine_catmull_rom; do
    # shellcheck disable=SC2086
    "$SEPAO" temporal --quiet --path orbit --sizes 11 --techniques vo --variants cross-polar --frames 1,32 --converge-max 4 ${flags[$name]} --out "$OUT/round$round/$name" > /dev/null
  done
done
python3 docs/results/lavapipe/temporal_motion/cost.py | tee docs/results/lavapipe/temporal_motion/cost.txt
