//! What accuracy costs in time: every technique × variant × size, its GPU time and its error
//! against four references, each of which answers another question (docs/metrics.md):
//!
//! - `full` at the same size: how far the cheaper forms are from the paper's reference;
//! - the technique's own quantity, integrated densely (`cpu::dense_reference`): how well a
//!   configuration estimates what its technique defines — the estimation error alone;
//! - the depth-buffer truth (`cpu::truth::depth_traced_ao`): cosine-weighted visibility as far as
//!   the depth buffer shows it — the best a screen-space method can do. Its height field is a
//!   shell `depth_thickness` R thick behind every visible surface; the same with everything
//!   behind a surface solid (what Crytek and VO literally assume, and what darkens a wall behind
//!   thin pillars) is reported beside it;
//! - the mesh truth (`cpu::truth::ray_traced_ao`): what AO is.
//!
//! A technique whose quantity is not cosine-weighted visibility (Crytek and VO measure occupied
//! volume, HBAO a solid angle with its own falloff) is off against the truths by a difference of
//! definition, whatever its accuracy; the own-reference error separates that out, and the
//! Pareto frontier is computed on it (and shown on the mesh truth as well).
//!
//! Times are measured in interleaved rounds (`timing`), errors on one frame and again with the
//! pattern turned to other frames (`error_frames`); the frontier treats two times, and two
//! errors, within their spreads as equal (`frontier`).

pub mod bent;
pub mod frontier;
pub mod plots;

use crate::error::{Error, Result};
use crate::eval::metrics::{flip, psnr, rmse, yee, RgbImage, YeeOptions};
use crate::output;
use crate::cpu::{dense_reference, dense_reference_name};
use crate::cpu::reference_cache::ReferenceCache;
use crate::gpu::Frame;
use crate::ao::PassId;
use crate::scene::Scene;
use crate::ao::plan::Plan;
use crate::ao::technique::{AoParams, AoScale, Downsample, Preset, TapLayout, Technique, Upsample, Variant};
use crate::progress::Progress;
use crate::experiments::report::{csv_text, Fixed, MarkdownTable};
use crate::experiments::timing::{measure_interleaved, Schedule, Spread};
use crate::cpu::truth::{depth_traced_ao, ray_traced_ao_with_progress, Thickness, TruthImage, TruthParams};
use crate::vk::Device;
use frontier::{frontier, frontier_within, Point};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Options of `sepao tradeoff`, read by clap as its flags: their doc comments are its `--help`,
/// their defaults these `Default`s.
#[derive(Clone, Debug, clap::Args)]
pub struct TradeoffOptions {
    /// Kernel sizes, comma-separated (not read with --presets).
    #[arg(long, value_delimiter = ',', default_values_t = TradeoffOptions::default().sizes)]
    pub sizes: Vec<u32>,
    /// Run at quality presets instead of sizes (`--presets` alone: all four; or a list): every
    /// technique and variant at the size its preset maps it to, so that techniques and variants
    /// compare at equal samples per pixel.
    #[arg(long, value_delimiter = ',', num_args = 0.., default_missing_value = "low,medium,high,ultra")]
    pub presets: Vec<Preset>,
    /// Techniques, comma-separated (default: every one).
    #[arg(long, value_delimiter = ',', default_values_t = TradeoffOptions::default().techniques)]
    pub techniques: Vec<Technique>,
    #[arg(long, default_value_t = TradeoffOptions::default().width)]
    pub width: u32,
    #[arg(long, default_value_t = TradeoffOptions::default().height)]
    pub height: u32,
    /// AO radius (default: the scene's suggestion).
    #[arg(long)]
    pub radius: Option<f32>,
    /// Where the taps lie, for every configuration: world or pixel (see `render --help`).
    #[arg(long, default_value_t = TradeoffOptions::default().layout)]
    pub layout: TapLayout,
    /// The bitmask technique's (vb) thickness T, in scene units (the other techniques have none).
    #[arg(long, default_value_t = TradeoffOptions::default().thickness)]
    pub thickness: f32,
    #[command(flatten)]
    pub schedule: Schedule,
    /// Rays per pixel of the ray-traced truths.
    #[arg(long, default_value_t = TradeoffOptions::default().rays)]
    pub rays: u32,
    /// The seed of the truths' rays.
    #[arg(skip = TradeoffOptions::default().seed)]
    pub seed: u64,
    /// Frames of the pattern each configuration's error is measured at: frame 0 gives the error,
    /// the frames 0 … n−1 (each turning the pattern as a sequence of frames does) its spread, the
    /// median absolute deviation the frontier allows for.
    #[arg(long, default_value_t = TradeoffOptions::default().error_frames)]
    pub error_frames: u32,
    /// The depth truth's shell behind every visible surface, as a fraction of R.
    #[arg(long, default_value_t = TradeoffOptions::default().depth_thickness)]
    pub depth_thickness: f32,
    /// The AO's resolutions, comma-separated (`1`, `1/2`): every configuration at each; the
    /// errors against `full` are against full-resolution `full`.
    #[arg(long, value_delimiter = ',', default_values_t = TradeoffOptions::default().ao_scales)]
    pub ao_scales: Vec<AoScale>,
    /// At half resolution: the downsample rule (see `render --help`).
    #[arg(long, default_value_t = AoParams::default().downsample)]
    pub downsample: Downsample,
    /// At half resolution: the upsample filter (see `render --help`).
    #[arg(long, default_value_t = AoParams::default().upsample)]
    pub upsample: Upsample,
    /// Also run every configuration with deinterleaved taps (`render --deinterleave`).
    #[arg(long)]
    pub deinterleave: bool,
    /// The bent normal too, for the techniques that have one (gtao, vb), at full resolution: their
    /// configurations compute it (their times include it), and tradeoff.md gains its angular error against the
    /// mesh truth's and the final image's error with it.
    #[arg(long)]
    pub bent_normals: bool,
    /// Where the references are cached (keyed by everything they depend on).
    #[arg(long, default_value_os_t = TradeoffOptions::default().cache)]
    pub cache: PathBuf,
}

