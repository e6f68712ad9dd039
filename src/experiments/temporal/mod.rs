//! Accuracy across frames (`sepao temporal`): every technique × variant × size accumulated over
//! frames whose interleaved frames turn from one to the next (`AoParams::frame_index`), along a
//! camera path, through the accumulation pass (`ao::temporal`). At each number of frames
//! accumulated asked for, the error:
//!
//! - against **converged `full`**: the technique's full form at the same size, accumulated at
//!   the same camera until it stops changing ([`TemporalOptions::converge_tolerance`]) — the
//!   form the cheaper ones are meant to approach;
//! - against the technique's **own dense reference** (`cpu::dense_reference`, a CPU
//!   integration per image, cached): at the still camera, or on a moving path at each sampled
//!   frame's camera;
//! - on a moving path, at the **disoccluded pixels** as well: those whose history was rejected
//!   along the way (their frame count below the frames run), against a converged `full` of that
//!   frame's own camera.
//!
//! Averaging N frames divides a form's variance by about N and leaves its bias, so the error's
//! square is fitted as b² + v / N over the frame counts: b is the form's bias against converged
//! `full`, v its single-frame variance. Each frame's GPU time (AO passes, blur, accumulation) is
//! its timestamps; the total to reach an error is frames × the median frame.

pub mod path;
pub mod plots;
pub mod sources;

pub use path::CameraPath;

use crate::ao::temporal::{Accumulator, BlurOrder, Temporal, FRAME_SEQUENCE_PERIOD};
use crate::ao::overrides::AoRun;
use crate::ao::technique::{AoParams, BlurKind, TapDepth, TapLayout, Technique, Variant};
use crate::ao::{GBuffer, PassId};
use crate::cpu::{dense_reference, dense_reference_name};
use crate::cpu::reference_cache::ReferenceCache;
use crate::cpu::truth::TruthImage;
use crate::error::{Error, Result};
use crate::eval::metrics::{rmse, yee, RgbImage, YeeOptions};
use crate::experiments::render::{BLANK_AO, BLANK_COVERAGE};
use crate::experiments::report::{csv_text, Fixed, MarkdownTable};
use crate::experiments::timing::Spread;
use crate::gpu::Frame;
use crate::progress::Progress;
use crate::scene::{Camera, Scene};
use crate::vk::Device;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Options of `sepao temporal`, read by clap as its flags: their doc comments are its `--help`,
/// their defaults these `Default`s.
#[derive(Clone, Debug, clap::Args)]
pub struct TemporalOptions {
    #[arg(long, value_delimiter = ',', default_values_t = TemporalOptions::default().sizes)]
    pub sizes: Vec<u32>,
    /// Frame counts at which the error is measured (rising; the last is how many frames run).
    #[arg(long, value_delimiter = ',', default_values_t = TemporalOptions::default().frames)]
    pub frames: Vec<u32>,
    /// static, orbit (0.5° a frame about the target) or dolly (towards the target).
    #[arg(long, default_value_t = TemporalOptions::default().path)]
    pub path: CameraPath,
    #[arg(long, value_delimiter = ',', default_values_t = TemporalOptions::default().techniques)]
    pub techniques: Vec<Technique>,
    /// Variants, each where it applies (default: all).
    #[arg(long, value_delimiter = ',', default_values_t = TemporalOptions::default().variants, hide_default_value = true)]
    pub variants: Vec<Variant>,
    #[arg(long, default_value_t = TemporalOptions::default().width)]
    pub width: u32,
    #[arg(long, default_value_t = TemporalOptions::default().height)]
    pub height: u32,
    /// How every configuration's AO runs (radius, pattern, layout, depth MIP, taps, blur), over
    /// the library's defaults; what chooses it (technique, variant, size) is the lists'.
    #[command(flatten)]
    pub ao: AoRun,
    // Whether the plans blur (each frame, or the accumulated AO: `temporal.blur`).
    /// No blur at all.
    #[arg(long = "no-blur", id = "no_blur", action = clap::ArgAction::SetFalse)]
    pub blur: bool,
    /// The accumulation's settings: its history N, where the blur runs, how it reads, clips,
    /// rejects and weighs the history.
    #[command(flatten)]
    pub temporal: Temporal,
    /// Take a moving camera's error apart instead (lag, resampling, rejection and their shares,
    /// for the first technique and size, on converged `full` at every camera of the path):
    /// DIR/sources.{md,json}.
    #[arg(long)]
    pub sources: bool,
    /// The first accumulator (bilinear history, no clip, fixed rejection, one N for the frame),
    /// as the stored runs before #34 ran it; a choice given by its own flag still holds.
    #[arg(long)]
    pub classic: bool,
    /// Converged full: doubling its frames changes it by less than this RMSE.
    #[arg(long, default_value_t = TemporalOptions::default().converge_tolerance)]
    pub converge_tolerance: f64,
    /// Converged full: at most this many frames.
    #[arg(long, default_value_t = TemporalOptions::default().converge_max)]
    pub converge_max: u32,
    /// Where the own references are cached.
    #[arg(long, default_value_os_t = TemporalOptions::default().cache)]
    pub cache: PathBuf,
}

