//! The trade-off's plot: error against time, with its frontiers.

use super::{TradeoffReport, TradeoffRow};
use crate::ao::technique::{AoScale, Technique, Variant};
use crate::error::Result;
use crate::experiments::plot::{draw_legend, panels_png, pixel_marker, plot_err, technique_colour, Panel};
use plotters::prelude::*;
use std::path::Path;

/// What one panel draws: its axis label, a row's error and that error's spread (where the run
/// measured one), and whether the row is on the frontier.
struct View {
    y_label: &'static str,
    error: fn(&TradeoffRow) -> f64,
    error_spread: fn(&TradeoffRow) -> Option<f64>,
    on_frontier: fn(&TradeoffRow) -> bool,
}

/// `tradeoff.png`: RMSE over GPU time, both on log axes, one marker per configuration (colour:
/// technique, shape: variant) with its timing spread and its error's, in two panels: against each technique's
/// own reference and against the mesh truth, each with its frontier drawn as a staircase, its
/// points labelled.
pub fn tradeoff(report: &TradeoffReport, path: &Path) -> Result<()> {
    let caption = format!("Error against time — {} at {}×{}, scene {}", report.device, report.width, report.height, report.scene);
    let views = [
        View {
            y_label: "RMSE against the technique's own reference",
            error: |r| r.rmse_vs_own_reference,
            error_spread: |r| r.rmse_vs_own_reference_mad,
            on_frontier: |r| r.pareto_own,
        },
        View { y_label: "RMSE against the mesh truth", error: |r| r.rmse_vs_mesh_truth, error_spread: |r| r.rmse_vs_mesh_truth_mad, on_frontier: |r| r.pareto_mesh },
    ];
    panels_png(path, (1800, 820), &caption, views.len(), |panel, i| tradeoff_panel(panel, report, &views[i]))
}

