//! Table 1's plots: time against kernel size, and time against radius.

use super::Table1Report;
use crate::ao::technique::{TapLayout, Technique, Variant};
use crate::error::Result;
use crate::experiments::plot::{draw_legend, draw_line, panels_png, plot_err};
use plotters::prelude::*;
use std::path::Path;

/// `time_vs_size.png`: AO time against kernel size, full (O(k²)) and separable (O(k)), one
/// panel per technique.
pub fn time_vs_size(report: &Table1Report, path: &Path) -> Result<()> {
    let caption = format!("AO passes' time vs kernel size — {} at {}×{}", report.device.name, report.width, report.height);
    let techniques = techniques_of(report);
    panels_png(path, (1500, 520), &caption, techniques.len(), |panel, i| {
        let technique = &techniques[i];
        let series = |variant: Variant, layout: TapLayout| -> Vec<(f64, f64)> {
            let mut v: Vec<(f64, f64)> = report
                .results
                .iter()
                .filter(|r| r.technique == *technique && r.variant == variant && r.layout == layout && !r.depth_mip && r.ao_scale == crate::ao::technique::AoScale::Full && !r.deinterleave)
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
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)
    })
}

/// The techniques a report measured, in `Technique::ALL` order: one panel each.
fn techniques_of(report: &Table1Report) -> Vec<Technique> {
    Technique::ALL.into_iter().filter(|t| report.results.iter().any(|r| r.technique == *t)).collect()
}

/// A radius sweep: per technique, the AO passes' time against R's projection in pixels, one line
/// per variant and size (log-scaled radius axis), dashed with the depth MIP.
pub fn time_vs_radius(report: &Table1Report, path: &Path) -> Result<()> {
    let caption = format!("AO passes' time vs radius (world layout) — {} at {}×{}", report.device.name, report.width, report.height);
    let techniques = techniques_of(report);
    let swept: Vec<_> = report.results.iter().filter(|r| r.radius_px.is_some() && r.ao_scale == crate::ao::technique::AoScale::Full && !r.deinterleave).collect();
    let px_range = swept.iter().filter_map(|r| r.radius_px).fold((f32::INFINITY, 0.0f32), |(lo, hi), p| (lo.min(p), hi.max(p)));
    // The radius axis is log2(px), labelled in pixels.
    let (lo, hi) = if px_range.0.is_finite() { ((px_range.0 as f64).log2() - 0.5, (px_range.1 as f64).log2() + 0.5) } else { (0.0, 1.0) };
    panels_png(path, (1500, 520), &caption, techniques.len(), |panel, i| {
        let technique = &techniques[i];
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
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)
    })
}