impl Default for TradeoffOptions {
    fn default() -> Self {
        TradeoffOptions {
            sizes: vec![5, 11, 21],
            presets: Vec::new(),
            techniques: Technique::ALL.to_vec(),
            width: 512,
            height: 384,
            radius: None,
            layout: TapLayout::World,
            thickness: AoParams::default().thickness,
            schedule: Schedule::default(),
            rays: 1024,
            seed: 1,
            error_frames: 8,
            depth_thickness: 0.5,
            cache: PathBuf::from(super::DEFAULT_CACHE),
            ao_scales: vec![AoScale::Full],
            downsample: AoParams::default().downsample,
            upsample: AoParams::default().upsample,
            deinterleave: false,
            bent_normals: false,
        }
    }
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TradeoffRow {
    pub technique: Technique,
    pub variant: Variant,
    pub size: u32,
    /// The preset this row ran at, when the run was by presets.
    pub preset: Option<Preset>,
    /// The AO's resolution (the reports written before it existed ran at 1).
    #[serde(default)]
    pub ao_scale: AoScale,
    /// Deinterleaved taps (none in the reports written before they existed).
    #[serde(default)]
    pub deinterleave: bool,
    /// Taps per full-size pixel of the AO passes (at half resolution a quarter of the AO pixels').
    pub samples_per_pixel: u64,
    /// GPU time of the AO passes and the blur (the image the errors are measured on).
    pub ao_blur_ms: Spread,
    pub rmse_vs_full: f64,
    #[serde(deserialize_with = "psnr_from_json")]
    pub psnr_vs_full: f64,
    /// Yee 2004 against `full`: failing pixels and the verdict (visible above 100).
    pub yee_failing_pixels_vs_full: usize,
    pub yee_visible_vs_full: bool,
    /// RMSE against full-resolution `full` over the covered pixels within 2 px of a depth
    /// discontinuity ([`GBuffer::edge_mask`](crate::ao::GBuffer::edge_mask)), and over the
    /// others; none in the reports written before it was measured.
    #[serde(default)]
    pub rmse_vs_full_at_edges: Option<f64>,
    #[serde(default)]
    pub rmse_vs_full_off_edges: Option<f64>,
    pub rmse_vs_own_reference: f64,
    /// The median absolute deviation of `rmse_vs_own_reference` over the pattern turned to the
    /// report's `error_frames` frames; none in the reports written before it was measured.
    #[serde(default)]
    pub rmse_vs_own_reference_mad: Option<f64>,
    /// Against the depth truth with a shell of `depth_thickness` R, and with solid behind.
    pub rmse_vs_depth_truth: f64,
    pub rmse_vs_depth_truth_solid: f64,
    pub rmse_vs_mesh_truth: f64,
    /// The same spread of `rmse_vs_mesh_truth`.
    #[serde(default)]
    pub rmse_vs_mesh_truth_mad: Option<f64>,
    #[serde(deserialize_with = "psnr_from_json")]
    pub psnr_vs_mesh_truth: f64,
    pub flip_vs_mesh_truth: f64,
    /// Yee 2004 against the mesh truth: failing pixels (the truth's ray noise counts too, alike
    /// for every row); none in the reports written before it was measured.
    #[serde(default)]
    pub yee_failing_pixels_vs_mesh_truth: Option<usize>,
    /// On the frontier (by time and RMSE against the own reference), over all configurations.
    pub pareto_own: bool,
    /// The same, among the configurations of this row's technique.
    pub pareto_own_in_technique: bool,
    /// Not dominated by time and RMSE against the mesh truth, over all configurations.
    pub pareto_mesh: bool,
    /// The bent normal's errors, where the run measured them (`--bent-normals`) and the
    /// technique has one.
    #[serde(default)]
    pub bent: Option<bent::BentRow>,
}

impl TradeoffRow {
    /// The variant, "at 1/2" where the AO ran at half resolution, and "deinterleaved".
    pub fn variant_label(&self) -> String {
        let scale = match self.ao_scale {
            AoScale::Full => String::new(),
            scale => format!(" at {scale}"),
        };
        format!("{}{scale}{}", self.variant, if self.deinterleave { " deinterleaved" } else { "" })
    }
}

/// A row of tradeoff.csv: a configuration's measurements, rounded as the columns have them.
#[derive(Serialize)]
pub struct CsvRow {
    pub technique: Technique,
    pub variant: Variant,
    pub size: u32,
    pub preset: Option<Preset>,
    pub ao_scale: AoScale,
    pub deinterleave: bool,
    pub samples_per_pixel: u64,
    pub ao_blur_ms: Fixed<3>,
    pub ao_blur_ms_mad: Fixed<3>,
    pub rmse_vs_full: Fixed<5>,
    pub psnr_vs_full: Fixed<2>,
    pub yee_failing_pixels_vs_full: usize,
    pub yee_visible_vs_full: bool,
    pub rmse_vs_full_at_edges: Option<Fixed<5>>,
    pub rmse_vs_full_off_edges: Option<Fixed<5>>,
    pub rmse_vs_own_reference: Fixed<5>,
    pub rmse_vs_own_reference_mad: Option<Fixed<6>>,
    pub rmse_vs_depth_truth: Fixed<5>,
    pub rmse_vs_depth_truth_solid: Fixed<5>,
    pub rmse_vs_mesh_truth: Fixed<5>,
    pub rmse_vs_mesh_truth_mad: Option<Fixed<6>>,
    pub psnr_vs_mesh_truth: Fixed<2>,
    pub flip_vs_mesh_truth: Fixed<5>,
    pub yee_failing_pixels_vs_mesh_truth: Option<usize>,
    pub pareto_own: bool,
    pub pareto_own_in_technique: bool,
    pub pareto_mesh: bool,
}

impl CsvRow {
    fn of(r: &TradeoffRow) -> CsvRow {
        CsvRow {
            technique: r.technique,
            variant: r.variant,
            size: r.size,
            preset: r.preset,
            ao_scale: r.ao_scale,
            deinterleave: r.deinterleave,
            samples_per_pixel: r.samples_per_pixel,
            ao_blur_ms: Fixed(r.ao_blur_ms.median),
            ao_blur_ms_mad: Fixed(r.ao_blur_ms.mad),
            rmse_vs_full: Fixed(r.rmse_vs_full),
            psnr_vs_full: Fixed(r.psnr_vs_full),
            yee_failing_pixels_vs_full: r.yee_failing_pixels_vs_full,
            yee_visible_vs_full: r.yee_visible_vs_full,
            rmse_vs_full_at_edges: r.rmse_vs_full_at_edges.map(Fixed),
            rmse_vs_full_off_edges: r.rmse_vs_full_off_edges.map(Fixed),
            rmse_vs_own_reference: Fixed(r.rmse_vs_own_reference),
            rmse_vs_own_reference_mad: r.rmse_vs_own_reference_mad.map(Fixed),
            rmse_vs_depth_truth: Fixed(r.rmse_vs_depth_truth),
            rmse_vs_depth_truth_solid: Fixed(r.rmse_vs_depth_truth_solid),
            rmse_vs_mesh_truth: Fixed(r.rmse_vs_mesh_truth),
            rmse_vs_mesh_truth_mad: r.rmse_vs_mesh_truth_mad.map(Fixed),
            psnr_vs_mesh_truth: Fixed(r.psnr_vs_mesh_truth),
            flip_vs_mesh_truth: Fixed(r.flip_vs_mesh_truth),
            yee_failing_pixels_vs_mesh_truth: r.yee_failing_pixels_vs_mesh_truth,
            pareto_own: r.pareto_own,
            pareto_own_in_technique: r.pareto_own_in_technique,
            pareto_mesh: r.pareto_mesh,
        }
    }
}

/// An error in the tables, ± its spread where the run measured one.
fn error_cell(error: f64, mad: Option<f64>) -> String {
    match mad {
        Some(mad) => format!("{error:.4} ± {mad:.5}"),
        None => format!("{error:.4}"),
    }
}

/// A row's preset in the tables: its name, or a dash for a run by sizes.
fn preset_name(preset: Option<Preset>) -> &'static str {
    preset.map_or("–", |p| p.name())
}

