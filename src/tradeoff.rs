//! What accuracy costs in time: every technique × variant × size, its GPU time (measured by the
//! benchmark's code) and its error against two references — the `full` form at the same size,
//! and the ray-traced AO of the mesh.

use crate::bench::{measure, Spread};
use crate::error::{Error, Result};
use crate::metrics::{flip, psnr, rmse, yee, RgbImage, YeeOptions};
use crate::output;
use crate::render::Renderer;
use crate::scene::Scene;
use crate::technique::{AoParams, Technique, Variant};
use crate::truth::{ray_traced_ao_with_progress, TruthImage, TruthParams};
use crate::vk::Device;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(Clone, Debug)]
pub struct TradeoffOptions {
    pub sizes: Vec<u32>,
    pub width: u32,
    pub height: u32,
    pub radius: Option<f32>,
    pub frames: u32,
    pub warmup: u32,
    /// Rays per pixel of the ray-traced truth.
    pub rays: u32,
    pub seed: u64,
    /// Where the truth is cached (keyed by scene, camera, resolution and parameters).
    pub cache: PathBuf,
    pub quiet: bool,
}

#[derive(Clone, Debug, Serialize)]
pub struct TradeoffRow {
    pub technique: Technique,
    pub variant: Variant,
    pub size: u32,
    /// GPU time of the AO passes and the blur (the image the errors are measured on), median.
    pub ao_ms: f64,
    pub ao_ms_spread: Spread,
    pub rmse_vs_full: f64,
    pub psnr_vs_full: f64,
    /// Percentage of pixels the Yee metric finds visibly different from `full`.
    pub yee_fail_pct_vs_full: f64,
    pub rmse_vs_truth: f64,
    pub psnr_vs_truth: f64,
    pub flip_vs_truth: f64,
    /// Whether no other configuration is both faster and more accurate (against the truth).
    pub pareto: bool,
    /// The same, among the configurations of this row's technique.
    pub pareto_in_technique: bool,
}

#[derive(Clone, Debug, Serialize)]
pub struct TradeoffReport {
    pub device: String,
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub radius: f32,
    pub truth_rays: u32,
    /// RMS standard error of the truth over the pixels with geometry: its own noise floor.
    pub truth_rms_std_error: f64,
    pub rows: Vec<TradeoffRow>,
}

