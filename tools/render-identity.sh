#!/usr/bin/env bash
# Renders every scene the tests cover with every technique × variant, and the example scene
# files with every effect, with two builds of `sepao`, and compares the images byte for byte.
# Usage: [BEFORE_ARGS="…"] [AFTER_ARGS="…"] tools/render-identity.sh BEFORE_BINARY AFTER_BINARY OUT_DIR
# BEFORE_ARGS and AFTER_ARGS are added to every render of that binary (e.g. AFTER_ARGS="--tap-depth
# r32f" compares the compact taps with the G-buffer's, one binary on both sides).
# Prints one line per render (same / DIFFERS) and a summary; exits 1 when any image differs.
set -u
before=$1; after=$2; out=$3
read -r -a before_args <<< "${BEFORE_ARGS:-}"
read -r -a after_args <<< "${AFTER_ARGS:-}"
mkdir -p "$out"
scenes="default plane plane-60 box-corner sphere-on-plane thin-object floating-sphere closed-box interior"
variants="full separable separable-global separable-naive separable-polar separable-whole-lines single-axis single-axis-2k"
same=0; differs=0; failed=0
compare() {  # name, args...
    local name=$1; shift
    local ok=1
    for bin in before after; do
        local exe extra; if [ $bin = before ]; then exe=$before; extra=("${before_args[@]}"); else exe=$after; extra=("${after_args[@]}"); fi
        rm -rf "$out/$bin"
        if ! "$exe" render "$@" "${extra[@]}" --out "$out/$bin" > "$out/$bin.log" 2>&1; then ok=0; fi
    done
    if [ $ok = 0 ]; then
        # both failing the same way (an invalid combination) is agreement too
        if ! "$before" render "$@" "${before_args[@]}" --out "$out/x" >/dev/null 2>&1 && ! "$after" render "$@" "${after_args[@]}" --out "$out/x" >/dev/null 2>&1; then
            echo "both refuse  $name"; same=$((same+1)); return
        fi
        echo "FAILED       $name"; failed=$((failed+1)); return
    fi
    local diff=""
    for f in ao.exr ao.png final.png normals.png depth.png; do
        if [ -e "$out/before/$f" ] || [ -e "$out/after/$f" ]; then
            cmp -s "$out/before/$f" "$out/after/$f" || diff="$diff $f"
        fi
    done
    if [ -z "$diff" ]; then echo "same         $name"; same=$((same+1)); else echo "DIFFERS      $name:$diff"; differs=$((differs+1)); fi
}
for scene in $scenes; do
    for technique in crytek vo hbao gtao; do
        for variant in $variants; do
            compare "$scene $technique $variant" --scene "$scene" --technique "$technique" --variant "$variant" --size 7 --width 96 --height 72
        done
    done
done
for file in scenes/*.toml; do
    compare "$file" --scene "$file" --width 160 --height 120
done
compare "default depth-mip hbao" --scene default --technique hbao --variant separable-naive --size 11 --depth-mip --width 128 --height 96
compare "default pixel layout" --scene default --technique crytek --variant separable-polar --size 11 --layout pixel --width 128 --height 96
compare "default no-blur shading" --scene default --effects ao,shading,direct,shadows --width 128 --height 96
echo "same or both refuse: $same, differ: $differs, failed: $failed"
[ $differs = 0 ] && [ $failed = 0 ]