fn world_layout() -> TapLayout {
    TapLayout::World
}

/// A PSNR as `tradeoff.json` stores it: JSON has no infinity, and serde_json writes the infinite
/// PSNR of identical images (`full` against itself) as null.
fn psnr_from_json<'de, D: serde::Deserializer<'de>>(deserializer: D) -> std::result::Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(deserializer)?.unwrap_or(f64::INFINITY))
}

/// How far the depth buffer alone is from the mesh: the depth truths against the mesh truth.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ScreenSpaceLimit {
    /// The shell's thickness, as a fraction of R.
    pub thickness: f32,
    pub rmse_shell: f64,
    pub rmse_solid: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TradeoffReport {
    pub device: String,
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub radius: f32,
    /// Reports written before the layout was an option have none: they are the world layout's.
    #[serde(default = "world_layout")]
    pub layout: TapLayout,
    /// The bitmask technique's thickness T, for its rows; none in the reports written before it
    /// existed.
    #[serde(default)]
    pub thickness: Option<f32>,
    pub truth_rays: u32,
    pub schedule: Schedule,
    /// The frames of the pattern each error's spread was measured over; none in the reports
    /// written before it was measured, whose errors the frontier compares exactly.
    #[serde(default)]
    pub error_frames: Option<u32>,
    /// RMS standard error of the truths over the pixels with geometry: their noise floor.
    pub mesh_truth_rms_std_error: f64,
    pub depth_truth_rms_std_error: f64,
    pub screen_space_limit: ScreenSpaceLimit,
    /// With `--bent-normals`: what the bent normal's rows share (the shading normal's error, the
    /// truth's noise).
    #[serde(default)]
    pub bent: Option<bent::BentContext>,
    pub rows: Vec<TradeoffRow>,
}

