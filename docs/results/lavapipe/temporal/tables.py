#!/usr/bin/env python3
"""The figures docs/findings.md's "Accuracy across frames" derives from the stored runs in this folder
(times, and the own-reference errors of the moving paths).
Run from this folder: python3 tables.py"""
import json, math, os

RUNS = ["static", "static_no_blur", "orbit", "dolly", "orbit_blur_after", "orbit_clamp", "static_blur_after",
        "static_clamp", "orbit_history8", "dolly_history8", "orbit_history8_clamp", "orbit_history8_blur_after"]
CHEAP = [("crytek", "cross-polar"), ("vo", "cross-polar"), ("hbao", "cross-naive"), ("hbao", "single-axis"), ("gtao", "cross-naive")]

def load(run):
    return json.load(open(os.path.join(run, "temporal.json")))

def rows(d):
    return {(r["technique"], r["variant"], r["size"]): r for r in d["rows"]}

def accumulation_cost():
    ms = [r["accumulate_ms"]["median"] for run in RUNS if os.path.exists(run) for r in load(run)["rows"]]
    print(f"## The accumulation pass with its copies, median ms a frame over every configuration of every run: {min(ms):.2f}–{max(ms):.2f} (median {sorted(ms)[len(ms)//2]:.2f})\n")

def to_single_full(run):
    d = rows(load(run))
    print(f"## {run}: frames to single-frame `full` (RMSE against converged `full` at most one frame of `full`'s)\n")
    print("| technique | variant | k | frames | total ms | one `full` frame, ms | total / one `full` frame | one `full` frame / one frame of the form |\n|---|---|---|---|---|---|---|---|")
    for (t, v, k), r in sorted(d.items(), key=lambda x: (x[0][2], x[0][0])):
        if (t, v) not in CHEAP:
            continue
        full = d[(t, "full", k)]
        one = full["samples"][0]["rmse_vs_full"]
        hit = next((s for s in r["samples"] if s["rmse_vs_full"] <= one), None)
        f_ms = full["frame_ms"]["median"]
        if hit is None:
            print(f"| {t} | {v} | {k} | > {r['samples'][-1]['frames']} | – | {f_ms:.1f} | – | {f_ms / r['frame_ms']['median']:.1f} |")
        else:
            print(f"| {t} | {v} | {k} | {hit['frames']} | {hit['total_ms']:.0f} | {f_ms:.1f} | {hit['total_ms'] / f_ms:.1f} | {f_ms / r['frame_ms']['median']:.1f} |")
    print()

def at_equal_time(run, lo=4, hi=32):
    """Each sample of a form from lo to hi frames against accumulated `full` at the same total GPU time
    (log-log interpolation between `full`'s samples; samples outside `full`'s time span are skipped)."""
    d = rows(load(run))
    print(f"## {run}: error / accumulated `full`'s error at the same total GPU time, samples of {lo}–{hi} frames\n")
    print("| technique | variant | k | ratios (frames: ratio) | range |\n|---|---|---|---|---|")
    for (t, v, k), r in sorted(d.items(), key=lambda x: (x[0][2], x[0][0])):
        if (t, v) not in CHEAP:
            continue
        curve = [(math.log(s["total_ms"]), math.log(s["rmse_vs_full"])) for s in d[(t, "full", k)]["samples"]]
        cells = []
        for s in r["samples"]:
            if not lo <= s["frames"] <= hi:
                continue
            x = math.log(s["total_ms"])
            for (x0, y0), (x1, y1) in zip(curve, curve[1:]):
                if x0 <= x <= x1:
                    full_err = math.exp(y0 + (y1 - y0) * (x - x0) / (x1 - x0))
                    cells.append((s["frames"], s["rmse_vs_full"] / full_err))
                    break
        text = ", ".join(f"{n}: {q:.2f}" for n, q in cells)
        rng = f"{min(q for _, q in cells):.2f}–{max(q for _, q in cells):.2f}" if cells else "–"
        print(f"| {t} | {v} | {k} | {text} | {rng} |")
    print()


def own_on_moving_paths():
    """RMSE against the technique's own dense reference at each sample's camera, moving paths,
    beside the still camera's (`static`, the same blur and k = 11)."""
    still = rows(load("static"))
    print("## RMSE against the own reference: still camera, then each moving run (frames 1 → 8 → 64)\n")
    runs = [r for r in RUNS if r not in ("static", "static_no_blur", "static_blur_after", "static_clamp") and os.path.exists(r)]
    print("| technique | variant | static | " + " | ".join(runs) + " |\n|---|---|---|" + "---|" * len(runs))
    for t, v in [("crytek", "full"), ("crytek", "cross-polar"), ("vo", "full"), ("vo", "cross-polar"), ("hbao", "full"), ("hbao", "cross-naive"), ("gtao", "full"), ("gtao", "cross-naive")]:
        def cell(d):
            r = d.get((t, v, 11))
            if r is None or r["samples"][0].get("rmse_vs_own") is None:
                return "–"
            by = {s["frames"]: s["rmse_vs_own"] for s in r["samples"]}
            return " → ".join(f"{by[n]:.4f}" for n in (1, 8, 64) if n in by)
        print(f"| {t} | {v} | {cell(still)} | " + " | ".join(cell(rows(load(run))) for run in runs) + " |")
    print()

if __name__ == "__main__":
    accumulation_cost()
    for run in ("static", "static_no_blur"):
        to_single_full(run)
        at_equal_time(run)
    own_on_moving_paths()
