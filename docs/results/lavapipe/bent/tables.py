#!/usr/bin/env python3
"""Prints docs/findings.md's bent-normal tables from the stored runs (run.sh writes them):
the angle to the mesh truth's bent normal per technique, variant and k on both scenes, the final
image's errors, and the bent normal's cost from Table 1. From the repository's root:
    python3 docs/results/lavapipe/bent/tables.py > docs/results/lavapipe/bent/tables.txt"""
import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def load(name):
    with open(os.path.join(HERE, name)) as f:
        return json.load(f)


def angles():
    scenes = {s: load(f"{s}/tradeoff.json") for s in ("default", "interior")}
    print("## Angle to the mesh truth's bent normal, mean / p95 degrees (pixels with truth visibility < 0.95)\n")
    for s, r in scenes.items():
        b = r["bent"]
        print(f"{s}: {b['pixels']} pixels; shading normal {b['shading_normal']['mean_deg']:.2f} / {b['shading_normal']['p95_deg']:.2f}; "
              f"truth noise {b['truth_noise']['mean_deg']:.2f} / {b['truth_noise']['p95_deg']:.2f}; {r['truth_rays']} rays")
    print()
    print("| technique | variant | k | default | interior |")
    print("|---|---|---|---|---|")
    keys = [(row["technique"], row["variant"], row["size"]) for row in scenes["default"]["rows"] if row.get("bent")]
    for key in keys:
        cells = []
        for s in scenes:
            row = next(x for x in scenes[s]["rows"] if (x["technique"], x["variant"], x["size"]) == key)
            a = row["bent"]["angular"]
            cells.append(f"{a['mean_deg']:.2f} / {a['p95_deg']:.2f}")
        print(f"| {key[0]} | {key[1]} | {key[2]} | {cells[0]} | {cells[1]} |")
    print()
    print("## Final image (ambient term) against the truth's: RMSE (Yee px)\n")
    for s in scenes:
        print(f"### {s}\n")
        print("| technique | variant | k | constant | along n | along bent | multi-bounce | direction alone: along n | along bent |")
        print("|---|---|---|---|---|---|---|---|---|")
        for row in scenes[s]["rows"]:
            b = row.get("bent")
            if not b:
                continue
            cell = lambda e: f"{e['rmse']:.4f} ({e['yee_failing_pixels']})"
            print(f"| {row['technique']} | {row['variant']} | {row['size']} | {cell(b['constant'])} | {cell(b['along_normal'])} | {cell(b['along_bent'])} | {cell(b['multibounce'])} | {cell(b['direction_along_normal'])} | {cell(b['direction_along_bent'])} |")
        print()


def cost():
    r = load("table1/table1.json")
    print("## The bent normal's cost (Table 1, 1024×768, world layout): ratio of minima, with / without\n")
    print("| technique | variant | k | AO ms without → with (min) | AO ratio | AO + blur ratio |")
    print("|---|---|---|---|---|---|")
    results = r["results"]
    for c in results:
        if not c["bent_normals"]:
            continue
        twin = next(x for x in results if not x["bent_normals"] and all(x[k] == c[k] for k in ("layout", "technique", "variant", "size", "tap_depth", "blur", "two_pass_cross", "deinterleave", "depth_mip")))
        ao = c["ao_ms"]["min"] / twin["ao_ms"]["min"]
        blur = c["ao_blur_ms"]["min"] / twin["ao_blur_ms"]["min"]
        print(f"| {c['technique']} | {c['variant']} | {c['size']} | {twin['ao_ms']['min']:.1f} → {c['ao_ms']['min']:.1f} | {ao:.3f} | {blur:.3f} |")
    print()


angles()
cost()