impl Default for TemporalOptions {
    fn default() -> Self {
        TemporalOptions {
            sizes: vec![AoParams::default().size],
            frames: vec![1, 2, 4, 8, 16, 32, 64],
            path: CameraPath::Static,
            techniques: Technique::ALL.to_vec(),
            variants: Variant::ALL.to_vec(),
            width: 256,
            height: 192,
            ao: AoRun::default(),
            blur: true,
            temporal: Temporal::default(),
            classic: false,
            sources: false,
            converge_tolerance: 2e-4,
            converge_max: 256,
            cache: PathBuf::from(super::DEFAULT_CACHE),
        }
    }
}

impl TemporalOptions {
    /// Checks the options before a device opens.
    pub fn check(&self) -> Result<()> {
        let invalid = |m: String| Err(Error::InvalidParameter(m));
        if self.frames.is_empty() || self.frames.contains(&0) {
            return invalid(format!("--frames {:?}: give one or more frame counts, each at least 1", self.frames));
        }
        if self.frames.windows(2).any(|w| w[0] >= w[1]) {
            return invalid(format!("--frames {:?}: the frame counts must rise", self.frames));
        }
        let last = *self.frames.last().unwrap_or(&1);
        if last > CONVERGE_FIRST_INDEX || self.converge_max > FRAME_SEQUENCE_PERIOD - CONVERGE_FIRST_INDEX {
            return invalid(format!(
                "{last} frames (and a convergence of at most {}): the rotation sequence has {FRAME_SEQUENCE_PERIOD} frames, the first {CONVERGE_FIRST_INDEX} for the configurations and the rest for converged full",
                self.converge_max
            ));
        }
        if self.sizes.is_empty() || self.techniques.is_empty() || self.variants.is_empty() {
            return invalid("temporal needs at least one size, technique and variant".into());
        }
        if !(self.converge_tolerance.is_finite() && self.converge_tolerance > 0.0) || self.converge_max < 2 {
            return invalid(format!("convergence tolerance {} and at most {} frames: a positive tolerance and at least 2 frames", self.converge_tolerance, self.converge_max));
        }
        self.temporal.validate()?;
        for &size in &self.sizes {
            AoParams { size, ..AoParams::default() }.validate()?;
        }
        Ok(())
    }
}

/// The error after `frames` frames accumulated.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Sample {
    pub frames: u32,
    /// Frames × the median frame's GPU time.
    pub total_ms: f64,
    pub rmse_vs_full: f64,
    pub yee_failing_pixels_vs_full: usize,
    pub yee_visible_vs_full: bool,
    /// Against the technique's own dense reference at the sample's camera.
    pub rmse_vs_own: Option<f64>,
    /// Moving paths: the covered pixels whose history was rejected along the path, as a
    /// fraction of the covered pixels, and the RMSE there against converged `full`.
    pub disoccluded_fraction: Option<f64>,
    pub rmse_disoccluded: Option<f64>,
}

/// One technique × variant × size, across frames.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TemporalRow {
    pub technique: Technique,
    pub variant: Variant,
    pub size: u32,
    /// GPU time of one frame: AO passes, blur and accumulation (median over every frame run).
    pub frame_ms: Spread,
    /// The accumulation pass alone.
    pub accumulate_ms: Spread,
    pub samples: Vec<Sample>,
    /// RMSE² ≈ bias² + variance / N fitted over the samples (least squares in 1/N; bias² ≥ 0).
    #[serde(deserialize_with = "nan_from_null")]
    pub fitted_bias: f64,
    #[serde(deserialize_with = "nan_from_null")]
    pub fitted_single_frame_noise: f64,
    /// d log RMSE / d log N between the first two samples and between the last two.
    #[serde(deserialize_with = "nan_from_null")]
    pub slope_first: f64,
    #[serde(deserialize_with = "nan_from_null")]
    pub slope_last: f64,
    /// The fewest frames among the samples whose RMSE against converged `full` is at most
    /// single-frame `full`'s at the same size, and their total GPU time.
    pub frames_to_single_full: Option<u32>,
    pub ms_to_single_full: Option<f64>,
}

