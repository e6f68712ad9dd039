//! The paper's ablations (§3, Figs. 2 and 3) measured: every variant of every technique against
//! the full form on one scene, by RMSE and by the axis-aligned structure of its error.

use crate::error::Result;
use crate::eval::metrics::{axis_anisotropy, flip, rmse, yee, RgbImage, YeeOptions};
use crate::output;
use crate::gpu::Frame;
use crate::scene::Scene;
use crate::ao::technique::{AoParams, Technique, Variant};
use crate::vk::Device;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(Clone, Debug, Serialize)]
pub struct VariantError {
    pub technique: Technique,
    pub variant: Variant,
    /// RMSE against `full` (both blurred), over pixels with geometry.
    pub rmse_vs_full: f64,
    /// Axis anisotropy of the error image (variant − full): 1 ≈ isotropic, > 1 axis-aligned.
    pub error_axis_anisotropy: f64,
    /// Yee 2004 against `full`: failing pixels, and whether that is a visible difference.
    pub yee_failing_pixels: usize,
    pub yee_visible: bool,
    /// Mean FLIP error against `full`.
    pub flip_vs_full: f64,
    pub mean_ao: f64,
}

/// What the ablation found: a row per variant, its table, and every variant's AO image.
#[derive(Clone, Debug, Serialize)]
pub struct AblationReport {
    pub rows: Vec<VariantError>,
    #[serde(skip)]
    pub markdown: String,
    #[serde(skip)]
    images: Vec<(Technique, Variant, Vec<f32>)>,
    #[serde(skip)]
    size: (u32, u32),
}

impl crate::experiments::report::Report for AblationReport {
    /// ablation.md, ablation.json, and each variant's AO as `<technique>_<variant>.png`.
    fn write(&self, dir: &Path) -> Result<Vec<PathBuf>> {
        output::create_dir(dir)?;
        let mut files = vec![crate::experiments::report::write_text(dir, "ablation.md", &self.markdown)?];
        let json = dir.join("ablation.json");
        output::write_json(&json, &self.rows)?;
        files.push(json);
        for (technique, variant, ao) in &self.images {
            let png = dir.join(format!("{technique}_{variant}.png"));
            output::write_ao_png(&png, ao, self.size.0, self.size.1, 1.0)?;
            files.push(png);
        }
        Ok(files)
    }
}

/// The ablation's frame: its resolution, and the parameters every variant shares (size, radius,
/// pattern, blur).
#[derive(Clone, Copy, Debug)]
pub struct AblationOptions {
    pub width: u32,
    pub height: u32,
    pub base: AoParams,
}

/// Renders every variant of every technique and measures it against `full`.
pub fn run(device: &Arc<Device>, scene: &Scene, options: &AblationOptions) -> Result<AblationReport> {
    let AblationOptions { width, height, base } = options;
    let (width, height) = (*width, *height);
    let mut frame = Frame::ao_only(device, scene, width, height)?;
    let mut rows = Vec::new();
    let mut all_images = Vec::new();
    // The covered pixels, from the scene's G-buffer, the same for every variant.
    frame.run_gbuffer()?;
    let mask: Vec<bool> = frame.read_gbuffer()?.coverage_mask();
    for technique in Technique::ALL {
        let mut images = Vec::new();
        for variant in Variant::all_for(technique) {
            frame.record_ao(&AoParams { technique, variant, ..*base })?;
            frame.run()?;
            let ao = frame.read_ao()?;
            output::check_finite("ao", &ao, width)?;
            images.push((variant, ao));
        }
        let full = images.iter().find(|(v, _)| *v == Variant::Full).map(|(_, ao)| ao.clone()).unwrap_or_default();
        let full_rgb = RgbImage::from_grey(width, height, &full);
        for (variant, ao) in &images {
            let error: Vec<f32> = ao.iter().zip(&full).map(|(a, f)| a - f).collect();
            let ao_rgb = RgbImage::from_grey(width, height, ao);
            let perceptual = yee(&full_rgb, &ao_rgb, &YeeOptions::default());
            rows.push(VariantError {
                technique,
                variant: *variant,
                rmse_vs_full: rmse(ao, &full, &mask),
                error_axis_anisotropy: if *variant == Variant::Full { f64::NAN } else { axis_anisotropy(&error, width as usize, height as usize) },
                yee_failing_pixels: perceptual.failing_pixels,
                yee_visible: perceptual.visible,
                flip_vs_full: flip(&full_rgb, &ao_rgb),
                mean_ao: ao.iter().map(|&v| v as f64).sum::<f64>() / ao.len() as f64,
            });
        }
        all_images.extend(images.into_iter().map(|(variant, ao)| (technique, variant, ao)));
    }
    let mut md = String::new();
    let _ = writeln!(
        md,
        "Variants against `full` — {}, scene `{}`, {}×{}, k = {}, radius {}, pattern {}×{}, blur {}\n",
        device.info.name, scene.name, width, height, base.size, base.radius, base.pattern, base.pattern, if base.blur { "on" } else { "off" }
    );
    let _ = writeln!(md, "| technique | variant | RMSE vs full | Yee failing px (verdict) | FLIP vs full | error axis anisotropy | mean AO |\n|---|---|---|---|---|---|---|");
    for r in &rows {
        let _ = writeln!(
            md,
            "| {} | {} | {:.4} | {} ({}) | {:.4} | {} | {:.4} |",
            r.technique,
            r.variant,
            r.rmse_vs_full,
            r.yee_failing_pixels,
            if r.yee_visible { "visible" } else { "invisible" },
            r.flip_vs_full,
            if r.error_axis_anisotropy.is_nan() { "–".into() } else { format!("{:.2}", r.error_axis_anisotropy) },
            r.mean_ao
        );
    }
    Ok(AblationReport { rows, markdown: md, images: all_images, size: (width, height) })
}
