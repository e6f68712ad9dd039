#!/usr/bin/env python3
"""The bent normal's picture sheet from run.sh's renders (PART=pictures), labelled:
normals.png and bent.png (the same encoding), and final.png with the constant ambient, with the
sky's gradient along the bent normal, and with the multi-bounce fit on top. Needs Pillow. From
the repository's root: python3 docs/results/lavapipe/bent/sheet.py"""
import os
from PIL import Image, ImageDraw

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "pictures")
PANELS = [
    ("bent/normals.png", "shading normal n (normals.png)"),
    ("bent/bent.png", "bent normal, GTAO cross-naive k = 11 (bent.png)"),
    ("constant/final.png", "final: constant ambient x AO"),
    ("bent/final.png", "final: sky gradient along the bent normal x AO"),
    ("multibounce/final.png", "final: ... and the multi-bounce fit"),
]
images = [Image.open(os.path.join(HERE, p)).convert("RGB") for p, _ in PANELS]
w, h = images[0].size
band = 22
sheet = Image.new("RGB", (3 * w, 2 * (h + band)), (255, 255, 255))
draw = ImageDraw.Draw(sheet)
for i, (image, (_, label)) in enumerate(zip(images, PANELS)):
    x, y = (i % 3) * w, (i // 3) * (h + band)
    draw.text((x + 6, y + 5), label, fill=(0, 0, 0))
    sheet.paste(image, (x, y + band))
sheet.save(os.path.join(HERE, "sheet.png"))
print(os.path.join(HERE, "sheet.png"))