/// A number as the JSON stores it: serde_json writes NaN (a slope through a zero error) as null.
fn nan_from_null<'de, D: serde::Deserializer<'de>>(deserializer: D) -> std::result::Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(deserializer)?.unwrap_or(f64::NAN))
}

/// Converged `full` of one technique and size (at the path's first camera).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Converged {
    pub technique: Technique,
    pub size: u32,
    pub frames: u32,
    /// RMSE between the image after `frames` and after `frames / 2`; none where `frames` was the
    /// first image compared (a `converge_max` of 4 or less).
    pub last_change: Option<f64>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TemporalReport {
    pub device: String,
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub radius: f32,
    pub path: CameraPath,
    pub blur: bool,
    /// Which blur, and what the taps read.
    pub blur_kind: BlurKind,
    pub tap_depth: TapDepth,
    /// The pattern side, the tap layout and the depth MIP (absent from reports written before
    /// they were options: those ran the defaults).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pattern: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layout: Option<TapLayout>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_mip: Option<bool>,
    pub temporal: Temporal,
    pub frames: Vec<u32>,
    pub converge_tolerance: f64,
    pub converged: Vec<Converged>,
    /// Device memory of the accumulation (its output, the history twice, the previous
    /// G-buffer), bytes, and the AO passes' memory with it, for the largest plan.
    pub temporal_memory_bytes: u64,
    pub ao_memory_bytes: u64,
    pub rows: Vec<TemporalRow>,
}

/// RMSE² = b² + v/N fitted by least squares in x = 1/N; (b, √v), both ≥ 0.
pub fn fit_bias_variance(samples: &[(f64, f64)]) -> (f64, f64) {
    let n = samples.len() as f64;
    if samples.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let pts: Vec<(f64, f64)> = samples.iter().map(|&(frames, e)| (1.0 / frames, e * e)).collect();
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let (mut v, mut b2) = if sxx > 0.0 { let v = sxy / sxx; (v, my - v * mx) } else { (0.0, my) };
    if b2 < 0.0 {
        // no bias: v / N alone, through the origin
        b2 = 0.0;
        v = pts.iter().map(|p| p.0 * p.1).sum::<f64>() / pts.iter().map(|p| p.0 * p.0).sum::<f64>();
    }
    if v < 0.0 {
        v = 0.0;
        b2 = my;
    }
    (b2.sqrt(), v.sqrt())
}

/// d log RMSE / d log N between two samples; NaN where an error is 0.
fn slope(a: &Sample, b: &Sample) -> f64 {
    if !(a.rmse_vs_full > 0.0 && b.rmse_vs_full > 0.0) {
        return f64::NAN;
    }
    (b.rmse_vs_full.ln() - a.rmse_vs_full.ln()) / ((b.frames as f64).ln() - (a.frames as f64).ln())
}

/// What one accumulation run hands back at each sample.
struct Accumulated {
    /// (frames, AO, history) at each sample.
    images: Vec<(u32, Vec<f32>, Vec<[f32; 2]>)>,
    frame_ms: Vec<f64>,
    accumulate_ms: Vec<f64>,
}

/// Runs `params` (which accumulate) for `frames` frames along `path` from `start`, the frame
/// index counting up, reading the AO and the history after each frame in `samples`.
fn accumulate(frame: &mut Frame, params: &AoParams, path: CameraPath, start: &Camera, bounds: (glam::Vec3, glam::Vec3), frames: u32, samples: &[u32], tick: &dyn Fn()) -> Result<Accumulated> {
    frame.set_camera(path.camera(start, 0, bounds))?;
    frame.set_ao(params)?;
    let mut out = Accumulated { images: Vec::new(), frame_ms: Vec::new(), accumulate_ms: Vec::new() };
    for n in 0..frames {
        if n == 0 || path.moves() {
            frame.set_camera(path.camera(start, n, bounds))?;
            frame.record()?;
        }
        frame.set_frame_index(n % FRAME_SEQUENCE_PERIOD)?;
        let timings = frame.run()?;
        if let Some(ms) = timings.sum_ms(|p| p != PassId::Gbuffer) {
            out.frame_ms.push(ms);
        }
        if let Some(ms) = timings.sum_ms(|p| p == PassId::AoAccumulate) {
            out.accumulate_ms.push(ms);
        }
        if samples.contains(&(n + 1)) {
            out.images.push((n + 1, frame.read_ao()?, frame.read_history()?));
        }
        tick();
    }
    Ok(out)
}