/// Marks the frontiers (`frontier`): on the own-reference error over all rows and within each
/// technique, and on the mesh-truth error over all rows. An error without a measured spread (a
/// report from before it was measured) is compared exactly.
pub fn mark_pareto(rows: &mut [TradeoffRow]) {
    let points = |error: fn(&TradeoffRow) -> (f64, Option<f64>)| -> Vec<Point> {
        rows.iter()
            .map(|r| {
                let (error, error_spread) = error(r);
                Point { time: r.ao_blur_ms.median, spread: r.ao_blur_ms.mad, error, error_spread: error_spread.unwrap_or(0.0) }
            })
            .collect()
    };
    let own = points(|r| (r.rmse_vs_own_reference, r.rmse_vs_own_reference_mad));
    let mesh = points(|r| (r.rmse_vs_mesh_truth, r.rmse_vs_mesh_truth_mad));
    let techniques: Vec<Technique> = rows.iter().map(|r| r.technique).collect();
    let (own_all, own_within, mesh_all) = (frontier(&own), frontier_within(&own, &techniques), frontier(&mesh));
    for (i, r) in rows.iter_mut().enumerate() {
        r.pareto_own = own_all[i];
        r.pareto_own_in_technique = own_within[i];
        r.pareto_mesh = mesh_all[i];
    }
}

