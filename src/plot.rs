//! Plots, drawn with plotters into an RGB buffer and saved with `image`. The font (DejaVu Sans)
//! is embedded through the `dejavu` crate, so nothing depends on the system's fonts.

use crate::bench::Table1Report;
use crate::error::{Error, Result};
use crate::technique::{TapLayout, Technique, Variant};
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

pub(crate) fn ensure_font() {
    FONT.call_once(|| {
        // Registration fails only for a malformed font; DejaVu is not one.
        let _ = register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
    });
}

/// Saves an RGB8 buffer of `w × h` pixels as a PNG.
pub(crate) fn save_rgb(path: &Path, w: u32, h: u32, buffer: Vec<u8>) -> Result<()> {
    let img = image::RgbImage::from_raw(w, h, buffer).ok_or_else(|| Error::Other(format!("{}: buffer size", path.display())))?;
    img.save(path).map_err(|source| Error::ImageWrite { path: path.to_path_buf(), source })
}

fn plot_err<E: std::fmt::Display>(e: E) -> Error {
    Error::Other(format!("plot: {e}"))
}

/// `time_vs_size.png`: AO time against kernel size, full (O(k²)) and separable (O(k)), one
/// panel per technique.
pub fn time_vs_size(report: &Table1Report, path: &Path) -> Result<()> {
    ensure_font();
    let (w, h) = (1500u32, 520u32);
    let mut buffer = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let caption = format!("AO passes' time vs kernel size — {} at {}×{}", report.device.name, report.width, report.height);
        let root = root.titled(&caption, ("sans-serif", 22)).map_err(plot_err)?;
        let techniques: Vec<Technique> = Technique::ALL.into_iter().filter(|t| report.results.iter().any(|r| r.technique == *t)).collect();
        let panels = root.split_evenly((1, techniques.len().max(1)));
        for (panel, technique) in panels.iter().zip(&techniques) {
            let series = |variant: Variant, layout: TapLayout| -> Vec<(f64, f64)> {
                let mut v: Vec<(f64, f64)> = report
                    .results
                    .iter()
                    .filter(|r| r.technique == *technique && r.variant == variant && r.layout == layout && !r.depth_mip)
                    .map(|r| (r.size as f64, r.ao_ms.median))
                    .collect();
                v.sort_by(|a, b| a.0.total_cmp(&b.0));
                v
            };
            // Full and separable, each in every layout measured: solid for the world layout,
            // dashed for the pixel layout.
            let mut lines = Vec::new();
            for layout in TapLayout::ALL {
                for (variant, colour, what) in [(Variant::Full, RED, "full (k² taps)"), (Variant::Separable, BLUE, "separable (2k taps)")] {
                    let data = series(variant, layout);
                    if !data.is_empty() {
                        lines.push((data, colour, format!("{what}, {layout} layout"), layout));
                    }
                }
            }
            let max_k = lines.iter().flat_map(|l| &l.0).map(|p| p.0).fold(3.0, f64::max);
            let max_ms = lines.iter().flat_map(|l| &l.0).map(|p| p.1).fold(1e-3, f64::max) * 1.1;
            let mut chart = ChartBuilder::on(panel)
                .caption(technique.name(), ("sans-serif", 20))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..max_k + 2.0, 0.0..max_ms)
                .map_err(plot_err)?;
            chart.configure_mesh().x_desc("kernel size k").y_desc("AO passes, ms (median)").draw().map_err(plot_err)?;
            for (data, colour, label, layout) in lines {
                draw_line(&mut chart, &data, colour.to_rgba(), label, layout == TapLayout::Pixel)?;
            }
            draw_legend(&mut chart)?;
        }
        root.present().map_err(plot_err)?;
    }
    save_rgb(path, w, h, buffer)
}

