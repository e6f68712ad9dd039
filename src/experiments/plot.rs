//! What every plot shares, drawn with plotters into an RGB buffer and saved with `image`: the
//! font (DejaVu Sans, embedded through the `dejavu` crate, so nothing depends on the system's
//! fonts), a technique's colour, a variant's marker, lines and legends. The plots themselves
//! live with the experiment they draw (`table1/plots.rs`, `tradeoff/plots.rs`).

use crate::error::{Error, Result};
use crate::ao::technique::{Technique, Variant};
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


pub(crate) fn plot_err<E: std::fmt::Display>(e: E) -> Error {
    Error::Other(format!("plot: {e}"))
}

pub(crate) type Chart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>;

/// One panel of a figure.
pub(crate) type Panel<'b> = DrawingArea<BitMapBackend<'b>, plotters::coord::Shift>;

/// A `w × h` PNG of `count` panels side by side under `caption`: the canvas, the font, the
/// split and the saving every plot shares. `draw` fills panel i.
pub(crate) fn panels_png(path: &Path, (w, h): (u32, u32), caption: &str, count: usize, mut draw: impl FnMut(&Panel, usize) -> Result<()>) -> Result<()> {
    ensure_font();
    let mut buffer = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let root = root.titled(caption, ("sans-serif", 22)).map_err(plot_err)?;
        for (i, panel) in root.split_evenly((1, count.max(1))).iter().enumerate().take(count) {
            draw(panel, i)?;
        }
        root.present().map_err(plot_err)?;
    }
    crate::output::write_rgb_png(path, buffer, w, h)
}

/// One line of a time plot, with a dot at each point and its legend entry: solid, or dashed
/// (the pixel layout, the depth MIP), the legend's sample drawn as two segments apart.
pub(crate) fn draw_line<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>, data: &[(f64, f64)], colour: RGBAColor, label: String, dashed: bool) -> Result<()> {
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

/// The series' legend, boxed, at `position` of a chart of any coordinates.
pub(crate) fn draw_legend<'a, 'b: 'a, CT: plotters::coord::CoordTranslate>(chart: &mut ChartContext<'a, BitMapBackend<'b>, CT>, position: SeriesLabelPosition) -> Result<()> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(plot_err)
}

/// A technique's colour in the plots: by its place in `Technique::ALL`.
pub(crate) fn technique_colour(t: Technique) -> RGBColor {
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
pub(crate) fn pixel_marker<'a, DB: DrawingBackend>(variant: Variant, (x, y): (i32, i32), colour: RGBColor) -> DynElement<'a, DB, (i32, i32)> {
    let (filled, line) = (colour.filled(), colour.stroke_width(2));
    let shift = |points: &[(i32, i32)]| points.iter().map(|&(dx, dy)| (x + dx, y + dy)).collect::<Vec<_>>();
    match shape(variant) {
        Shape::Disc => Circle::new((x, y), 6, filled).into_dyn(),
        Shape::Ring => Circle::new((x, y), 6, line).into_dyn(),
        Shape::Polygon(points) => Polygon::new(shift(points), filled).into_dyn(),
        Shape::Lines(lines) => PathElement::new([shift(&lines[0]), vec![(x, y)], shift(&lines[1])].concat(), line).into_dyn(),
    }
}
