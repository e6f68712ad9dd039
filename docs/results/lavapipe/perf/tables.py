#!/usr/bin/env python3
"""The tables of docs/findings.md's #24 section, from the stored runs in this folder.
Run from this folder: python3 tables.py"""
import json, statistics, os

def load(path):
    return json.load(open(path))

def pick(d, layout, t, v, tap=None, blur=None, two=False):
    for c in d["results"]:
        if c["layout"] == layout and c["technique"] == t and c["variant"] == v and c["two_pass_cross"] == two \
           and (tap is None or c["tap_depth"] == tap) and (blur is None or c["blur"] == blur) and not c["depth_mip"]:
            return c

def speedups(full, cheap, blur):
    f = full["ao_blur_ms_per_round"] if blur else full["ao_ms_per_round"]
    c = cheap["ao_blur_ms_per_round"] if blur else cheap["ao_ms_per_round"]
    of_minima = (full["ao_blur_ms"]["min"] / cheap["ao_blur_ms"]["min"]) if blur else (full["ao_ms"]["min"] / cheap["ao_ms"]["min"])
    return of_minima, statistics.median([a / b for a, b in zip(f, c)])

RECOMMENDED = {"crytek": "cross-polar", "vo": "cross-polar", "hbao": "cross-naive", "gtao": "cross-naive"}

def compact_taps():
    d = load("taps_and_passes/table1.json")
    print("## Compact taps (taps_and_passes/)\n")
    print("| layout | technique | form | pass ms, gbuffer → r32f | ratio | floor ms, gbuffer → r32f | ratio | AO ms ratio (median · min) |\n|---|---|---|---|---|---|---|---|")
    for layout in ("world", "pixel"):
        for t in ("crytek", "vo", "hbao", "gtao"):
            for v in ("full", "cross-polar", "cross-naive"):
                g, r = pick(d, layout, t, v, "gbuffer"), pick(d, layout, t, v, "r32f")
                if not g or not r:
                    continue
                gp = next(p for p in g["passes"] if p["name"] in ("ao_full", "ao_cross"))
                rp = next(p for p in r["passes"] if p["name"] in ("ao_full", "ao_cross"))
                print(f"| {layout} | {t} | {v} | {gp['ms']['median']:.1f} → {rp['ms']['median']:.1f} | {rp['ms']['median']/gp['ms']['median']:.2f} | "
                      f"{gp['floor_ms']:.1f} → {rp['floor_ms']:.1f} | {rp['floor_ms']/gp['floor_ms']:.2f} | "
                      f"{r['ao_ms']['median']/g['ao_ms']['median']:.2f} · {r['ao_ms']['min']/g['ao_ms']['min']:.2f} |")
    print()

def blur_accuracy():
    print("## The blurs' accuracy (blur/): RMSE (Yee failing pixels) of the recommended form against full\n")
    print("| scene | k | technique | form | bilateral | separable | box | separable, against full + bilateral | box, against full + bilateral |\n|---|---|---|---|---|---|---|---|---|")
    for scene in ("default", "interior"):
        for k in (11, 21):
            for t in ("crytek", "vo", "hbao", "gtao"):
                cells = []
                for b in ("bilateral", "separable", "box"):
                    j = load(f"blur/{scene}_k{k}_{t}_{b}.json")
                    cells.append(f"{j['rmse']:.4f} ({j['yee_failing_pixels']})")
                for b in ("separable", "box"):
                    j = load(f"blur/{scene}_k{k}_{t}_{b}_vs_bilateral.json")
                    cells.append(f"{j['rmse']:.4f} ({j['yee_failing_pixels']})")
                print(f"| {scene} | {k} | {t} | {RECOMMENDED[t]} | " + " | ".join(cells) + " |")
    print()

def r16f():
    print("## r16f taps against r32f (r16f/): RMSE (Yee failing pixels), bilateral blur\n")
    print("| scene | k | technique | full | recommended form |\n|---|---|---|---|---|")
    for scene in ("default", "interior"):
        for k in (11, 21):
            for t in ("crytek", "vo", "hbao", "gtao"):
                cells = []
                for v in ("full", RECOMMENDED[t]):
                    j = load(f"r16f/{scene}_k{k}_{t}_{v}.json")
                    cells.append(f"{j['rmse']:.4f} ({j['yee_failing_pixels']})")
                print(f"| {scene} | {k} | {t} | " + " | ".join(cells) + " |")
    print()

