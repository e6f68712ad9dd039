//! `sepao figures`: the paper's Figs. 2, 3 and 4 regenerated on a scene, for every technique,
//! as captioned PNG panels.
//!
//! - Fig. 2: the full reference, the separable form with per-pixel frames, and with one global
//!   frame.
//! - Fig. 3: one axis with k taps, one axis with 2k taps (the separable form's cost), two axes.
//! - Fig. 4: reference AO, separable AO, their perceptual difference (Yee 2004; white = no
//!   difference, black = visible), and the same three for the final shading.

use crate::error::{Error, Result};
use crate::eval::metrics::{yee, RgbImage, YeeOptions};
use crate::experiments::plot::ensure_font;
use crate::experiments::report::Report;
use crate::gpu::Frame;
use crate::scene::Effect;
use crate::scene::Scene;
use crate::ao::technique::{AoParams, Technique, Variant};
use crate::vk::Device;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One captioned panel: RGB8 pixels.
struct Panel {
    caption: String,
    rgb: Vec<u8>,
}

/// An AO panel, raised to the scene's display power (the differences are measured on the raw AO).
fn grey_panel(caption: String, grey: &[f32], power: f32) -> Panel {
    Panel { caption, rgb: grey.iter().flat_map(|&v| [(v.clamp(0.0, 1.0).powf(power) * 255.0).round() as u8; 3]).collect() }
}

fn mask_panel(caption: String, failed: &[bool]) -> Panel {
    Panel { caption, rgb: failed.iter().flat_map(|&f| [if f { 0 } else { 255 }; 3]).collect() }
}

fn rgba_panel(caption: String, rgba: &[u8]) -> Panel {
    Panel { caption, rgb: rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect() }
}

const CAPTION_H: u32 = 26;
const TITLE_H: u32 = 40;

/// Lays panels out in rows, with a caption above each and a title on top.
fn compose(path: &Path, title: &str, rows: &[Vec<Panel>], w: u32, h: u32) -> Result<()> {
    ensure_font();
    let cols = rows.iter().map(|r| r.len()).max().unwrap_or(1) as u32;
    let (cw, ch) = (cols * w, TITLE_H + rows.len() as u32 * (h + CAPTION_H));
    let bytes = (cw as usize).checked_mul(ch as usize).and_then(|n| n.checked_mul(3));
    let bytes = bytes.ok_or_else(|| Error::InvalidParameter(format!("figure {title:?}: a {cw}×{ch} canvas is too large")))?;
    let mut canvas = vec![255u8; bytes];
    let (wu, cwu) = (w as usize, cw as usize);   // byte offsets in usize: cw × ch × 3 may pass u32
    for (r, row) in rows.iter().enumerate() {
        for (c, panel) in row.iter().enumerate() {
            let (x0, y0) = (c * wu, (TITLE_H + r as u32 * (h + CAPTION_H) + CAPTION_H) as usize);
            for y in 0..h as usize {
                let src = y * wu * 3;
                let dst = ((y0 + y) * cwu + x0) * 3;
                canvas[dst..dst + wu * 3].copy_from_slice(&panel.rgb[src..src + wu * 3]);
            }
        }
    }
    {
        let root = BitMapBackend::with_buffer(&mut canvas, (cw, ch)).into_drawing_area();
        let err = |e: DrawingAreaErrorKind<_>| Error::Other(format!("figure: {e}"));
        root.draw_text(title, &("sans-serif", 22).into_font().color(&BLACK), (10, 10)).map_err(err)?;
        for (r, row) in rows.iter().enumerate() {
            for (c, panel) in row.iter().enumerate() {
                let pos = ((c as u32 * w + 6) as i32, (TITLE_H + r as u32 * (h + CAPTION_H) + 5) as i32);
                root.draw_text(&panel.caption, &("sans-serif", 15).into_font().color(&BLACK), pos).map_err(err)?;
            }
        }
        root.present().map_err(err)?;
    }
    crate::output::write_rgb_png(path, canvas, cw, ch)
}

/// What `sepao figures` renders: every panel at `width × height`, with the variants at size k
/// and radius R (the scene's suggestion where none is given).
#[derive(Clone, Copy, Debug, clap::Args)]
pub struct FiguresOptions {
    #[arg(long, default_value_t = FiguresOptions::default().width)]
    pub width: u32,
    #[arg(long, default_value_t = FiguresOptions::default().height)]
    pub height: u32,
    #[arg(long, default_value_t = FiguresOptions::default().size)]
    pub size: u32,
    #[arg(long)]
    pub radius: Option<f32>,
}

impl Default for FiguresOptions {
    fn default() -> Self {
        FiguresOptions { width: 384, height: 288, size: AoParams::default().size, radius: None }
    }
}

/// One figure: its file name, its title and its rows of panels.
struct Figure {
    file: &'static str,
    title: String,
    rows: Vec<Vec<Panel>>,
}

