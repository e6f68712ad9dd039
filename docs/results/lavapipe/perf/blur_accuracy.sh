#!/usr/bin/env bash
# The blurs' and the r16f taps' accuracy (#24 §1, §3): for each scene, k and technique, the
# technique's recommended two-line form (cross-polar for Crytek and VO, cross-naive for HBAO and
# GTAO) and `full`, rendered at 1024×768 with each blur, compared with `sepao compare`:
#   blur/<scene>_k<k>_<technique>_<blur>.json        cheap + blur against full + the same blur
#   blur/<scene>_k<k>_<technique>_<blur>_vs_bilateral.json   cheap + blur against full + bilateral
#   r16f/<scene>_k<k>_<technique>_<variant>.json    r16f taps against r32f taps (bilateral blur)
# Usage: docs/results/lavapipe/perf/blur_accuracy.sh SEPAO_BINARY (from the repository's root)
set -eu
bin=$1
out=docs/results/lavapipe/perf
tmp=$(mktemp -d)
mkdir -p "$out/blur" "$out/r16f"
render() { "$bin" render --width 1024 --height 768 --effects ao,blur "$@" > /dev/null; }
for scene in default interior; do
  for k in 11 21; do
    for technique in crytek vo hbao gtao; do
      case $technique in crytek|vo) cheap=cross-polar ;; *) cheap=cross-naive ;; esac
      for blur in bilateral separable box; do
        for variant in full $cheap; do
          render --scene $scene --technique $technique --variant $variant --size $k --blur $blur --out "$tmp/$variant-$blur"
        done
        "$bin" compare "$tmp/$cheap-$blur/ao.exr" "$tmp/full-$blur/ao.exr" --json > "$out/blur/${scene}_k${k}_${technique}_${blur}.json"
        "$bin" compare "$tmp/$cheap-$blur/ao.exr" "$tmp/full-bilateral/ao.exr" --json > "$out/blur/${scene}_k${k}_${technique}_${blur}_vs_bilateral.json"
      done
      for variant in full $cheap; do
        render --scene $scene --technique $technique --variant $variant --size $k --tap-depth r16f --out "$tmp/$variant-r16f"
        render --scene $scene --technique $technique --variant $variant --size $k --tap-depth r32f --out "$tmp/$variant-r32f"
        "$bin" compare "$tmp/$variant-r16f/ao.exr" "$tmp/$variant-r32f/ao.exr" --json > "$out/r16f/${scene}_k${k}_${technique}_${variant}.json"
      done
      rm -rf "$tmp"/*
    done
  done
done
rm -rf "$tmp"