/// FNV-1a, 64 bits: a stable key for the truth cache (std's hasher may change between releases).
fn fnv1a(bytes: &[u8], mut hash: u64) -> u64 {
    for &b in bytes {
        hash ^= b as u64;
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

/// Everything the truth depends on: the mesh it traces against, the G-buffer its rays start from
/// (points and normals: a mesh whose normals change alone gets a new truth), the camera, the
/// resolution and the parameters.
fn truth_key(scene: &Scene, gbuffer: &crate::reference::GBuffer, params: &TruthParams) -> u64 {
    let (width, height) = (gbuffer.width, gbuffer.height);
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    h = fnv1a(scene.name.as_bytes(), h);
    for t in &gbuffer.texels {
        for c in t {
            h = fnv1a(&c.to_le_bytes(), h);
        }
    }
    for p in &scene.mesh.positions {
        for c in p.to_array() {
            h = fnv1a(&c.to_le_bytes(), h);
        }
    }
    for i in &scene.mesh.indices {
        h = fnv1a(&i.to_le_bytes(), h);
    }
    h = fnv1a(format!("{:?}{width}x{height}{:?}", scene.camera, params).as_bytes(), h);
    h
}

/// The ray-traced truth for this G-buffer, from the cache when it holds it.
pub fn cached_truth(scene: &Scene, gbuffer: &crate::reference::GBuffer, params: &TruthParams, cache: &Path, quiet: bool) -> Result<TruthImage> {
    let key = truth_key(scene, gbuffer, params);
    let path = cache.join(format!("truth-{key:016x}.bin"));
    let n = (gbuffer.width * gbuffer.height) as usize;
    if let Ok(bytes) = std::fs::read(&path) {
        if bytes.len() == n * 8 {
            let floats: Vec<f32> = bytes.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
            return Ok(TruthImage { width: gbuffer.width, height: gbuffer.height, ao: floats[..n].to_vec(), std_error: floats[n..].to_vec() });
        }
    }
    let bar = if quiet { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(gbuffer.height as u64) };
    bar.set_message("ray-traced truth (rows)");
    let truth = ray_traced_ao_with_progress(&scene.mesh, &scene.camera, gbuffer, params, &bar);
    bar.finish_and_clear();
    output::create_dir(cache)?;
    let bytes: Vec<u8> = truth.ao.iter().chain(&truth.std_error).flat_map(|f| f.to_le_bytes()).collect();
    std::fs::write(&path, bytes).map_err(|source| Error::Io { path: path.clone(), source })?;
    Ok(truth)
}

/// Marks the rows no other row dominates (faster or as fast, and more accurate or as accurate,
/// strictly better in one), by time and RMSE against the truth: over all rows, and within each
/// technique.
pub fn mark_pareto(rows: &mut [TradeoffRow]) {
    let points: Vec<(Technique, f64, f64)> = rows.iter().map(|r| (r.technique, r.ao_ms, r.rmse_vs_truth)).collect();
    let dominated = |i: usize, same_technique: bool| {
        let (ti, t, e) = points[i];
        points.iter().enumerate().any(|(j, &(tj, t2, e2))| {
            j != i && (!same_technique || tj == ti) && t2 <= t && e2 <= e && (t2 < t || e2 < e)
        })
    };
    for i in 0..rows.len() {
        rows[i].pareto = !dominated(i, false);
        rows[i].pareto_in_technique = !dominated(i, true);
    }
}

pub fn run(device: &Arc<Device>, scene: &Scene, options: &TradeoffOptions) -> Result<TradeoffReport> {
    if options.sizes.is_empty() || options.frames == 0 || options.rays == 0 {
        return Err(Error::InvalidParameter("tradeoff needs at least one size, one frame and one truth ray".into()));
    }
    let radius = options.radius.unwrap_or(scene.suggested_radius);
    let mut renderer = Renderer::new(device, scene, options.width, options.height)?;
    let base = AoParams { radius, ..AoParams::default() };
    for &size in &options.sizes {
        AoParams { size, ..base }.validate()?;
    }
    // The truth: one G-buffer, whatever the AO parameters.
    renderer.record(&AoParams { size: options.sizes[0], ..base })?;
    renderer.run()?;
    let gbuffer = renderer.read_gbuffer()?;
    let mask: Vec<bool> = gbuffer.texels.iter().map(|t| t[3] > 0.0).collect();
    let truth_params = TruthParams { radius, rays: options.rays, seed: options.seed };
    if !options.quiet {
        eprintln!("ray-traced truth: {}×{} × {} rays (cached in {})", options.width, options.height, options.rays, options.cache.display());
    }
    let truth = cached_truth(scene, &gbuffer, &truth_params, &options.cache, options.quiet)?;
    let truth_rgb = RgbImage::from_grey(options.width, options.height, &truth.ao);

    let configs: usize = Technique::ALL.iter().map(|&t| Variant::all_for(t).count()).sum();
    let total = (options.sizes.len() * configs) as u64 * (u64::from(options.warmup) + u64::from(options.frames));
    let bar = if options.quiet { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(total) };
    let mut rows = Vec::new();
    for &size in &options.sizes {
        for technique in Technique::ALL {
            let mut full_image: Option<Vec<f32>> = None;
            for variant in Variant::all_for(technique) {
                let params = AoParams { technique, variant, size, ..base };
                bar.set_message(format!("{technique} {variant} k={size}"));
                let frames = measure(&mut renderer, &params, options.warmup, options.frames, &|| bar.inc(1))?;
                let times: Vec<f64> = frames.iter().filter_map(|f| f.sum_ms(|n| n != "gbuffer")).collect();
                let spread = Spread::of(&times);
                let ao = renderer.read_ao()?;
                output::check_finite("ao", &ao, options.width)?;
                let full = full_image.get_or_insert_with(|| ao.clone()).clone();
                let ao_rgb = RgbImage::from_grey(options.width, options.height, &ao);
                let yee_vs_full = yee(&RgbImage::from_grey(options.width, options.height, &full), &ao_rgb, &YeeOptions::default());
                rows.push(TradeoffRow {
                    technique,
                    variant,
                    size,
                    ao_ms: spread.median,
                    ao_ms_spread: spread,
                    rmse_vs_full: rmse(&ao, &full, &mask),
                    psnr_vs_full: psnr(&ao, &full, &mask),
                    yee_fail_pct_vs_full: 100.0 * yee_vs_full.failing_fraction(),
                    rmse_vs_truth: rmse(&ao, &truth.ao, &mask),
                    psnr_vs_truth: psnr(&ao, &truth.ao, &mask),
                    flip_vs_truth: flip(&truth_rgb, &ao_rgb),
                    pareto: false,
                    pareto_in_technique: false,
                });
            }
        }
    }
    bar.finish_and_clear();
    mark_pareto(&mut rows);
    Ok(TradeoffReport {
        device: device.info.name.clone(),
        scene: scene.name.clone(),
        width: options.width,
        height: options.height,
        radius,
        truth_rays: options.rays,
        truth_rms_std_error: truth.rms_std_error(),
        rows,
    })
}

impl TradeoffReport {
    pub fn csv(&self) -> String {
        let mut s = String::from(
            "technique,variant,size,ao_ms,rmse_vs_full,psnr_vs_full,yee_fail_pct_vs_full,rmse_vs_truth,psnr_vs_truth,flip_vs_truth,pareto,pareto_in_technique\n",
        );
        for r in &self.rows {
            let _ = writeln!(
                s,
                "{},{},{},{:.3},{:.5},{:.2},{:.3},{:.5},{:.2},{:.5},{},{}",
                r.technique,
                r.variant,
                r.size,
                r.ao_ms,
                r.rmse_vs_full,
                r.psnr_vs_full,
                r.yee_fail_pct_vs_full,
                r.rmse_vs_truth,
                r.psnr_vs_truth,
                r.flip_vs_truth,
                r.pareto,
                r.pareto_in_technique
            );
        }
        s
    }

    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "## Accuracy against time — {}\n\nScene `{}`, {}×{}, R = {}; truth: {} cosine-weighted rays a pixel (RMS standard error {:.4}). \
             Time: AO passes + blur, median. Pareto frontier (time vs RMSE against the truth): ★ over all configurations, ☆ within the technique.\n",
            self.device, self.scene, self.width, self.height, self.radius, self.truth_rays, self.truth_rms_std_error
        );
        let _ = writeln!(s, "| technique | variant | k | ms | RMSE vs full | PSNR vs full | Yee fail % vs full | RMSE vs truth | PSNR vs truth | FLIP vs truth | |");
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|");
        for r in &self.rows {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.1} | {:.4} | {} | {:.2} | {:.4} | {:.1} | {:.4} | {} |",
                r.technique,
                r.variant,
                r.size,
                r.ao_ms,
                r.rmse_vs_full,
                if r.psnr_vs_full.is_infinite() { "∞".to_string() } else { format!("{:.1}", r.psnr_vs_full) },
                r.yee_fail_pct_vs_full,
                r.rmse_vs_truth,
                r.psnr_vs_truth,
                r.flip_vs_truth,
                if r.pareto { "★" } else if r.pareto_in_technique { "☆" } else { "" }
            );
        }
        s
    }
}