/// The frame index converged `full` starts at: half the sequence away from the frames the
/// configurations run (0, 1, …), so that the reference shares no frame with `full`'s own curve
/// (which would otherwise reach it exactly).
pub const CONVERGE_FIRST_INDEX: u32 = FRAME_SEQUENCE_PERIOD / 2;

/// `full` at `camera`, accumulated over frames [`CONVERGE_FIRST_INDEX`], … until the image after
/// n frames and after 2n (n ≥ 4) differ by less than `tolerance` RMSE over `mask`, or `max`
/// frames.
fn converge(frame: &mut Frame, params: &AoParams, camera: &Camera, tolerance: f64, max: u32, tick: &dyn Fn()) -> Result<(Vec<f32>, u32, Option<f64>)> {
    frame.set_camera(*camera)?;
    frame.set_ao(&AoParams { variant: Variant::Full, temporal: Some(Temporal { history: max, ..params.temporal.unwrap_or_default().choosing(Accumulator::CLASSIC) }), ..*params })?;
    frame.record()?;
    let mut checkpoint: Option<Vec<f32>> = None;
    let mut mask: Option<Vec<bool>> = None;
    for n in 0..max {
        frame.set_frame_index(CONVERGE_FIRST_INDEX + n)?;
        frame.run()?;
        tick();
        let done = n + 1;
        if done >= 4 && done.is_power_of_two() || done == max {
            let image = frame.read_ao()?;
            let mask = mask.get_or_insert_with(|| frame.read_gbuffer().map(|g| g.coverage_mask()).unwrap_or_default());
            let change = checkpoint.as_ref().map(|previous| rmse(previous, &image, mask));
            if change.is_some_and(|c| c < tolerance) || done == max {
                return Ok((image, done, change));
            }
            checkpoint = Some(image);
        }
    }
    Err(Error::Other("converge: no frames".into()))
}