/// A log axis's range around positive `values`, with a margin of `pad` (a factor) each side.
fn log_range(values: impl Iterator<Item = f64>, pad: f64) -> std::ops::Range<f64> {
    let (lo, hi) = values.filter(|v| v.is_finite() && *v > 0.0).fold((f64::INFINITY, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() {
        return 1e-3..1.0;
    }
    let hi = hi.max(lo * 1.01);
    lo / pad..hi * pad
}

/// The 1, 2, 5 × 10^n values within `range`, a log axis's labels; where that gives fewer than
/// three (a range within a decade), the finer 1, 1.5, 2, 3, 4, 5, 7.
fn ticks_125(range: &std::ops::Range<f64>) -> Vec<f64> {
    let ticks = log_ticks(range, &[1.0, 2.0, 5.0]);
    if ticks.len() >= 3 {
        return ticks;
    }
    log_ticks(range, &[1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 7.0])
}

fn log_ticks(range: &std::ops::Range<f64>, mantissas: &[f64]) -> Vec<f64> {
    let mut ticks = Vec::new();
    let mut decade = 10f64.powi(range.start.log10().floor() as i32);
    while decade <= range.end {
        for &m in mantissas {
            // Rounded to the decade's digits, so that 0.1 × 3 prints as 0.3, not 0.30000000000000004.
            let v = format!("{:.12e}", m * decade).parse::<f64>().unwrap_or(m * decade);
            if range.contains(&v) {
                ticks.push(v);
            }
        }
        decade *= 10.0;
    }
    ticks
}

/// A label's box in pixels: (left, top, right, bottom).
type Rect = (i32, i32, i32, i32);

/// The box a 14 px label takes at `offset` from the point at `at` (about 7.5 px a character).
fn label_rect(label: &str, at: (i32, i32), offset: (i32, i32)) -> Rect {
    let width = (label.chars().count() as f64 * 7.5).ceil() as i32;
    (at.0 + offset.0, at.1 + offset.1, at.0 + offset.0 + width, at.1 + offset.1 + 15)
}

/// The first of a few offsets around the point (above right, below right, higher, lower, then
/// to the left) whose label box meets none of `placed`; the first if every one does.
fn label_offset(label: &str, at: (i32, i32), placed: &[Rect]) -> (i32, i32) {
    let width = (label.chars().count() as f64 * 7.5).ceil() as i32;
    let candidates = [(9, -20), (9, 6), (9, -36), (9, 22), (-9 - width, -20), (-9 - width, 6)];
    let overlaps = |a: Rect, b: Rect| a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3;
    candidates.into_iter().find(|&o| !placed.iter().any(|&p| overlaps(label_rect(label, at, o), p))).unwrap_or(candidates[0])
}

/// The staircase through `frontier` (sorted by time): from each point level to the next one's
/// time, then down to its error, and level from the last to `t_end`. At any time budget its
/// height is the error of the most accurate frontier point within the budget.
fn staircase(frontier: &[(f64, f64)], t_end: f64) -> Vec<(f64, f64)> {
    let mut path = Vec::with_capacity(frontier.len() * 2 + 1);
    for (i, &(t, e)) in frontier.iter().enumerate() {
        if i > 0 {
            path.push((t, frontier[i - 1].1));
        }
        path.push((t, e));
    }
    if let Some(&(_, e)) = frontier.last() {
        path.push((t_end, e));
    }
    path
}

fn tradeoff_panel(area: &Panel, report: &TradeoffReport, view: &View) -> Result<()> {
    let rows = &report.rows;
    let point = |r: &TradeoffRow| (r.ao_blur_ms.median, (view.error)(r));
    // Wide enough for every spread bar.
    // (and, to the right, for the last point's label)
    let x_range = log_range(rows.iter().flat_map(|r| [r.ao_blur_ms.median - r.ao_blur_ms.mad, r.ao_blur_ms.median + r.ao_blur_ms.mad]), 1.08);
    let x_range = x_range.start..x_range.end * 1.35;
    // Room above the points for the legend.
    let y_range = log_range(rows.iter().map(|r| (view.error)(r)), 1.25);
    let y_range = y_range.start..y_range.end * 3.2;
    let x_end = x_range.end;
    let mut chart = ChartBuilder::on(area)
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(76)
        .build_cartesian_2d(x_range.clone().log_scale().with_key_points(ticks_125(&x_range)), y_range.clone().log_scale().with_key_points(ticks_125(&y_range)))
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("GPU time of AO + blur, ms (median; log scale)")
        .y_desc(format!("{} (log scale)", view.y_label))
        .x_label_formatter(&|v| format!("{v}"))
        .y_label_formatter(&|v| format!("{v}"))
        .draw()
        .map_err(plot_err)?;
    let mut frontier: Vec<&TradeoffRow> = rows.iter().filter(|r| (view.on_frontier)(r)).collect();
    frontier.sort_by(|a, b| a.ao_blur_ms.median.total_cmp(&b.ao_blur_ms.median));
    let steps = staircase(&frontier.iter().map(|r| point(r)).collect::<Vec<_>>(), x_end);
    chart
        .draw_series(LineSeries::new(steps, BLACK.stroke_width(2)))
        .map_err(plot_err)?
        .label(if report.error_frames.is_some() {
            "Pareto frontier (times, and errors, within both spreads count as equal)"
        } else {
            "Pareto frontier (times within both spreads count as equal)"
        })
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    // Each point's timing spread and error spread (± their median absolute deviations), faint:
    // two points whose bars overlap have times, or errors, the frontier counts as equal. A bar
    // reaching below zero stops short of it, for the log axis.
    for r in rows {
        let (t, e) = point(r);
        let colour = technique_colour(r.technique).mix(0.35);
        chart.draw_series(std::iter::once(PathElement::new(vec![(t - r.ao_blur_ms.mad, e), (t + r.ao_blur_ms.mad, e)], colour.stroke_width(1)))).map_err(plot_err)?;
        if let Some(d) = (view.error_spread)(r).filter(|&d| d > 0.0) {
            let low = if e - d > 0.0 { e - d } else { e * 0.5 };
            chart.draw_series(std::iter::once(PathElement::new(vec![(t, low), (t, e + d)], colour.stroke_width(1)))).map_err(plot_err)?;
        }
    }
    // Markers are pixel shapes placed at data coordinates, so they stay inside the plot.
    for r in rows {
        chart.draw_series(std::iter::once(EmptyElement::at(point(r)) + pixel_marker(r.variant, (0, 0), technique_colour(r.technique)))).map_err(plot_err)?;
        // the AO at half resolution: the same marker, ringed
        if r.ao_scale != AoScale::Full {
            chart.draw_series(std::iter::once(EmptyElement::at(point(r)) + Circle::new((0, 0), 10, BLACK.stroke_width(1)))).map_err(plot_err)?;
        }
        // deinterleaved taps: the same marker, boxed
        if r.deinterleave {
            chart.draw_series(std::iter::once(EmptyElement::at(point(r)) + Rectangle::new([(-9, -9), (9, 9)], BLACK.stroke_width(1)))).map_err(plot_err)?;
        }
    }
    // Each frontier point labelled where its label overlaps no label placed before it.
    let font = ("sans-serif", 14).into_font();
    let mut placed: Vec<Rect> = Vec::new();
    for r in &frontier {
        let label = format!("{} {} k={}", r.technique, r.variant_label(), r.size);
        let at = chart.backend_coord(&point(r));
        let offset = label_offset(&label, at, &placed);
        placed.push(label_rect(&label, at, offset));
        chart.draw_series(std::iter::once(EmptyElement::at(point(r)) + Text::new(label, offset, font.clone()))).map_err(plot_err)?;
    }
    // the legend names what the report measured (a run may leave techniques out: --techniques)
    for variant in Variant::ALL.into_iter().filter(|v| rows.iter().any(|r| r.variant == *v)) {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(plot_err)?
            .label(variant.name())
            .legend(move |(x, y)| pixel_marker(variant, (x + 10, y), BLACK));
    }
    if rows.iter().any(|r| r.ao_scale != AoScale::Full) {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(plot_err)?
            .label("ringed: the AO at half resolution")
            .legend(|(x, y)| Circle::new((x + 10, y), 10, BLACK.stroke_width(1)));
    }
    if rows.iter().any(|r| r.deinterleave) {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(plot_err)?
            .label("boxed: deinterleaved taps")
            .legend(|(x, y)| Rectangle::new([(x + 1, y - 9), (x + 19, y + 9)], BLACK.stroke_width(1)));
    }
    for t in Technique::ALL.into_iter().filter(|t| rows.iter().any(|r| r.technique == *t)) {
        let c = technique_colour(t);
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(plot_err)?
            .label(t.name())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], c.filled()));
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_staircase_steps_down_at_each_frontier_time_and_ends_level() {
        let path = staircase(&[(10.0, 0.04), (20.0, 0.02), (40.0, 0.01)], 100.0);
        assert_eq!(path, [(10.0, 0.04), (20.0, 0.04), (20.0, 0.02), (40.0, 0.02), (40.0, 0.01), (100.0, 0.01)]);
        assert!(staircase(&[], 1.0).is_empty());
    }

    #[test]
    fn a_label_moves_off_one_placed_before_it() {
        let first = label_rect("vo full k=11", (100, 100), (9, -20));
        let offset = label_offset("vo full k=21", (110, 102), &[first]);
        assert_ne!(offset, (9, -20));
        let second = label_rect("vo full k=21", (110, 102), offset);
        assert!(!(first.0 < second.2 && second.0 < first.2 && first.1 < second.3 && second.1 < first.3), "{first:?} {second:?}");
        assert_eq!(label_offset("far away", (500, 500), &[first]), (9, -20));
    }

    #[test]
    fn log_ticks_run_one_two_five_within_the_range() {
        assert_eq!(ticks_125(&(0.003..0.3)), [0.005, 0.01, 0.02, 0.05, 0.1, 0.2]);
        assert_eq!(ticks_125(&(9.0..210.0)), [10.0, 20.0, 50.0, 100.0, 200.0]);
        assert_eq!(ticks_125(&(12.0..45.0)), [15.0, 20.0, 30.0, 40.0]);
    }

    #[test]
    fn a_log_range_holds_every_positive_value_inside_its_margin() {
        let r = log_range([0.002, 0.05, 0.0, f64::NAN].into_iter(), 1.25);
        assert!(r.start < 0.002 && r.end > 0.05 && r.start > 0.0);
    }
}
