#!/bin/bash
# The stored runs of docs/findings.md's "Accumulation while the camera moves (#34)", from the
# repository's root:
#   cargo build --release && tools/quiet.sh bash docs/results/lavapipe/temporal_motion/run.sh
# (any sepao binary: SEPAO=path/to/sepao). 256×192, the default scene and the interior, the orbit
# and the dolly over 32 frames, k = 11. Per scene and path: the error taken apart (`--sources`,
# VO and HBAO), then every technique's full form and two-line forms accumulated with the classic
# accumulator, each engine option alone on top of it, the engine accumulator (the default), and
# it with the Catmull-Rom read. About 20 minutes on this machine. ONLY="default_orbit" runs only
# the scene_path named; PART=sources, PART=forms (with vb) or PART=vb only that part;
# RUNS="engine classic" only the accumulators named.
set -euo pipefail
SEPAO=${SEPAO:-target/release/sepao}
OUT=docs/results/lavapipe/temporal_motion
forms=(--sizes 11 --techniques crytek,vo,hbao,gtao --variants full,cross-polar,cross-naive --frames 1,8,32)
for scene in default interior; do
  for path in orbit dolly; do
    case_dir=${scene}_${path}
    if [ -n "${ONLY:-}" ] && [[ " $ONLY " != *" $case_dir "* ]]; then continue; fi
    for technique in vo hbao; do
      if [ "${PART:-all}" = forms ] || [ "${PART:-all}" = vb ]; then break; fi
      echo "== $case_dir sources $technique"
      "$SEPAO" temporal --quiet --sources --scene "$scene" --path "$path" --sizes 11 --techniques "$technique" --frames 32 --converge-max 64 --out "$OUT/$case_dir/sources_$technique" > /dev/null
    done
    if [ "${PART:-all}" = sources ]; then continue; fi
    # PART=vb: only vb's runs
    # the four techniques of the paper and GTAO in one run per accumulator, vb (GTAO with a
    # thickness, 1.9–2.6× its time) in its own beside it
    run() {
      local name=$1; shift
      if [ -n "${RUNS:-}" ] && [[ " $RUNS " != *" $name "* ]]; then return; fi
      if [ "${PART:-all}" != vb ]; then
        echo "== $case_dir $name: $*"
        /usr/bin/time -f "$case_dir $name: %e s" "$SEPAO" temporal --quiet --scene "$scene" --path "$path" "${forms[@]}" "$@" --out "$OUT/$case_dir/$name" > /dev/null
      fi
      echo "== $case_dir vb $name: $*"
      /usr/bin/time -f "$case_dir vb $name: %e s" "$SEPAO" temporal --quiet --scene "$scene" --path "$path" --sizes 11 --techniques vb --variants full,cross-naive --frames 1,8,32 "$@" --out "$OUT/$case_dir/vb/$name" > /dev/null
    }
    run classic --classic
    run classic_history8_minmax --classic --history 8 --clip minmax
    run catmull_rom --classic --history-filter catmull-rom
    run variance_clip --classic --clip variance
    run footprint --classic --rejection footprint
    run adaptive --classic --blend adaptive
    run engine
    run engine_catmull_rom --history-filter catmull-rom
    run engine_moving_history4 --moving-history 4
    run engine_moving_history8 --moving-history 8
  done
done