pub fn run(device: &Arc<Device>, scene: &Scene, options: &TemporalOptions, progress: &dyn Progress) -> Result<TemporalReport> {
    options.check()?;
    let base = AoParams { blur: options.blur, temporal: Some(options.temporal), ..options.ao.resolve(scene.suggested_radius) };
    let radius = base.radius;
    let bounds = scene.mesh.bounds();
    let start = scene.camera;
    let (w, h) = (options.width, options.height);
    let mut frame = Frame::ao_only(device, scene, w, h)?;
    let frames = *options.frames.last().unwrap_or(&1);
    let configs: Vec<AoParams> = options
        .sizes
        .iter()
        .flat_map(|&size| {
            options.techniques.iter().flat_map(move |&technique| {
                options.variants.iter().filter(move |v| v.applies_to(technique)).map(move |&variant| AoParams { technique, variant, size, ..base })
            })
        })
        .collect();
    for c in &configs {
        c.validate()?;
    }
    let rgb = |image: &[f32]| RgbImage::from_grey(w, h, image);

    // The own references: on the still camera's G-buffer, or on each sampled frame's (below).
    let own_reference = |gbuffer: &GBuffer, technique: Technique| -> Result<Vec<f32>> {
        let cache = ReferenceCache::new(&options.cache, scene, gbuffer);
        let image = cache.get_or_compute("own-reference", &dense_reference_name(technique, radius, base.thickness), || {
            let ao = dense_reference(gbuffer, technique, radius, base.thickness);
            TruthImage { width: gbuffer.width, height: gbuffer.height, std_error: vec![0.0; ao.len()], ao, bent: Vec::new() }
        })?;
        Ok(image.ao)
    };
    let mut own: HashMap<(Technique, u32), Vec<f32>> = HashMap::new();
    if !options.path.moves() {
        progress.message("own references (cached)");
        frame.set_camera(start)?;
        frame.run_gbuffer()?;
        let gbuffer = frame.read_gbuffer()?;
        for &t in &options.techniques {
            own.insert((t, 0), own_reference(&gbuffer, t)?);
        }
    }

    // Converged full: at the still camera, or at each sampled frame's camera of the path. A
    // camera that sees (almost) nothing, or only unoccluded surface, would give errors that
    // measure nothing: refuse it before the long part of the run, as `render` warns of it.
    let cameras: Vec<u32> = if options.path.moves() { options.frames.iter().map(|f| f - 1).collect() } else { vec![0] };
    let blind = |frames: &[u32], what: &str| {
        Error::InvalidParameter(format!(
            "temporal: the {} camera of scene {:?} {what} after frame(s) {} (it has moved into or past the scene's surfaces); measure fewer frames (--frames) or take another --path",
            options.path,
            scene.name,
            frames.iter().map(|n| (n + 1).to_string()).collect::<Vec<_>>().join(", ")
        ))
    };
    let mut uncovered = Vec::new();
    for &n in &cameras {
        frame.set_camera(options.path.camera(&start, n, bounds))?;
        frame.run_gbuffer()?;
        let mask = frame.read_gbuffer()?.coverage_mask();
        if (mask.iter().filter(|&&m| m).count() as f64) < BLANK_COVERAGE * mask.len() as f64 {
            uncovered.push(n);
        }
    }
    if !uncovered.is_empty() {
        return Err(blind(&uncovered, &format!("covers under {:.0} % of the pixels", 100.0 * BLANK_COVERAGE)));
    }
    let full_keys: Vec<(Technique, u32)> = options.sizes.iter().flat_map(|&k| options.techniques.iter().map(move |&t| (t, k))).collect();
    progress.stage("converged full (frames, at most)", (full_keys.len() * cameras.len()) as u64 * options.converge_max as u64);
    let mut converged_full: HashMap<(Technique, u32, u32), (Vec<f32>, Vec<bool>)> = HashMap::new();
    let mut converged = Vec::new();
    for &(technique, size) in &full_keys {
        for &n in &cameras {
            let camera = options.path.camera(&start, n, bounds);
            let params = AoParams { technique, size, ..base };
            let (image, took, change) = converge(&mut frame, &params, &camera, options.converge_tolerance, options.converge_max, &|| progress.advance(1))?;
            let gbuffer = frame.read_gbuffer()?;
            let mask = gbuffer.coverage_mask();
            if !image.iter().zip(&mask).any(|(&ao, &m)| m && ao <= BLANK_AO) {
                return Err(blind(&[n], &format!("sees only unoccluded surface (converged `full` has no covered pixel below {BLANK_AO:.4})")));
            }
            if !own.contains_key(&(technique, n)) {
                own.insert((technique, n), own_reference(&gbuffer, technique)?);
            }
            if n == 0 {
                converged.push(Converged { technique, size, frames: took, last_change: change });
            }
            converged_full.insert((technique, size, n), (image, mask));
        }
    }
    progress.finish();

    progress.stage("accumulating (frames)", configs.len() as u64 * frames as u64);
    let mut rows = Vec::new();
    let (mut temporal_memory, mut ao_memory) = (0, 0);
    for params in &configs {
        progress.message(&format!("{} {} k={}", params.technique, params.variant, params.size));
        let run = accumulate(&mut frame, params, options.path, &start, bounds, frames, &options.frames, &|| progress.advance(1))?;
        if let Some(prepared) = frame.ao_params() {
            let plan = crate::ao::plan::Plan::new(&prepared, frame.intrinsics, w, h);
            temporal_memory = temporal_memory.max(frame.temporal_memory_bytes(&plan)?);
            ao_memory = ao_memory.max(frame.ao_memory_bytes(&plan)?);
        }
        let frame_ms = Spread::of(&run.frame_ms);
        let mut samples = Vec::new();
        for (done, ao, history) in &run.images {
            let camera_frame = if options.path.moves() { done - 1 } else { 0 };
            let (full, mask) = converged_full.get(&(params.technique, params.size, camera_frame)).ok_or_else(|| Error::Other("temporal: converged full missing".into()))?;
            let perceptual = yee(&rgb(full), &rgb(ao), &YeeOptions::default());
            let (disoccluded_fraction, rmse_disoccluded) = if options.path.moves() {
                // The frames an unbroken history holds: the adaptive blend caps a moving pixel's
                // at the moving N (and cuts a clipped one's count, which this counts too).
                let t = &options.temporal;
                let cap = if t.blend == crate::ao::temporal::HistoryBlend::Adaptive { t.moving_history.min(t.history) } else { t.history };
                let expected = (*done).min(cap) as f32;
                let rejected: Vec<bool> = history.iter().zip(mask).map(|(h, &m)| m && h[1] < expected - 0.5).collect();
                let count = rejected.iter().filter(|&&r| r).count();
                let covered = mask.iter().filter(|&&m| m).count().max(1);
                (Some(count as f64 / covered as f64), (count > 0).then(|| rmse(ao, full, &rejected)))
            } else {
                (None, None)
            };
            samples.push(Sample {
                frames: *done,
                total_ms: *done as f64 * frame_ms.median,
                rmse_vs_full: rmse(ao, full, mask),
                yee_failing_pixels_vs_full: perceptual.failing_pixels,
                yee_visible_vs_full: perceptual.visible,
                rmse_vs_own: own.get(&(params.technique, camera_frame)).map(|r| rmse(ao, r, mask)),
                disoccluded_fraction,
                rmse_disoccluded,
            });
        }
        let fit: Vec<(f64, f64)> = samples.iter().map(|s| (s.frames as f64, s.rmse_vs_full)).collect();
        let (fitted_bias, fitted_single_frame_noise) = fit_bias_variance(&fit);
        let (slope_first, slope_last) = match samples.len() {
            0 | 1 => (f64::NAN, f64::NAN),
            n => (slope(&samples[0], &samples[1]), slope(&samples[n - 2], &samples[n - 1])),
        };
        rows.push(TemporalRow {
            technique: params.technique,
            variant: params.variant,
            size: params.size,
            frame_ms,
            accumulate_ms: Spread::of(&run.accumulate_ms),
            samples,
            fitted_bias,
            fitted_single_frame_noise,
            slope_first,
            slope_last,
            frames_to_single_full: None,
            ms_to_single_full: None,
        });
    }
    progress.finish();
    mark_single_full(&mut rows);
    Ok(TemporalReport {
        device: device.info.name.clone(),
        scene: scene.name.clone(),
        width: w,
        height: h,
        radius,
        path: options.path,
        blur: options.blur,
        blur_kind: base.blur_kind,
        tap_depth: base.tap_depth,
        pattern: Some(base.pattern),
        layout: Some(base.layout),
        depth_mip: Some(base.depth_mip),
        temporal: options.temporal,
        frames: options.frames.clone(),
        converge_tolerance: options.converge_tolerance,
        converged,
        temporal_memory_bytes: temporal_memory,
        ao_memory_bytes: ao_memory,
        rows,
    })
}

