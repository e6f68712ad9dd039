//! The temporal experiment's plots: RMSE against converged `full` over frames accumulated, or
//! over total GPU time, log–log, one panel per technique and one line per variant.

use super::TemporalReport;
use crate::ao::technique::{Technique, Variant};
use crate::error::Result;
use crate::experiments::plot::{draw_legend, ensure_font, pixel_marker, plot_err};
use plotters::prelude::*;
use std::path::Path;

/// A variant's colour: by its place in `Variant::ALL`.
fn variant_colour(v: Variant) -> RGBColor {
    const PALETTE: [RGBColor; 8] = [
        RGBColor(0, 0, 0),
        RGBColor(200, 40, 40),
        RGBColor(150, 150, 150),
        RGBColor(40, 70, 200),
        RGBColor(40, 150, 60),
        RGBColor(200, 130, 0),
        RGBColor(130, 40, 170),
        RGBColor(0, 150, 160),
    ];
    PALETTE[Variant::ALL.iter().position(|&x| x == v).unwrap_or(0)]
}

/// A log axis over positive `values`, a factor `pad` of margin each side.
fn log_range(values: impl Iterator<Item = f64>, pad: f64) -> std::ops::Range<f64> {
    let (lo, hi) = values.filter(|v| v.is_finite() && *v > 0.0).fold((f64::INFINITY, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() {
        return 1e-3..1.0;
    }
    lo / pad..hi.max(lo * 1.01) * pad
}

/// The 1, 2, 5 × 10^n values within `range`: a log axis's labels.
fn decade_ticks(range: &std::ops::Range<f64>) -> Vec<f64> {
    let mut ticks = Vec::new();
    let mut decade = 10f64.powi(range.start.log10().floor() as i32);
    while decade <= range.end {
        for m in [1.0, 2.0, 5.0] {
            // rounded to the decade's digits, so that 0.1 × 2 prints as 0.2
            let v = format!("{:.12e}", m * decade).parse::<f64>().unwrap_or(m * decade);
            if range.contains(&v) {
                ticks.push(v);
            }
        }
        decade *= 10.0;
    }
    ticks
}

/// `error_vs_frames_kK.png` (x: frames accumulated) or `error_vs_time_kK.png` (x: total GPU
/// time) for size `k`: a 2 × 2 grid of techniques, each variant a line with its marker, and
/// single-frame `full`'s RMSE dashed.
pub fn error_curves(report: &TemporalReport, k: u32, by_time: bool, path: &Path) -> Result<()> {
    ensure_font();
    let (w, h) = (1600u32, 1200u32);
    let mut buffer = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let caption = format!(
            "RMSE against converged full over {} — {}, {}×{}, scene {}, path {}, k = {}",
            if by_time { "total GPU time" } else { "frames accumulated" },
            report.device,
            report.width,
            report.height,
            report.scene,
            report.path,
            k
        );
        let root = root.titled(&caption, ("sans-serif", 22)).map_err(plot_err)?;
        let techniques: Vec<Technique> = Technique::ALL.into_iter().filter(|t| report.rows.iter().any(|r| r.technique == *t && r.size == k)).collect();
        for (panel, &technique) in root.split_evenly((2, 2)).iter().zip(&techniques) {
            let rows: Vec<_> = report.rows.iter().filter(|r| r.technique == technique && r.size == k).collect();
            let x_of = |s: &super::Sample| if by_time { s.total_ms } else { s.frames as f64 };
            let x_range = log_range(rows.iter().flat_map(|r| r.samples.iter().map(x_of)), 1.15);
            let y_range = log_range(rows.iter().flat_map(|r| r.samples.iter().map(|s| s.rmse_vs_full)), 1.3);
            // Headroom above the curves for the legend (nine rows, about a third of the panel's
            // height): the top half-span of the log axis again above the data.
            let span = y_range.end / y_range.start;
            let y_range = y_range.start..y_range.end * span.powf(0.55);
            let x_ticks: Vec<f64> = if by_time { decade_ticks(&x_range) } else { report.frames.iter().map(|&f| f as f64).collect() };
            let y_ticks = decade_ticks(&y_range);
            let mut chart = ChartBuilder::on(panel)
                .caption(technique.cited(), ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(x_range.clone().log_scale().with_key_points(x_ticks), y_range.log_scale().with_key_points(y_ticks))
                .map_err(plot_err)?;
            chart
                .configure_mesh()
                .x_desc(if by_time { "total GPU time of the frames accumulated, ms (log)" } else { "frames accumulated (log)" })
                .y_desc("RMSE against converged full (log)")
                .light_line_style(WHITE)
                .x_label_formatter(&|v| format!("{v}"))
                .y_label_formatter(&|v| format!("{v}"))
                .draw()
                .map_err(plot_err)?;
            if let Some(single) = rows.iter().find(|r| r.variant == Variant::Full).and_then(|r| r.samples.first()).map(|s| s.rmse_vs_full) {
                chart
                    .draw_series(DashedLineSeries::new([(x_range.start, single), (x_range.end, single)], 6, 4, RGBColor(120, 120, 120).stroke_width(1)))
                    .map_err(plot_err)?
                    .label("single-frame full")
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RGBColor(120, 120, 120).stroke_width(1)));
            }
            for r in &rows {
                let colour = variant_colour(r.variant);
                let points: Vec<(f64, f64)> = r.samples.iter().map(|s| (x_of(s), s.rmse_vs_full)).collect();
                let variant = r.variant;
                chart
                    .draw_series(LineSeries::new(points.clone(), colour.stroke_width(2)))
                    .map_err(plot_err)?
                    .label(variant.name())
                    .legend(move |(x, y)| EmptyElement::at((x, y)) + PathElement::new(vec![(0, 0), (20, 0)], colour.stroke_width(2)) + pixel_marker(variant, (10, 0), colour));
                for p in points {
                    chart.draw_series(std::iter::once(EmptyElement::at(p) + pixel_marker(variant, (0, 0), colour))).map_err(plot_err)?;
                }
            }
            draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
        root.present().map_err(plot_err)?;
    }
    crate::output::write_rgb_png(path, buffer, w, h)
}