pub fn run(device: &Arc<Device>, scene: &Scene, options: &TradeoffOptions, progress: &dyn Progress) -> Result<TradeoffReport> {
    let schedule = options.schedule;
    if (options.sizes.is_empty() && options.presets.is_empty()) || options.techniques.is_empty() || schedule.rounds == 0 || schedule.frames == 0 || options.rays == 0 {
        return Err(Error::InvalidParameter("tradeoff needs at least one size, one technique, one round, one frame and one truth ray".into()));
    }
    if options.error_frames == 0 || options.error_frames > crate::ao::temporal::FRAME_SEQUENCE_PERIOD {
        return Err(Error::InvalidParameter(format!(
            "--error-frames {}: the error is measured on frame 0 at least, and the pattern turns through {} frames",
            options.error_frames,
            crate::ao::temporal::FRAME_SEQUENCE_PERIOD
        )));
    }
    if !(options.depth_thickness.is_finite() && options.depth_thickness > 0.0) {
        return Err(Error::InvalidParameter(format!("depth thickness {}: must be a positive fraction of R", options.depth_thickness)));
    }
    let radius = options.radius.unwrap_or(scene.suggested_radius);
    let mut frame = Frame::ao_only(device, scene, options.width, options.height)?;
    let base = AoParams { radius, layout: options.layout, thickness: options.thickness, downsample: options.downsample, upsample: options.upsample, ..AoParams::default() };
    if options.ao_scales.first() != Some(&AoScale::Full) {
        return Err(Error::InvalidParameter(format!("--ao-scales {:?}: the first must be 1 (every error against `full` is against full-resolution `full`)", options.ao_scales.iter().map(|s| s.name()).collect::<Vec<_>>())));
    }
    base.validate()?;
    // Groups of configurations: one per size, or per preset; each technique's full form first.
    let groups: Vec<(Option<Preset>, Option<u32>)> = if options.presets.is_empty() {
        options.sizes.iter().map(|&k| (None, Some(k))).collect()
    } else {
        options.presets.iter().map(|&p| (Some(p), None)).collect()
    };
    let configs: Vec<(Option<Preset>, AoParams)> = groups
        .iter()
        .flat_map(|&(preset, size)| {
            options.techniques.iter().flat_map(move |&technique| {
                Variant::all_for(technique).flat_map(move |variant| {
                    let size = size.unwrap_or_else(|| preset.map_or(3, |p| p.size_for(technique, variant)));
                    let deinterleaved: &[bool] = if options.deinterleave { &[false, true] } else { &[false] };
                    // (the bent normal runs at full resolution only)
                    let bent_normals = move |ao_scale| options.bent_normals && technique.kind().bent_normal && ao_scale == AoScale::Full;
                    options.ao_scales.iter().flat_map(move |&ao_scale| {
                        deinterleaved.iter().map(move |&deinterleave| (preset, AoParams { technique, variant, size, ao_scale, deinterleave, bent_normals: bent_normals(ao_scale), ..base }))
                    })
                })
            })
        })
        .collect();
    let presets: Vec<Option<Preset>> = configs.iter().map(|c| c.0).collect();
    let configs: Vec<AoParams> = configs.into_iter().map(|c| c.1).collect();
    for c in &configs {
        c.validate()?;
    }

    // The references: one G-buffer, whatever the AO parameters.
    frame.run_gbuffer()?;
    let gbuffer = frame.read_gbuffer()?;
    let mask: Vec<bool> = gbuffer.coverage_mask();
    let at_edges = gbuffer.edge_mask(2);
    let off_edges: Vec<bool> = mask.iter().zip(&at_edges).map(|(&covered, &edge)| covered && !edge).collect();
    let truth_params = TruthParams { radius, rays: options.rays, seed: options.seed };
    progress.message(&format!("references: {}×{}, truths with {} rays a pixel (cached in {})", options.width, options.height, options.rays, options.cache.display()));
    let cache = ReferenceCache::new(&options.cache, scene, &gbuffer);
    progress.stage("mesh truth (rows)", gbuffer.height as u64);
    let mesh_truth = cache.get_or_compute("truth", &format!("{truth_params:?}"), || {
        ray_traced_ao_with_progress(&scene.mesh, &scene.camera, &gbuffer, &truth_params, &|| progress.advance(1))
    })?;
    progress.finish();
    let depth_truth_of = |thickness: Thickness| {
        progress.stage("depth truth (rows)", gbuffer.height as u64);
        let image = cache.get_or_compute("depth-truth", &format!("{truth_params:?}{thickness:?}"), || depth_traced_ao(&gbuffer, &truth_params, thickness, &|| progress.advance(1)));
        progress.finish();
        image
    };
    let depth_truth = depth_truth_of(Thickness::Fixed(options.depth_thickness * radius))?;
    let solid_truth = depth_truth_of(Thickness::Infinite)?;
    let own_references: Vec<TruthImage> = options
        .techniques
        .iter()
        .map(|&technique| {
            cache.get_or_compute("own-reference", &dense_reference_name(technique, radius, base.thickness), || {
                let ao = dense_reference(&gbuffer, technique, radius, base.thickness);
                TruthImage { width: gbuffer.width, height: gbuffer.height, std_error: vec![0.0; ao.len()], ao, bent: Vec::new() }
            })
        })
        .collect::<Result<_>>()?;
    let own_reference = |t: Technique| &own_references[options.techniques.iter().position(|&x| x == t).unwrap_or(0)].ao;
    let bent_shading = if configs.iter().any(|c| c.bent_normals) { Some(BentInputs::new(device, scene, &gbuffer, &mesh_truth, &cache, &truth_params, progress)?) } else { None };

    // Times, interleaved over every configuration.
    progress.stage("timing (frames)", configs.len() as u64 * schedule.total_frames());
    let to_time: Vec<Plan> = configs.iter().map(|params| Plan::new(params, frame.intrinsics, options.width, options.height)).collect();
    let timed = measure_interleaved(&mut frame, &to_time, schedule, &|_| progress.advance(1))?;
    progress.finish();

    // Errors, from one more frame of each configuration; their spreads from that frame and the
    // same configuration with its pattern turned to the next `error_frames` − 1 frames.
    let rgb = |image: &[f32]| RgbImage::from_grey(options.width, options.height, image);
    let mesh_rgb = rgb(&mesh_truth.ao);
    let mut rows = Vec::new();
    let mut full_image: Option<(Technique, Vec<f32>)> = None;
    progress.stage("errors (configurations)", configs.len() as u64);
    for ((params, frames), preset) in configs.iter().zip(&timed).zip(&presets) {
        frame.record_ao(params)?;
        frame.run()?;
        let ao = frame.read_ao()?;
        output::check_finite("ao", &ao, options.width)?;
        if params.variant == Variant::Full && params.ao_scale == AoScale::Full && !params.deinterleave {
            full_image = Some((params.technique, ao.clone()));
        }
        // `full` at the same size, or at the same preset
        let full = match &full_image {
            Some((t, image)) if *t == params.technique => image,
            _ => return Err(Error::Other("tradeoff: each technique's full form must come first".into())),
        };
        let perceptual = yee(&rgb(full), &rgb(&ao), &YeeOptions::default());
        let (mut own_errors, mut mesh_errors) = (vec![rmse(&ao, own_reference(params.technique), &mask)], vec![rmse(&ao, &mesh_truth.ao, &mask)]);
        for index in 1..options.error_frames {
            frame.set_frame_index(index)?;
            frame.run()?;
            let turned = frame.read_ao()?;
            output::check_finite("ao", &turned, options.width)?;
            own_errors.push(rmse(&turned, own_reference(params.technique), &mask));
            mesh_errors.push(rmse(&turned, &mesh_truth.ao, &mask));
        }
        let bent_row = match &bent_shading {
            Some(inputs) if params.bent_normals => {
                // frame 0's bent normal: the pattern turned back to it
                frame.set_frame_index(0)?;
                frame.run()?;
                let (ao0, bent0) = (frame.read_ao()?, frame.read_bent()?);
                Some(inputs.shading().row(&ao0, &bent0, &mesh_truth.ao, &mesh_truth.bent, &inputs.measured))
            }
            _ => None,
        };
        let times: Vec<f64> = frames.iter().filter_map(|f| f.sum_ms(|p| p != PassId::Gbuffer)).collect();
        rows.push(TradeoffRow {
            technique: params.technique,
            variant: params.variant,
            size: params.size,
            preset: *preset,
            ao_scale: params.ao_scale,
            deinterleave: params.deinterleave,
            samples_per_pixel: Plan::ao_taps_per_output_pixel(params),
            ao_blur_ms: Spread::of(&times),
            rmse_vs_full: rmse(&ao, full, &mask),
            psnr_vs_full: psnr(&ao, full, &mask),
            yee_failing_pixels_vs_full: perceptual.failing_pixels,
            yee_visible_vs_full: perceptual.visible,
            rmse_vs_full_at_edges: Some(rmse(&ao, full, &at_edges)),
            rmse_vs_full_off_edges: Some(rmse(&ao, full, &off_edges)),
            rmse_vs_own_reference: own_errors[0],
            rmse_vs_own_reference_mad: Some(Spread::of(&own_errors).mad),
            rmse_vs_depth_truth: rmse(&ao, &depth_truth.ao, &mask),
            rmse_vs_depth_truth_solid: rmse(&ao, &solid_truth.ao, &mask),
            rmse_vs_mesh_truth: mesh_errors[0],
            rmse_vs_mesh_truth_mad: Some(Spread::of(&mesh_errors).mad),
            psnr_vs_mesh_truth: psnr(&ao, &mesh_truth.ao, &mask),
            flip_vs_mesh_truth: flip(&mesh_rgb, &rgb(&ao)),
            yee_failing_pixels_vs_mesh_truth: Some(yee(&mesh_rgb, &rgb(&ao), &YeeOptions::default()).failing_pixels),
            pareto_own: false,
            pareto_own_in_technique: false,
            pareto_mesh: false,
            bent: bent_row,
        });
        progress.advance(1);
    }
    progress.finish();
    mark_pareto(&mut rows);
    Ok(TradeoffReport {
        device: device.info.name.clone(),
        scene: scene.name.clone(),
        width: options.width,
        height: options.height,
        radius,
        layout: options.layout,
        thickness: Some(base.thickness),
        truth_rays: options.rays,
        schedule,
        error_frames: Some(options.error_frames),
        mesh_truth_rms_std_error: mesh_truth.rms_std_error(),
        depth_truth_rms_std_error: depth_truth.rms_std_error(),
        screen_space_limit: ScreenSpaceLimit {
            thickness: options.depth_thickness,
            rmse_shell: rmse(&depth_truth.ao, &mesh_truth.ao, &mask),
            rmse_solid: rmse(&solid_truth.ao, &mesh_truth.ao, &mask),
        },
        bent: bent_shading.map(|inputs| inputs.context),
        rows,
    })
}