/// For every row, the fewest sampled frames that bring it within single-frame `full`'s error
/// (its technique and size), and their total time.
fn mark_single_full(rows: &mut [TemporalRow]) {
    let single: HashMap<(Technique, u32), f64> = rows
        .iter()
        .filter(|r| r.variant == Variant::Full)
        .filter_map(|r| r.samples.iter().find(|s| s.frames == 1).map(|s| ((r.technique, r.size), s.rmse_vs_full)))
        .collect();
    for r in rows {
        if let Some(&target) = single.get(&(r.technique, r.size)) {
            if let Some(s) = r.samples.iter().find(|s| s.rmse_vs_full <= target) {
                r.frames_to_single_full = Some(s.frames);
                r.ms_to_single_full = Some(s.total_ms);
            }
        }
    }
}

impl TemporalReport {
    /// A stored `temporal.json`, to write its tables and plots again without measuring.
    pub fn read(path: &Path) -> Result<TemporalReport> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
        serde_json::from_str(&text).map_err(|e| Error::InvalidParameter(format!("{}: not a temporal.json this version can read: {e}", path.display())))
    }

    fn full_frame_ms(&self, technique: Technique, size: u32) -> Option<f64> {
        self.rows.iter().find(|r| r.technique == technique && r.size == size && r.variant == Variant::Full).map(|r| r.frame_ms.median)
    }

    /// temporal.csv: a [`CsvRow`] per configuration and frame count.
    pub fn csv(&self) -> Result<String> {
        csv_text(self.rows.iter().flat_map(|r| r.samples.iter().map(move |x| CsvRow::of(r, x))))
    }

    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let t = &self.temporal;
        let _ = writeln!(
            s,
            "## Accuracy across frames — {}\n\nScene `{}`, {}×{}, R = {}, camera path `{}`; {}; history N = {} (a running mean for N frames, then weight 1/N), \
             {}. Frame n runs with frame index n (the interleaved \
             frames turned by the golden-ratio sequence). Errors over the covered pixels against converged `full` (the full form of the same technique and k, \
             accumulated at the same camera, over frames {}… of the sequence, until doubling its frames changes it by less than RMSE {:e}){}. Accumulation memory: {:.2} MiB \
             (AO passes with it: {:.2} MiB).\n",
            self.device,
            self.scene,
            self.width,
            self.height,
            self.radius,
            self.path,
            {
                let blur = format!("the {} blur", self.blur_kind);
                let taps = format!("taps read {}", self.tap_depth);
                let defaults = AoParams::default();
                let mut rest = String::new();
                if let Some(m) = self.pattern.filter(|&m| m != defaults.pattern) {
                    rest.push_str(&format!(", pattern {m}×{m}"));
                }
                if let Some(layout) = self.layout.filter(|&l| l != defaults.layout) {
                    rest.push_str(&format!(", {layout} layout"));
                }
                if self.depth_mip == Some(true) {
                    rest.push_str(", far taps on the depth MIP");
                }
                if self.blur { format!("{blur} {} the accumulation, {taps}{rest}", if t.blur == BlurOrder::Before { "before" } else { "after" }) } else { format!("no blur, {taps}{rest}") }
            },
            t.history,
            t.describe(),
            CONVERGE_FIRST_INDEX,
            self.converge_tolerance,
            if self.path.moves() { if self.temporal.blend == crate::ao::temporal::HistoryBlend::Adaptive { "; disoccluded: the covered pixels whose frame count is below what an unbroken history holds (the frames run, at most the moving N): their history was rejected on the way, or its count cut by the clip" } else { "; disoccluded: the covered pixels whose frame count is below the frames run (their history was rejected on the way)" } } else { "; own: the technique's own dense reference" },
            self.temporal_memory_bytes as f64 / (1 << 20) as f64,
            self.ao_memory_bytes as f64 / (1 << 20) as f64,
        );
        let _ = writeln!(s, "Converged `full`: {}.\n", self.converged.iter().map(|c| match c.last_change {
                Some(change) => format!("{} k={} after {} frames (last change {change:.2e})", c.technique, c.size, c.frames),
                None => format!("{} k={} after {} frames (no earlier image to compare)", c.technique, c.size, c.frames),
            }).collect::<Vec<_>>().join("; "));
        let _ = writeln!(s, "### Error against frames accumulated\n\nRMSE against converged `full` (Yee failing pixels){}.\n", if self.path.moves() { " · RMSE against the own reference at that frame's camera (where measured) · RMSE at the disoccluded pixels [their share]" } else { " · RMSE against the own reference" });
        let frames = self.frames.iter().map(|f| f.to_string());
        let mut table = MarkdownTable::new(["technique", "variant", "k", "ms / frame (accumulation)"].into_iter().map(String::from).chain(frames).chain(["fitted bias", "1-frame noise", "slope first / last"].map(String::from)));
        for r in &self.rows {
            let mut cells = vec![r.technique.to_string(), r.variant.to_string(), r.size.to_string(), format!("{:.2} ± {:.2} ({:.2})", r.frame_ms.median, r.frame_ms.mad, r.accumulate_ms.median)];
            for x in &r.samples {
                let own = x.rmse_vs_own.map_or(String::new(), |o| format!(" · {o:.4}"));
                let disoccluded = match (x.rmse_disoccluded, x.disoccluded_fraction) {
                    (Some(d), Some(f)) => format!(" · {d:.4} [{:.1} %]", 100.0 * f),
                    (None, Some(_)) => " · – [0 %]".to_string(),
                    _ => String::new(),
                };
                let extra = own + &disoccluded;
                cells.push(format!("{:.4} ({}){extra}", x.rmse_vs_full, x.yee_failing_pixels_vs_full));
            }
            cells.extend([format!("{:.4}", r.fitted_bias), format!("{:.4}", r.fitted_single_frame_noise), format!("{:.2} / {:.2}", r.slope_first, r.slope_last)]);
            table.row(cells);
        }
        s.push_str(&table.finish());
        let _ = writeln!(s, "\n### Frames to single-frame `full`\n\nThe fewest sampled frames whose RMSE against converged `full` is at most single-frame `full`'s (same technique and k), and their GPU time against one frame of `full`.\n");
        let mut table = MarkdownTable::new(["technique", "variant", "k", "single-frame RMSE", "frames", "total ms", "one `full` frame, ms"]);
        for r in &self.rows {
            let single = r.samples.first().map_or(f64::NAN, |x| x.rmse_vs_full);
            let full = self.full_frame_ms(r.technique, r.size).unwrap_or(f64::NAN);
            let (frames, ms) = match (r.frames_to_single_full, r.ms_to_single_full) {
                (Some(f), Some(ms)) => (f.to_string(), format!("{ms:.1}")),
                _ => (format!("> {}", self.frames.last().unwrap_or(&0)), "–".to_string()),
            };
            table.row([r.technique.to_string(), r.variant.to_string(), r.size.to_string(), format!("{single:.4}"), frames, ms, format!("{full:.1}")]);
        }
        s.push_str(&table.finish());
        s
    }
}

