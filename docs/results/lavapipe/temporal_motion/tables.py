#!/usr/bin/env python3
"""Prints the tables of docs/findings.md's "Accumulation while the camera moves (#34)" from the
stored runs beside this script: for each scene and path, each accumulator, every technique's
full form and recommended two-line form (cross-polar for Crytek and VO, cross-naive for HBAO,
GTAO and vb), the RMSE against converged `full` after 1, 8 and 32 frames and the 32-frame error as a
multiple of the single frame's; then the accumulation pass's median time a frame per accumulator.
Run: python3 docs/results/lavapipe/temporal_motion/tables.py"""
import json, os, statistics

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = ["default_orbit", "default_dolly", "interior_orbit", "interior_dolly"]
ACCUMULATORS = ["classic", "classic_history8_minmax", "catmull_rom", "variance_clip", "footprint", "adaptive", "engine", "engine_catmull_rom", "engine_moving_history4", "engine_moving_history8"]
FORMS = [("crytek", "full"), ("crytek", "cross-polar"), ("vo", "full"), ("vo", "cross-polar"), ("hbao", "full"), ("hbao", "cross-naive"), ("gtao", "full"), ("gtao", "cross-naive"), ("vb", "full"), ("vb", "cross-naive")]

def load(case, acc):
    """The run of the paper's techniques and GTAO, with vb's run (its own folder) joined in."""
    path = os.path.join(HERE, case, acc, "temporal.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        report = json.load(f)
    vb = os.path.join(HERE, case, "vb", acc, "temporal.json")
    if os.path.exists(vb):
        with open(vb) as f:
            report["rows"] += json.load(f)["rows"]
    return report

def sample(row, frames):
    return next(s for s in row["samples"] if s["frames"] == frames)["rmse_vs_full"]

for case in CASES:
    print(f"\n## {case}: RMSE after 1 / 8 / 32 frames (32 frames ÷ 1 frame)\n")
    print("| accumulator | " + " | ".join(f"{t} {v}" for t, v in FORMS) + " |")
    print("|---|" + "---|" * len(FORMS))
    for acc in ACCUMULATORS:
        report = load(case, acc)
        if report is None:
            continue
        cells = []
        for t, v in FORMS:
            row = next((r for r in report["rows"] if r["technique"] == t and r["variant"] == v), None)
            if row is None:
                cells.append("–")
                continue
            one, eight, last = sample(row, 1), sample(row, 8), sample(row, 32)
            cells.append(f"{one:.4f} / {eight:.4f} / {last:.4f} ({last / one:.2f}×)")
        print(f"| {acc} | " + " | ".join(cells) + " |")

def accumulator_by_case(title, cell):
    """A table of a row per accumulator and a column per case, `cell(report)` in each."""
    print(title)
    print("| accumulator | " + " | ".join(CASES) + " |")
    print("|---|" + "---|" * len(CASES))
    for acc in ACCUMULATORS:
        reports = [load(case, acc) for case in CASES]
        print(f"| {acc} | " + " | ".join("–" if r is None else cell(r) for r in reports) + " |")

accumulator_by_case(
    "\n## The accumulation pass, ms a frame (median over the rows' medians), per run: the runs\n## were not interleaved and a slow spell of the machine fell on some; compare costs in cost.txt\n",
    lambda report: f"{statistics.median(r['accumulate_ms']['median'] for r in report['rows']):.2f}",
)

# The summary of findings.md: per case and accumulator, the range of the 32-frame ÷ 1-frame
# ratio over the two-line forms and over the full forms; engine against the old advice; each
# option alone against the classic accumulator, its largest change of any sampled error.
TWO_LINE = [f for f in FORMS if f[1] != "full"]
FULL = [f for f in FORMS if f[1] == "full"]

def rows(report, forms):
    return [next(r for r in report["rows"] if r["technique"] == t and r["variant"] == v) for t, v in forms]

def ratio_range(report, forms):
    ratios = [sample(r, 32) / sample(r, 1) for r in rows(report, forms)]
    return f"{min(ratios):.2f}–{max(ratios):.2f}"

accumulator_by_case(
    "\n## Summary: 32 frames ÷ 1 frame, two-line forms / full\n",
    lambda report: f"{ratio_range(report, TWO_LINE)} / {ratio_range(report, FULL)}",
)

print("\n## engine against classic_history8_minmax (the old advice): RMSE after 32 frames, old ÷ engine\n")
for case in CASES:
    old, new = load(case, "classic_history8_minmax"), load(case, "engine")
    for name, forms in [("two-line", TWO_LINE), ("full", FULL)]:
        q = [sample(a, 32) / sample(b, 32) for a, b in zip(rows(old, forms), rows(new, forms))]
        print(f"{case} {name}: {min(q):.2f}–{max(q):.2f}")

print("\n## The largest change of any sampled RMSE (1, 8, 32 frames; all forms of the runs)\n")
for a, b in [("classic", "catmull_rom"), ("classic", "footprint"), ("engine", "engine_catmull_rom")]:
    worst = 0.0
    for case in CASES:
        ra, rb = load(case, a), load(case, b)
        for x, y in zip(ra["rows"], rb["rows"]):
            for s, t in zip(x["samples"], y["samples"]):
                worst = max(worst, abs(s["rmse_vs_full"] - t["rmse_vs_full"]))
    print(f"{b} against {a}: {worst:.5f}")

print("\n## One frame's GPU time (AO, blur, accumulation; median), ms, engine (per run, as above)\n")
for case in CASES:
    report = load(case, "engine")
    print(case + ": " + ", ".join(f"{r['technique']} {r['variant']} {r['frame_ms']['median']:.1f}" for r in rows(report, FORMS)))