/// What the bent normal's measurements need beside the references: the albedo (a frame with the
/// shading's G-buffer), the normals, the pixels measured, and the truth's noise floor (a second
/// mesh truth of other rays, cached like the first).
struct BentInputs {
    width: u32,
    height: u32,
    ambient: glam::Vec3,
    up: glam::Vec3,
    albedo: Vec<glam::Vec3>,
    normals: Vec<glam::Vec3>,
    covered: Vec<bool>,
    measured: Vec<bool>,
    context: bent::BentContext,
}

impl BentInputs {
    fn new(device: &Arc<Device>, scene: &Scene, gbuffer: &crate::ao::GBuffer, truth: &TruthImage, cache: &ReferenceCache, params: &TruthParams, progress: &dyn Progress) -> Result<BentInputs> {
        let mut shaded = Frame::new(device, scene, gbuffer.width, gbuffer.height, &[crate::scene::Effect::Shading], &AoParams::default())?;
        shaded.record()?;
        shaded.run()?;
        let albedo = shaded.read_albedo()?.iter().map(|a| glam::Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32) / 255.0).collect();
        let normals: Vec<glam::Vec3> = gbuffer.texels.iter().map(|t| glam::Vec3::new(t[0], t[1], t[2])).collect();
        let covered = gbuffer.coverage_mask();
        let measured: Vec<bool> = covered.iter().zip(&truth.ao).map(|(&c, &ao)| c && ao < bent::OCCLUDED_BELOW).collect();
        let other = TruthParams { seed: params.seed + 1, ..*params };
        progress.stage("mesh truth, other rays (rows)", gbuffer.height as u64);
        let second = cache.get_or_compute("truth", &format!("{other:?}"), || {
            crate::cpu::truth::ray_traced_ao_with_progress(&scene.mesh, &scene.camera, gbuffer, &other, &|| progress.advance(1))
        })?;
        progress.finish();
        let between = bent::angular_error(&truth.bent, &second.bent, &measured);
        let context = bent::BentContext {
            pixels: measured.iter().filter(|&&m| m).count(),
            shading_normal: bent::angular_error(&normals, &truth.bent, &measured),
            truth_noise: bent::AngularError { mean_deg: between.mean_deg / 2f64.sqrt(), p95_deg: between.p95_deg / 2f64.sqrt() },
        };
        Ok(BentInputs {
            width: gbuffer.width,
            height: gbuffer.height,
            ambient: glam::Vec3::from(scene.ambient),
            up: scene.camera.view().transform_vector3(glam::Vec3::Y).normalize(),
            albedo,
            normals,
            covered,
            measured,
            context,
        })
    }

    fn shading(&self) -> bent::Shading<'_> {
        bent::Shading { width: self.width, height: self.height, ambient: self.ambient, up: self.up, albedo: &self.albedo, normals: &self.normals, covered: &self.covered }
    }
}