/// A row of temporal.csv: one configuration after one number of frames, rounded as the columns
/// have it.
#[derive(Serialize)]
pub struct CsvRow {
    pub technique: Technique,
    pub variant: Variant,
    pub size: u32,
    pub frames: u32,
    pub frame_ms: Fixed<3>,
    pub frame_ms_mad: Fixed<3>,
    pub accumulate_ms: Fixed<3>,
    pub total_ms: Fixed<2>,
    pub rmse_vs_full: Fixed<6>,
    pub yee_failing_pixels_vs_full: usize,
    pub rmse_vs_own: Option<Fixed<6>>,
    pub disoccluded_fraction: Option<Fixed<6>>,
    pub rmse_disoccluded: Option<Fixed<6>>,
}

impl CsvRow {
    fn of(r: &TemporalRow, x: &Sample) -> CsvRow {
        CsvRow {
            technique: r.technique,
            variant: r.variant,
            size: r.size,
            frames: x.frames,
            frame_ms: Fixed(r.frame_ms.median),
            frame_ms_mad: Fixed(r.frame_ms.mad),
            accumulate_ms: Fixed(r.accumulate_ms.median),
            total_ms: Fixed(x.total_ms),
            rmse_vs_full: Fixed(x.rmse_vs_full),
            yee_failing_pixels_vs_full: x.yee_failing_pixels_vs_full,
            rmse_vs_own: x.rmse_vs_own.map(Fixed),
            disoccluded_fraction: x.disoccluded_fraction.map(Fixed),
            rmse_disoccluded: x.rmse_disoccluded.map(Fixed),
        }
    }
}