/// A radius sweep: per technique, the AO passes' time against R's projection in pixels, one line
/// per variant and size (log-scaled radius axis), dashed with the depth MIP.
pub fn time_vs_radius(report: &Table1Report, path: &Path) -> Result<()> {
    ensure_font();
    let (w, h) = (1500u32, 520u32);
    let mut buffer = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let caption = format!("AO passes' time vs radius (world layout) — {} at {}×{}", report.device.name, report.width, report.height);
        let root = root.titled(&caption, ("sans-serif", 22)).map_err(plot_err)?;
        let techniques: Vec<Technique> = Technique::ALL.into_iter().filter(|t| report.results.iter().any(|r| r.technique == *t)).collect();
        let panels = root.split_evenly((1, techniques.len().max(1)));
        let swept: Vec<_> = report.results.iter().filter(|r| r.radius_px.is_some()).collect();
        let px_range = swept.iter().filter_map(|r| r.radius_px).fold((f32::INFINITY, 0.0f32), |(lo, hi), p| (lo.min(p), hi.max(p)));
        // The radius axis is log2(px), labelled in pixels.
        let (lo, hi) = if px_range.0.is_finite() { ((px_range.0 as f64).log2() - 0.5, (px_range.1 as f64).log2() + 0.5) } else { (0.0, 1.0) };
        for (panel, technique) in panels.iter().zip(&techniques) {
            let mine: Vec<_> = swept.iter().filter(|r| r.technique == *technique).collect();
            let max_ms = mine.iter().map(|r| r.ao_ms.median).fold(1e-3, f64::max) * 1.1;
            let mut chart = ChartBuilder::on(panel)
                .caption(technique.name(), ("sans-serif", 20))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(lo..hi, 0.0..max_ms)
                .map_err(plot_err)?;
            chart
                .configure_mesh()
                .x_labels((hi - lo).ceil() as usize + 1)
                .x_label_formatter(&|x| format!("{:.0}", 2f64.powf(*x)))
                .x_desc("R f / z at the median depth, px (log scale)")
                .y_desc("AO passes, ms (median)")
                .draw()
                .map_err(plot_err)?;
            let mut forms: Vec<(Variant, u32)> = mine.iter().map(|r| (r.variant, r.size)).collect();
            forms.sort_by_key(|&(v, k)| (Variant::ALL.iter().position(|&x| x == v), k));
            forms.dedup();
            for (n, &(variant, size)) in forms.iter().enumerate() {
                for mip in [false, true] {
                    let mut data: Vec<(f64, f64)> = mine
                        .iter()
                        .filter(|r| r.variant == variant && r.size == size && r.depth_mip == mip)
                        .filter_map(|r| r.radius_px.map(|p| ((p as f64).log2(), r.ao_ms.median)))
                        .collect();
                    if data.is_empty() {
                        continue;
                    }
                    data.sort_by(|a, b| a.0.total_cmp(&b.0));
                    let label = format!("{variant}, k = {size}{}", if mip { ", depth MIP" } else { "" });
                    draw_line(&mut chart, &data, Palette99::pick(n).to_rgba(), label, mip)?;
                }
            }
            draw_legend(&mut chart)?;
        }
        root.present().map_err(plot_err)?;
    }
    save_rgb(path, w, h, buffer)
}

type Chart<'a> = ChartContext<'a, BitMapBackend<'a>, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>;

/// One line of a time plot, with a dot at each point and its legend entry: solid, or dashed
/// (the pixel layout, the depth MIP), the legend's sample drawn as two segments apart.
fn draw_line<'a>(chart: &mut Chart<'a>, data: &[(f64, f64)], colour: RGBAColor, label: String, dashed: bool) -> Result<()> {
    let style = colour.stroke_width(2);
    let series = if dashed {
        chart.draw_series(DashedLineSeries::new(data.iter().copied(), 8, 5, style))
    } else {
        chart.draw_series(LineSeries::new(data.iter().copied(), style))
    };
    let gap = if dashed { 5 } else { 0 };
    series.map_err(plot_err)?.label(label).legend(move |(x, y)| {
        EmptyElement::at((x, y)) + PathElement::new(vec![(0, 0), (8, 0)], style) + PathElement::new(vec![(8 + gap, 0), (20, 0)], style)
    });
    chart.draw_series(data.iter().map(|&p| Circle::new(p, 4, colour.filled()))).map_err(plot_err)?;
    Ok(())
}

fn draw_legend<'a>(chart: &mut Chart<'a>) -> Result<()> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(plot_err)
}

/// A technique's colour in the plots: by its place in `Technique::ALL`.
fn technique_colour(t: Technique) -> RGBColor {
    const PALETTE: [RGBColor; 6] = [RGBColor(200, 40, 40), RGBColor(40, 140, 60), RGBColor(40, 70, 200), RGBColor(200, 130, 0), RGBColor(130, 40, 170), RGBColor(0, 150, 160)];
    PALETTE[Technique::ALL.iter().position(|&x| x == t).unwrap_or(0) % PALETTE.len()]
}