impl TradeoffReport {
    /// tradeoff.csv: a [`CsvRow`] per configuration.
    pub fn csv(&self) -> Result<String> {
        csv_text(self.rows.iter().map(CsvRow::of))
    }

    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let sch = &self.schedule;
        let limit = &self.screen_space_limit;
        let _ = writeln!(
            s,
            "## Accuracy against time — {}\n\nScene `{}`, {}×{}, R = {}, {} layout{}. Time: AO passes + blur, median over {} rounds × {} timed frame(s) \
             (after {} warm-up frame(s) a round), every configuration interleaved with the others; ± the median absolute deviation.\n\n\
             References: `full` at the same k; the technique's own quantity integrated densely (own); cosine-weighted visibility marched \
             through the depth buffer, a shell {} R thick behind every surface (depth truth; RMS standard error {:.4}), and solid behind every \
             surface (solid); the same rays traced against the mesh (mesh truth; {} rays a pixel, RMS standard error {:.4}). The screen-space \
             limit — the depth truth against the mesh truth — is RMSE {:.4} with the shell and {:.4} solid.\n\n\
             Pareto frontier by time and RMSE against the own reference: ★ over all configurations, ☆ within the technique; ◆ on the frontier \
             by time and RMSE against the mesh truth. A point is dominated by one at least as accurate and not clearly slower (its time at most \
             this point's time plus both spreads), and strictly better in one of the two: two times within their spreads count as equal. {}\n",
            self.device,
            self.scene,
            self.width,
            self.height,
            self.radius,
            self.layout,
            match self.thickness {
                Some(t) if self.rows.iter().any(|r| r.technique.has_thickness()) => format!(", vb's thickness T = {t}"),
                _ => String::new(),
            },
            sch.rounds,
            sch.frames,
            sch.warmup,
            limit.thickness,
            self.depth_truth_rms_std_error,
            self.truth_rays,
            self.mesh_truth_rms_std_error,
            limit.rmse_shell,
            limit.rmse_solid,
            self.error_rule()
        );
        let mut table = MarkdownTable::new([
            "technique", "variant", "preset", "k", "samples/px", "ms", "RMSE vs full", "at · off edges", "Yee px vs full", "RMSE vs own", "RMSE vs depth truth (solid)", "RMSE vs mesh truth", "PSNR vs mesh",
            "FLIP vs mesh", "Yee px vs mesh", "",
        ]);
        for r in &self.rows {
            let marks = format!(
                "{}{}",
                if r.pareto_own { "★" } else if r.pareto_own_in_technique { "☆" } else { "" },
                if r.pareto_mesh { "◆" } else { "" }
            );
            table.row([
                r.technique.to_string(),
                r.variant_label(),
                preset_name(r.preset).to_string(),
                r.size.to_string(),
                r.samples_per_pixel.to_string(),
                format!("{:.1} ± {:.1}", r.ao_blur_ms.median, r.ao_blur_ms.mad),
                format!("{:.4}", r.rmse_vs_full),
                match (r.rmse_vs_full_at_edges, r.rmse_vs_full_off_edges) {
                    (Some(at), Some(off)) => format!("{at:.4} · {off:.4}"),
                    _ => "–".into(),
                },
                format!("{}{}", r.yee_failing_pixels_vs_full, if r.yee_visible_vs_full { " (visible)" } else { "" }),
                error_cell(r.rmse_vs_own_reference, r.rmse_vs_own_reference_mad),
                format!("{:.4} ({:.4})", r.rmse_vs_depth_truth, r.rmse_vs_depth_truth_solid),
                error_cell(r.rmse_vs_mesh_truth, r.rmse_vs_mesh_truth_mad),
                format!("{:.1}", r.psnr_vs_mesh_truth),
                format!("{:.4}", r.flip_vs_mesh_truth),
                r.yee_failing_pixels_vs_mesh_truth.map_or("–".to_string(), |n| n.to_string()),
                marks,
            ]);
        }
        s.push_str(&table.finish());
        if let Some(context) = &self.bent {
            s.push_str(&self.bent_markdown(context));
        }
        for (title, error, on) in [
            (
                "own reference, over all configurations",
                (|r| error_cell(r.rmse_vs_own_reference, r.rmse_vs_own_reference_mad)) as fn(&TradeoffRow) -> String,
                (|r| r.pareto_own) as fn(&TradeoffRow) -> bool,
            ),
            ("mesh truth, over all configurations", |r| error_cell(r.rmse_vs_mesh_truth, r.rmse_vs_mesh_truth_mad), |r| r.pareto_mesh),
        ] {
            let _ = writeln!(s, "\n### The frontier against the {title}\n\nFrom the fastest to the most accurate: at a time budget, the last row within it is the most accurate choice.\n");
            let mut table = MarkdownTable::new(["technique", "variant", "preset", "k", "ms", "RMSE"]);
            for r in self.frontier(on) {
                table.row([
                    r.technique.to_string(),
                    r.variant_label(),
                    preset_name(r.preset).to_string(),
                    r.size.to_string(),
                    format!("{:.1} ± {:.1}", r.ao_blur_ms.median, r.ao_blur_ms.mad),
                    error(r),
                ]);
            }
            s.push_str(&table.finish());
        }
        s
    }

    /// The bent normal's table (`--bent-normals`).
    fn bent_markdown(&self, context: &bent::BentContext) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "\n### The bent normal\n\nAgainst the mesh truth's bent normal (the mean of its rays' open directions), over the {} covered pixels \
             whose truth visibility is below {}: the angle, mean and 95th percentile, in degrees. The shading normal n is {:.2}° (95th \
             percentile {:.2}°) from it; the truth's own noise (two truths of independent rays, over √2) is {:.2}° ({:.2}°). Final image: \
             the ambient term (albedo × sky × AO, tone-mapped, sRGB) with the estimate's AO and bent normal against the same with the \
             truth's, RMSE over the covered pixels' channels (Yee's failing pixels): the constant ambient; the sky's gradient along n \
             (against the truth's along its bent normal: no bent normal); along the bent normal; and with the multi-bounce fit. The AO \
             enters raw (power 1). Direction alone: the truth's AO, the sky along n · along the estimate's bent normal, against the \
             truth's image. The configurations' times include the bent normal.\n",
            context.pixels, bent::OCCLUDED_BELOW, context.shading_normal.mean_deg, context.shading_normal.p95_deg, context.truth_noise.mean_deg, context.truth_noise.p95_deg
        );
        let mut table = MarkdownTable::new(["technique", "variant", "k", "ms", "angle mean · p95", "final: constant", "along n", "along bent", "multi-bounce", "direction alone: n · bent"]);
        let cell = |e: &bent::FinalImageError| format!("{:.4} ({})", e.rmse, e.yee_failing_pixels);
        for r in self.rows.iter() {
            let Some(b) = &r.bent else { continue };
            table.row([
                r.technique.to_string(),
                r.variant_label(),
                r.size.to_string(),
                format!("{:.1} ± {:.1}", r.ao_blur_ms.median, r.ao_blur_ms.mad),
                format!("{:.2}° · {:.2}°", b.angular.mean_deg, b.angular.p95_deg),
                cell(&b.constant),
                cell(&b.along_normal),
                cell(&b.along_bent),
                cell(&b.multibounce),
                match (&b.direction_along_normal, &b.direction_along_bent) {
                    (Some(n), Some(bent)) => format!("{} · {}", cell(n), cell(bent)),
                    _ => "–".into(),
                },
            ]);
        }
        s.push_str(&table.finish());
        s
    }

    /// What the frontier does with errors within noise, as the report's header says it.
    fn error_rule(&self) -> String {
        match self.error_frames {
            Some(n) => format!(
                "Each error is one frame's, ± the median absolute deviation of the same error over the pattern turned to {n} frames \
                 (frame indices 0 … {}); walking the staircase this leaves from its fastest step, a step stays only when its error is below the \
                 last kept step's by more than both errors' spreads: two errors within their spreads count as equal, and the faster wins.",
                n - 1
            ),
            None => "This run measured no spread of its errors (it predates that): errors are compared exactly.".to_string(),
        }
    }

    /// The rows `on` marks, by time.
    pub fn frontier(&self, on: fn(&TradeoffRow) -> bool) -> Vec<&TradeoffRow> {
        let mut rows: Vec<&TradeoffRow> = self.rows.iter().filter(|r| on(r)).collect();
        rows.sort_by(|a, b| a.ao_blur_ms.median.total_cmp(&b.ao_blur_ms.median));
        rows
    }

    /// A stored `tradeoff.json`, its frontiers marked again by the current rule: the measurements
    /// are kept as they were, only what is derived from them is derived anew.
    pub fn read(path: &Path) -> Result<TradeoffReport> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
        let mut report: TradeoffReport =
            serde_json::from_str(&text).map_err(|e| Error::InvalidParameter(format!("{}: not a tradeoff.json this version can read: {e}", path.display())))?;
        mark_pareto(&mut report.rows);
        Ok(report)
    }
}