impl crate::experiments::report::Report for TemporalReport {
    /// temporal.md, temporal.csv, temporal.json, and for each size error_vs_frames_kK.png and
    /// error_vs_time_kK.png.
    fn write(&self, dir: &Path) -> Result<Vec<PathBuf>> {
        crate::output::create_dir(dir)?;
        let mut files = vec![
            crate::experiments::report::write_text(dir, "temporal.md", &self.markdown())?,
            crate::experiments::report::write_text(dir, "temporal.csv", &self.csv()?)?,
        ];
        let json = dir.join("temporal.json");
        crate::output::write_json(&json, self)?;
        files.push(json);
        let mut sizes: Vec<u32> = self.rows.iter().map(|r| r.size).collect();
        sizes.dedup();
        for k in sizes {
            for (name, by_time) in [("error_vs_frames", false), ("error_vs_time", true)] {
                let png = dir.join(format!("{name}_k{k}.png"));
                plots::error_curves(self, k, by_time, &png)?;
                files.push(png);
            }
        }
        Ok(files)
    }
}

#[cfg(test)]
mod tests {
    use super::fit_bias_variance;
    use crate::ao::temporal::{Accumulator, HistoryClip, HistoryFilter};
    use clap::Parser;

    #[derive(Parser)]
    struct Command {
        #[command(flatten)]
        options: super::TemporalOptions,
    }

    /// The flags as `sepao temporal` reads them: the engine accumulator by default, `--classic`
    /// the first one, and a choice given by its own flag holds against `--classic`.
    #[test]
    fn classic_sets_the_first_accumulator_and_a_flag_given_still_holds() {
        let parse = |args: &[&str]| Command::try_parse_from(std::iter::once("temporal").chain(args.iter().copied())).unwrap().options.temporal;
        assert_eq!(parse(&[]).accumulator(), Accumulator::ENGINE);
        assert_eq!(parse(&["--classic"]).accumulator(), Accumulator::CLASSIC);
        let mixed = parse(&["--classic", "--clip", "variance", "--history-filter", "catmull-rom", "--history", "8"]);
        assert_eq!(mixed.accumulator(), Accumulator { clip: HistoryClip::Variance, filter: HistoryFilter::CatmullRom, ..Accumulator::CLASSIC });
        assert_eq!(mixed.history, 8);
        assert_eq!(parse(&["--clip", "off"]).accumulator(), Accumulator { clip: HistoryClip::Off, ..Accumulator::ENGINE });
    }

    #[test]
    fn the_fit_separates_a_known_bias_from_a_known_variance() {
        let (b, v) = (0.01f64, 0.04f64);
        let samples: Vec<(f64, f64)> = [1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0].iter().map(|&n: &f64| (n, (b * b + v * v / n).sqrt())).collect();
        let (fb, fv) = fit_bias_variance(&samples);
        assert!((fb - b).abs() < 1e-9 && (fv - v).abs() < 1e-9, "{fb} {fv}");
        // pure variance: no bias
        let samples: Vec<(f64, f64)> = [1.0, 4.0, 16.0].iter().map(|&n: &f64| (n, v / n.sqrt())).collect();
        let (fb, fv) = fit_bias_variance(&samples);
        assert!(fb < 1e-9 && (fv - v).abs() < 1e-9, "{fb} {fv}");
    }
}
