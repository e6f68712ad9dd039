#!/bin/bash
# docs/findings.md "What the shading takes from AO: bent normals (#33)": the bent normal's cost
# (Table 1 at 1024×768, GTAO and vb, full and the two-line forms, with and without the bent
# normal in the same rounds), its accuracy against the mesh truth's (the trade-off at 256×192 on
# the default scene and the interior, every variant at k = 5, 11, 21), and the pictures. From
# the repository's root:
#   cargo build --release && tools/quiet.sh bash docs/results/lavapipe/bent/run.sh
# PART=cost|accuracy|pictures runs one part.
set -euo pipefail
SEPAO=${SEPAO:-target/release/sepao}
OUT=docs/results/lavapipe/bent
PART=${PART:-all}
if [ "$PART" = all ] || [ "$PART" = cost ]; then
    /usr/bin/time -f "table1: %e s" "$SEPAO" table1 --quiet --techniques gtao,vb --sizes 11,21 --layouts world \
        --variants full,cross-naive,separable --bent-normals --out "$OUT/table1" > /dev/null
fi
if [ "$PART" = all ] || [ "$PART" = accuracy ]; then
    trade() {
        local dir=$1; shift
        /usr/bin/time -f "$dir: %e s" "$SEPAO" tradeoff --quiet --techniques gtao,vb --sizes 5,11,21 --bent-normals \
            --width 256 --height 192 --rays 2048 --rounds 3 --error-frames 4 "$@" --out "$OUT/$dir" > /dev/null
    }
    trade default
    trade interior --scene interior
fi
if [ "$PART" = all ] || [ "$PART" = pictures ]; then
    # GTAO's recommended two-line form at k = 11: the normals, the bent normal, and the final image
    # with the constant ambient (no bent effect) and with the sky along the bent normal, then the
    # multi-bounce fit on top
    still() { local dir=$1; shift; "$SEPAO" render --technique gtao --variant cross-naive --size 11 --width 512 --height 384 "$@" --out "$OUT/pictures/$dir" > /dev/null; }
    still constant --effects ao,blur,shading,direct
    still bent --effects ao,blur,shading,direct,bent
    still multibounce --effects ao,blur,shading,direct,bent --multibounce
fi
if [ "$PART" = all ] || [ "$PART" = pictures ]; then
    python3 "$OUT/sheet.py" > /dev/null || echo "sheet.py needs Pillow (python3-pil): the renders are there, the sheet is not"
    # the raw images stay out of the repository: the sheet and the PNGs it is made of are kept
    rm -f "$OUT"/pictures/*/*.exr "$OUT"/pictures/*/depth.png
fi