impl crate::experiments::report::Report for TradeoffReport {
    /// tradeoff.md, tradeoff.csv, tradeoff.json and tradeoff.png (the frontiers).
    fn write(&self, dir: &Path) -> Result<Vec<PathBuf>> {
        crate::output::create_dir(dir)?;
        let mut files = vec![
            crate::experiments::report::write_text(dir, "tradeoff.md", &self.markdown())?,
            crate::experiments::report::write_text(dir, "tradeoff.csv", &self.csv()?)?,
        ];
        let json = dir.join("tradeoff.json");
        crate::output::write_json(&json, self)?;
        let png = dir.join("tradeoff.png");
        plots::tradeoff(self, &png)?;
        files.extend([json, png]);
        Ok(files)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row with the same error against the own reference and the mesh truth.
    fn row(variant: Variant, ms: f64, ms_mad: f64, error: f64, error_mad: Option<f64>) -> TradeoffRow {
        TradeoffRow {
            technique: Technique::Vo,
            variant,
            size: 5,
            preset: None,
            ao_scale: AoScale::Full,
            deinterleave: false,
            samples_per_pixel: 8,
            ao_blur_ms: Spread { median: ms, min: ms - ms_mad, max: ms + ms_mad, mad: ms_mad },
            rmse_vs_full: 0.0,
            psnr_vs_full: f64::INFINITY,
            yee_failing_pixels_vs_full: 0,
            yee_visible_vs_full: false,
            rmse_vs_full_at_edges: None,
            rmse_vs_full_off_edges: None,
            rmse_vs_own_reference: error,
            rmse_vs_own_reference_mad: error_mad,
            rmse_vs_depth_truth: error,
            rmse_vs_depth_truth_solid: error,
            rmse_vs_mesh_truth: error,
            rmse_vs_mesh_truth_mad: error_mad,
            psnr_vs_mesh_truth: 20.0,
            flip_vs_mesh_truth: 0.1,
            yee_failing_pixels_vs_mesh_truth: None,
            pareto_own: false,
            pareto_own_in_technique: false,
            pareto_mesh: false,
            bent: None,
        }
    }

    fn marks(rows: &[TradeoffRow]) -> Vec<[bool; 3]> {
        rows.iter().map(|r| [r.pareto_own, r.pareto_own_in_technique, r.pareto_mesh]).collect()
    }

    #[test]
    fn every_frontier_allows_for_each_rows_error_spread() {
        // The default-scene error-noise run's VO cross-polar k = 5 (0.015143 ± 0.000076) beside a
        // clearly slower form "more accurate" by 5e-6 (VO separable's spread, 0.000050).
        let pair = |mads: [Option<f64>; 2]| [row(Variant::SeparablePolar, 18.36, 1.85, 0.015143, mads[0]), row(Variant::Separable, 24.5, 1.0, 0.015138, mads[1])];
        let mut measured = pair([Some(0.000076), Some(0.000050)]);
        mark_pareto(&mut measured);
        assert_eq!(marks(&measured), [[true; 3], [false; 3]]);
        // A report stored before the spreads compares its errors exactly: both stand.
        let mut stored = pair([None, None]);
        mark_pareto(&mut stored);
        assert_eq!(marks(&stored), [[true; 3], [true; 3]]);
    }
}
