//! The trade-off's plot: error against time, with its frontiers.

use super::TradeoffReport;
use crate::ao::technique::{Technique, Variant};
use crate::error::Result;
use crate::experiments::plot::{panels_png, pixel_marker, plot_err, technique_colour};
use plotters::prelude::*;
use std::path::Path;

/// `tradeoff.png`: RMSE over GPU time, one marker per configuration (colour: technique, shape:
/// variant), in two panels: against each technique's own reference, with that frontier, and
/// against the mesh truth, with its frontier.
pub fn tradeoff(report: &TradeoffReport, path: &Path) -> Result<()> {
    let caption = format!("Error against time — {} at {}×{}, scene {}", report.device, report.width, report.height, report.scene);
    type Pick = fn(&crate::experiments::tradeoff::TradeoffRow) -> (f64, bool);
    let views: [(&str, Pick); 2] = [
        ("RMSE against the technique's own reference", |r| (r.rmse_vs_own_reference, r.pareto_own)),
        ("RMSE against the mesh truth", |r| (r.rmse_vs_mesh_truth, r.pareto_mesh)),
    ];
    panels_png(path, (1800, 760), &caption, views.len(), |panel, i| tradeoff_panel(panel, report, views[i].0, views[i].1))
}

fn tradeoff_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    report: &crate::experiments::tradeoff::TradeoffReport,
    y_label: &str,
    pick: fn(&crate::experiments::tradeoff::TradeoffRow) -> (f64, bool),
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