def three_runs():
    runs = [load(f"three_runs/run{n}/table1.json") for n in (1, 2, 3) if os.path.exists(f"three_runs/run{n}/table1.json")]
    if len(runs) < 3:
        return
    print("## Three runs of the same command (three_runs/): each speed-up in runs 1, 2, 3, and max / min over the runs\n")
    print("| layout | technique | form | of | ratio of minima | max/min | median of per-round ratios | max/min |\n|---|---|---|---|---|---|---|---|")
    spread = {"min": [], "round": []}
    for layout in ("world", "pixel"):
        for t in ("crytek", "vo", "hbao", "gtao"):
            for v in ("cross-polar", "cross-naive"):
                for blur in (False, True):
                    vals = []
                    for d in runs:
                        f, c = pick(d, layout, t, "full"), pick(d, layout, t, v)
                        if not c:
                            break
                        vals.append(speedups(f, c, blur))
                    if len(vals) < 3:
                        continue
                    mins, rounds = [x[0] for x in vals], [x[1] for x in vals]
                    sm, sr = max(mins) / min(mins), max(rounds) / min(rounds)
                    spread["min"].append(sm)
                    spread["round"].append(sr)
                    rec = " (recommended)" if RECOMMENDED[t] == v else ""
                    print(f"| {layout} | {t} | {v}{rec} | AO{' + blur' if blur else ''} | {' / '.join(f'{x:.2f}×' for x in mins)} | {sm:.3f} | "
                          f"{' / '.join(f'{x:.2f}×' for x in rounds)} | {sr:.3f} |")
    for name, key in (("ratio of minima", "min"), ("median of per-round ratios", "round")):
        s = spread[key]
        print(f"\n{name}: max/min over the three runs: median {statistics.median(s):.3f}, mean {statistics.mean(s):.4f}, largest {max(s):.3f}; "
              f"{sum(x <= 1.10 for x in s)} of {len(s)} within 10 %")
    pairs = list(zip(spread["min"], spread["round"]))
    print(f"\nthe minima's spread the smaller in {sum(a < b for a, b in pairs)} of {len(pairs)}, the per-round medians' in {sum(b < a for a, b in pairs)}")
    print()
    print("## One pass against two, in each of the three runs (AO ms median; one / two)\n")
    print("| layout | technique | form | run 1 | run 2 | run 3 |\n|---|---|---|---|---|---|")
    for layout in ("world", "pixel"):
        for t in ("crytek", "vo", "hbao", "gtao"):
            for v in ("cross-polar", "cross-naive"):
                cells = []
                for d in runs:
                    one, two = pick(d, layout, t, v), pick(d, layout, t, v, two=True)
                    if not one or not two:
                        break
                    cells.append(f"{one['ao_ms']['median']:.1f} / {two['ao_ms']['median']:.1f} = {one['ao_ms']['median']/two['ao_ms']['median']:.2f}")
                if len(cells) == 3:
                    print(f"| {layout} | {t} | {v} | " + " | ".join(cells) + " |")
    print()

def targets():
    """What the cross's AO pass would have to cost for #24's AO + blur targets (10x polar, 9x naive),
    given each run's own full + blur, blur and tap-depth pass (minima), against what it costs."""
    runs = [load(f"three_runs/run{n}/table1.json") for n in (1, 2, 3) if os.path.exists(f"three_runs/run{n}/table1.json")]
    if not runs:
        return
    pixels = runs[0]["width"] * runs[0]["height"]
    target = {"cross-polar": 10.0, "cross-naive": 9.0}
    print("## What the targets need (three_runs/, minima): the cross's AO pass at most, against what it took\n")
    print("| layout | technique | form | target | ao_cross needed, ms (runs 1, 2, 3) | ns a tap needed | ns a tap measured | full's ns a tap | AO alone, full / cross |\n|---|---|---|---|---|---|---|---|---|")
    for layout in ("world", "pixel"):
        for t, v in RECOMMENDED.items():
            need, need_ns, got_ns, full_ns, ratio = [], [], [], [], []
            for d in runs:
                full, cross = pick(d, layout, t, "full"), pick(d, layout, t, v)
                blur = cross["ao_blur_ms"]["min"] - cross["ao_ms"]["min"]
                passes = {p["name"]: p for p in cross["passes"]}
                rest = cross["ao_ms"]["min"] - passes["ao_cross"]["ms"]["min"]
                ms = full["ao_blur_ms"]["min"] / target[v] - blur - rest
                need.append(ms)
                need_ns.append(ms * 1e6 / (passes["ao_cross"]["taps_per_pixel"] * pixels))
                got_ns.append(passes["ao_cross"]["ns_per_tap"])
                full_ns.append({p["name"]: p for p in full["passes"]}["ao_full"]["ns_per_tap"])
                ratio.append(full["ao_ms"]["min"] / cross["ao_ms"]["min"])
            print(f"| {layout} | {t} | {v} | {target[v]:.0f}x | " + ", ".join(f"{m:.1f}" for m in need)
                  + f" | {min(need_ns):.2f}–{max(need_ns):.2f} | {min(got_ns):.2f}–{max(got_ns):.2f} | {min(full_ns):.2f}–{max(full_ns):.2f} | {min(ratio):.2f}–{max(ratio):.2f}x |")
    print()

compact_taps()
blur_accuracy()
r16f()
three_runs()
targets()
