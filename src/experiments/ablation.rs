//! The paper's ablations (§3, Figs. 2 and 3) measured: every variant of every technique against
//! the full form on one scene, by RMSE and by the axis-aligned structure of its error.

use crate::error::Result;
use crate::experiments::report::MarkdownTable;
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
/// pattern, blur). Read by clap as `sepao ablation`'s flags, with these `Default`s.
#[derive(Clone, Copy, Debug, clap::Args)]
pub struct AblationOptions {
    #[arg(long, default_value_t = AblationOptions::default().width)]
    pub width: u32,
    #[arg(long, default_value_t = AblationOptions::default().height)]
    pub height: u32,
    #[arg(long, default_value_t = AblationOptions::default().size)]
    pub size: u32,
    /// AO radius (default: the scene's suggestion).
    #[arg(long)]
    pub radius: Option<f32>,
    #[arg(long, default_value_t = AblationOptions::default().pattern)]
    pub pattern: u32,
    #[arg(long)]
    pub no_blur: bool,
}

impl Default for AblationOptions {
    fn default() -> Self {
        let defaults = AoParams::default();
        AblationOptions { width: 1024, height: 768, size: defaults.size, radius: None, pattern: defaults.pattern, no_blur: false }
    }
}

impl AblationOptions {
    /// The parameters every variant shares, on `scene` (not validated).
    pub fn params(&self, scene: &Scene) -> AoParams {
        AoParams { size: self.size, radius: self.radius.unwrap_or(scene.suggested_radius), pattern: self.pattern, blur: !self.no_blur, ..AoParams::default() }
    }
}

/// Renders every variant of every technique and measures it against `full`.
pub fn run(device: &Arc<Device>, scene: &Scene, options: &AblationOptions) -> Result<AblationReport> {
    let (width, height) = (options.width, options.height);
    let base = &options.params(scene);
    base.validate()?;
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
    let mut table = MarkdownTable::new(["technique", "variant", "RMSE vs full", "Yee failing px (verdict)", "FLIP vs full", "error axis anisotropy", "mean AO"]);
    for r in &rows {
        table.row([
            r.technique.to_string(),
            r.variant.to_string(),
            format!("{:.4}", r.rmse_vs_full),
            format!("{} ({})", r.yee_failing_pixels, if r.yee_visible { "visible" } else { "invisible" }),
            format!("{:.4}", r.flip_vs_full),
            if r.error_axis_anisotropy.is_nan() { "–".into() } else { format!("{:.2}", r.error_axis_anisotropy) },
            format!("{:.4}", r.mean_ao),
        ]);
    }
    md.push_str(&table.finish());
    Ok(AblationReport { rows, markdown: md, images: all_images, size: (width, height) })
}