/// A variant's marker: every variant has its own shape, given as pixel offsets from its centre.
enum Shape {
    Disc,
    Ring,
    Polygon(&'static [(i32, i32)]),
    Lines(&'static [[(i32, i32); 2]]),
}

fn shape(variant: Variant) -> Shape {
    match variant {
        Variant::Full => Shape::Disc,
        Variant::Separable => Shape::Polygon(&[(0, -7), (6, 5), (-6, 5)]),
        Variant::SeparableGlobal => Shape::Polygon(&[(0, 7), (6, -5), (-6, -5)]),
        Variant::SeparableNaive => Shape::Lines(&[[(-5, -5), (5, 5)], [(-5, 5), (5, -5)]]),
        Variant::SeparablePolar => Shape::Polygon(&[(0, -7), (7, 0), (0, 7), (-7, 0)]),
        Variant::SeparableWholeLines => Shape::Lines(&[[(-7, 0), (7, 0)], [(0, -7), (0, 7)]]),
        Variant::SingleAxis => Shape::Polygon(&[(-5, -5), (5, -5), (5, 5), (-5, 5)]),
        Variant::SingleAxis2k => Shape::Ring,
    }
}

/// The marker at backend pixel `(x, y)` (element types that do not name the backend, so that a
/// legend can hold them).
fn pixel_marker<'a, DB: DrawingBackend>(variant: Variant, (x, y): (i32, i32), colour: RGBColor) -> DynElement<'a, DB, (i32, i32)> {
    let (filled, line) = (colour.filled(), colour.stroke_width(2));
    let shift = |points: &[(i32, i32)]| points.iter().map(|&(dx, dy)| (x + dx, y + dy)).collect::<Vec<_>>();
    match shape(variant) {
        Shape::Disc => Circle::new((x, y), 6, filled).into_dyn(),
        Shape::Ring => Circle::new((x, y), 6, line).into_dyn(),
        Shape::Polygon(points) => Polygon::new(shift(points), filled).into_dyn(),
        Shape::Lines(lines) => PathElement::new([shift(&lines[0]), vec![(x, y)], shift(&lines[1])].concat(), line).into_dyn(),
    }
}

/// `tradeoff.png`: RMSE over GPU time, one marker per configuration (colour: technique, shape:
/// variant), in two panels: against each technique's own reference, with that frontier, and
/// against the mesh truth, with its frontier.
pub fn tradeoff(report: &crate::tradeoff::TradeoffReport, path: &Path) -> Result<()> {
    ensure_font();
    let (w, h) = (1800u32, 760u32);
    let mut buffer = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let caption = format!("Error against time — {} at {}×{}, scene {}", report.device, report.width, report.height, report.scene);
        let root = root.titled(&caption, ("sans-serif", 22)).map_err(plot_err)?;
        let panels = root.split_evenly((1, 2));
        type Pick = fn(&crate::tradeoff::TradeoffRow) -> (f64, bool);
        let views: [(&str, Pick); 2] = [
            ("RMSE against the technique's own reference", |r| (r.rmse_vs_own_reference, r.pareto_own)),
            ("RMSE against the mesh truth", |r| (r.rmse_vs_mesh_truth, r.pareto_mesh)),
        ];
        for (panel, (label, pick)) in panels.iter().zip(views) {
            tradeoff_panel(panel, report, label, pick)?;
        }
        root.present().map_err(plot_err)?;
    }
    save_rgb(path, w, h, buffer)
}

fn tradeoff_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    report: &crate::tradeoff::TradeoffReport,
    y_label: &str,
    pick: fn(&crate::tradeoff::TradeoffRow) -> (f64, bool),
) -> Result<()> {
    let rows = &report.rows;
    let max_t = rows.iter().map(|r| r.ao_blur_ms.median).fold(1e-3, f64::max) * 1.08;
    let max_e = rows.iter().map(|r| pick(r).0).fold(1e-4, f64::max) * 1.1;
    let min_e = rows.iter().map(|r| pick(r).0).fold(f64::INFINITY, f64::min) * 0.9;
    let mut chart = ChartBuilder::on(area)
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..max_t, min_e.min(max_e * 0.5)..max_e)
        .map_err(plot_err)?;
    chart.configure_mesh().x_desc("GPU time of AO + blur, ms (median)").y_desc(y_label).draw().map_err(plot_err)?;
    let colour = technique_colour;
    let mut frontier: Vec<(f64, f64)> = rows.iter().filter(|r| pick(r).1).map(|r| (r.ao_blur_ms.median, pick(r).0)).collect();
    frontier.sort_by(|a, b| a.0.total_cmp(&b.0));
    chart
        .draw_series(LineSeries::new(frontier, BLACK.stroke_width(2)))
        .map_err(plot_err)?
        .label("Pareto frontier")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    for variant in Variant::ALL {
        for r in rows.iter().filter(|r| r.variant == variant) {
            area.draw(&pixel_marker(variant, chart.backend_coord(&(r.ao_blur_ms.median, pick(r).0)), colour(r.technique))).map_err(plot_err)?;
        }
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(plot_err)?
            .label(variant.name())
            .legend(move |(x, y)| pixel_marker(variant, (x + 10, y), BLACK));
    }
    for t in Technique::ALL {
        let c = colour(t);
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(plot_err)?
            .label(t.name())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], c.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(plot_err)?;
    Ok(())
}
