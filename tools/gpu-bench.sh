#!/usr/bin/env bash
# The benchmark run for a machine with a GPU, in one command:
#
#   tools/gpu-bench.sh [--device N|NAME] [--quick] [--out DIR]
#
# Installs what is missing (tools/ensure-deps.sh), builds the release binary (timed), lists the
# Vulkan devices, and runs Table 1 in both tap layouts (sizes 5, 11, 21; full, separable and the
# cheaper crosses), the cost against radius at k = 11 without and with the depth MIP (R f / z
# from 8 to 256 px), and one frame of every effect, on the device named (default: the first GPU,
# else lavapipe). Writes docs/results/<device-slug>/ (or --out): info.txt, build.txt,
# table1.{md,csv,json}, time_vs_size.png, radius/table1.{md,csv,json}, radius/time_vs_radius.png
# and render/{report.json,final.png}.
#
# --quick runs a reduced Table 1 and sweep (k = 5, 256×192, two rounds): the smoke test of this script,
# which tests/gpu_bench_script.rs runs on lavapipe. SEPAO_BIN=path skips the build and uses that
# binary instead; SEPAO_VALIDATION=1 runs every command under the validation layer, failing on any
# message.
set -euo pipefail
cd "$(dirname "$0")/.."

device=()
quick=0
out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --device) device=(--device "$2"); shift 2 ;;
    --quick) quick=1; shift ;;
    --out) out="$2"; shift 2 ;;
    *) echo "gpu-bench: unknown argument $1 (use --device N|NAME, --quick, --out DIR)" >&2; exit 2 ;;
  esac
done

bash tools/ensure-deps.sh

build_s=0
if [ -n "${SEPAO_BIN:-}" ]; then
  bin="$SEPAO_BIN"
else
  start=$(date +%s)
  cargo build --release --bin sepao
  build_s=$(( $(date +%s) - start ))
  bin="${CARGO_TARGET_DIR:-target}/release/sepao"
fi

if [ "$quick" = 1 ]; then
  table1_args=(--sizes 5 --width 256 --height 192 --rounds 2 --frames 1 --warmup 1)
  radius_args=(--sizes 5 --width 256 --height 192 --radius-px 8,64 --rounds 2 --frames 1 --warmup 1)
  render_args=(--width 256 --height 192)
else
  table1_args=(--sizes 5,11,21 --variants full,separable,separable-polar,separable-naive --rounds 5 --frames 2 --warmup 1)
  radius_args=(--sizes 11 --radius-px 8,16,32,64,128,256 --rounds 5 --frames 2 --warmup 1)
  render_args=(--width 1024 --height 768)
fi

checks=()
if [ "${SEPAO_VALIDATION:-0}" = 1 ]; then checks=(--validation); fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin" info "${checks[@]}" > "$work/info.txt"
"$bin" table1 "${table1_args[@]}" --layouts world,pixel --quiet --plot --out "$work" "${device[@]}" "${checks[@]}" > /dev/null
"$bin" table1 "${radius_args[@]}" --variants full,separable --depth-mip --quiet --plot --out "$work/radius" "${device[@]}" "${checks[@]}" > /dev/null
"$bin" render "${render_args[@]}" --effects ao,blur,shading,direct,shadows --out "$work/render" "${device[@]}" "${checks[@]}" > /dev/null

# The device Table 1 ran on names the results folder.
name=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["device"]["name"])' "$work/table1.json")
slug=$(printf '%s' "$name" | tr 'A-Z' 'a-z' | sed -e 's/[^a-z0-9]\{1,\}/-/g' -e 's/^-//' -e 's/-$//')
dest="${out:-docs/results/$slug}"
mkdir -p "$dest/render" "$dest/radius"
{
  echo "device: $name"
  echo "build: ${build_s} s (cargo build --release --bin sepao; 0 when SEPAO_BIN was given)"
  echo "cores: $(nproc)"
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "table1: ${table1_args[*]} --layouts world,pixel"
  echo "radius sweep: table1 ${radius_args[*]} --variants full,separable --depth-mip"
} > "$work/build.txt"
cp "$work"/info.txt "$work"/build.txt "$work"/table1.md "$work"/table1.csv "$work"/table1.json "$work"/time_vs_size.png "$dest/"
cp "$work"/radius/table1.md "$work"/radius/table1.csv "$work"/radius/table1.json "$work"/radius/time_vs_radius.png "$dest/radius/"
cp "$work/render/report.json" "$work/render/final.png" "$dest/render/"
echo "gpu-bench: $name — results in $dest"
