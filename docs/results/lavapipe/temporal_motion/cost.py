#!/usr/bin/env python3
"""The accumulation pass's time per accumulator from cost.sh's runs: the median over the
rounds of each run's median frame (GPU timestamps), and the whole frame's (AO, blur, accumulation)."""
import json, os, statistics

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "cost")
NAMES = ["classic", "classic_history8_minmax", "catmull_rom", "variance_clip", "footprint", "adaptive", "engine", "engine_catmull_rom"]
print("| accumulator | accumulation pass, ms (rounds) | whole frame, ms |")
print("|---|---|---|")
for name in NAMES:
    acc, frame = [], []
    for r in sorted(os.listdir(HERE)):
        with open(os.path.join(HERE, r, name, "temporal.json")) as f:
            row = json.load(f)["rows"][0]
        acc.append(row["accumulate_ms"]["median"])
        frame.append(row["frame_ms"]["median"])
    print(f"| {name} | {statistics.median(acc):.2f} ({', '.join(f'{x:.2f}' for x in acc)}) | {statistics.median(frame):.2f} |")