/// The three figures, rendered; [`Report::write`] lays them out as PNGs.
pub struct FiguresReport {
    figures: Vec<Figure>,
    panel_size: (u32, u32),
}

impl Report for FiguresReport {
    /// fig2_frames.png, fig3_axes.png, fig4_perceptual.png.
    fn write(&self, dir: &Path) -> Result<Vec<PathBuf>> {
        crate::output::create_dir(dir)?;
        let (w, h) = self.panel_size;
        self.figures
            .iter()
            .map(|f| {
                let path = dir.join(f.file);
                compose(&path, &f.title, &f.rows, w, h)?;
                Ok(path)
            })
            .collect()
    }
}

/// Renders the three figures' panels.
pub fn run(device: &Arc<Device>, scene: &Scene, options: &FiguresOptions) -> Result<FiguresReport> {
    let FiguresOptions { width, height, size, radius } = *options;
    let power = scene.settings.ao_power();
    let base = AoParams { size, radius: radius.unwrap_or(scene.suggested_radius), ..AoParams::default() };
    base.validate()?;
    // Two frames serve every panel: one for the AO, one for the final shading; each panel
    // re-records its frame with its own variant (`Frame::set_ao`).
    let ao_frame = std::cell::RefCell::new(Frame::new(device, scene, width, height, &[Effect::Ao, Effect::Blur], &base)?);
    let effects = [Effect::Ao, Effect::Blur, Effect::Shading, Effect::Direct, Effect::Shadows];
    let final_frame = std::cell::RefCell::new(Frame::new(device, scene, width, height, &effects, &base)?);
    let run = |frame: &std::cell::RefCell<Frame>, technique: Technique, variant: Variant| -> Result<()> {
        let mut frame = frame.borrow_mut();
        frame.record_ao(&AoParams { technique, variant, ..base })?;
        frame.run()?;
        Ok(())
    };
    let ao_of = |technique: Technique, variant: Variant| -> Result<Vec<f32>> {
        run(&ao_frame, technique, variant)?;
        ao_frame.borrow().read_ao()
    };
    let final_of = |technique: Technique, variant: Variant| -> Result<Vec<u8>> {
        run(&final_frame, technique, variant)?;
        final_frame.borrow().read_final()
    };
    let yee_grey = |a: &[f32], b: &[f32]| yee(&RgbImage::from_grey(width, height, a), &RgbImage::from_grey(width, height, b), &YeeOptions::default());
    let (mut fig2, mut fig3, mut fig4) = (Vec::new(), Vec::new(), Vec::new());
    for technique in Technique::ALL {
        let t = technique.name();
        let full = ao_of(technique, Variant::Full)?;
        let separable = ao_of(technique, Variant::Separable)?;
        fig2.push(vec![
            grey_panel(format!("{t}: reference (full, {size}×{size})"), &full, power),
            grey_panel(format!("{t}: separable, per-pixel frames"), &separable, power),
            grey_panel(format!("{t}: separable, one global frame"), &ao_of(technique, Variant::SeparableGlobal)?, power),
        ]);
        fig3.push(vec![
            grey_panel(format!("{t}: one axis, {size} taps"), &ao_of(technique, Variant::SingleAxis)?, power),
            grey_panel(format!("{t}: one axis, {} taps", 2 * size), &ao_of(technique, Variant::SingleAxis2k)?, power),
            grey_panel(format!("{t}: two axes (separable)"), &separable, power),
        ]);
        let ao_diff = yee_grey(&full, &separable);
        let final_full = final_of(technique, Variant::Full)?;
        let final_sep = final_of(technique, Variant::Separable)?;
        let final_diff = yee(&RgbImage::from_rgba8(width, height, &final_full), &RgbImage::from_rgba8(width, height, &final_sep), &YeeOptions::default());
        fig4.push(vec![
            grey_panel(format!("{t}: reference AO"), &full, power),
            grey_panel(format!("{t}: separable AO"), &separable, power),
            mask_panel(format!("difference: {} px visible", ao_diff.failing_pixels), &ao_diff.failed),
            rgba_panel(format!("{t}: shading, reference AO"), &final_full),
            rgba_panel(format!("{t}: shading, separable AO"), &final_sep),
            mask_panel(format!("difference: {} px visible", final_diff.failing_pixels), &final_diff.failed),
        ]);
    }
    let scene_note = format!("scene {}, {}×{}, k = {}, R = {}", scene.name, width, height, size, base.radius);
    let figures = vec![
        Figure { file: "fig2_frames.png", title: format!("Fig. 2 — per-pixel against global frames ({scene_note})"), rows: fig2 },
        Figure { file: "fig3_axes.png", title: format!("Fig. 3 — one axis against two ({scene_note})"), rows: fig3 },
        Figure {
            file: "fig4_perceptual.png",
            title: format!("Fig. 4 — reference, separable, perceptual difference (Yee 2004: white = none, black = visible) ({scene_note})"),
            rows: fig4,
        },
    ];
    Ok(FiguresReport { figures, panel_size: (width, height) })
}
