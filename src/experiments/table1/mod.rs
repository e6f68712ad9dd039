//! The paper's Table 1: GPU time of the full and the separable form, per technique and size,
//! from timestamp queries: [`run`], which `sepao table1` calls (and `cargo bench`, through the
//! binary).
//!
//! The configurations are timed in interleaved rounds (`timing::measure_interleaved`): in each
//! round every configuration is recorded, runs `warmup` frames untimed and `frames` frames
//! timed, so that a burst of load on this noisy machine lands on all of them alike. A frame's
//! times come from timestamps written between its passes inside the command buffer, so nothing
//! the host does (the submission, the fence wait, reading the queries) is inside a timed
//! region. A speed-up is reported with its own spread: the ratio of the two forms' medians in
//! each round, over the rounds.

pub mod plots;
mod report;

pub use report::{speed_up, CsvRow, SpeedUp};

use crate::ao::is_covered;
use crate::error::{Error, Result};
use crate::eval::metrics::{rmse, yee, RgbImage, YeeOptions};
use crate::progress::Progress;
use crate::gpu::{Frame, FrameTimings};
use crate::ao::PassId;
use crate::ao::plan::Plan;
use crate::scene::Scene;
use crate::ao::technique::{AoParams, AoScale, BlurKind, TapDepth, TapLayout, Technique, Variant};
use crate::experiments::timing::Spread;
use crate::experiments::timing::{measure_interleaved, Schedule};
use crate::vk::{Device, DeviceInfo};
use std::sync::Arc;
use serde::Serialize;

/// Options of `sepao table1` (and `cargo bench`), read by clap as its flags: their doc comments
/// are its `--help`, their defaults these `Default`s.
#[derive(Clone, Debug, clap::Args)]
pub struct Table1Options {
    #[arg(long, default_value_t = Table1Options::default().width)]
    pub width: u32,
    #[arg(long, default_value_t = Table1Options::default().height)]
    pub height: u32,
    /// Kernel sizes, comma-separated (odd, 3 … 63).
    #[arg(long, value_delimiter = ',', default_values_t = Table1Options::default().sizes)]
    pub sizes: Vec<u32>,
    /// Techniques, comma-separated (the paper's three, GTAO and vb).
    #[arg(long, value_delimiter = ',', default_values_t = Table1Options::default().techniques)]
    pub techniques: Vec<Technique>,
    /// Variants, comma-separated (Table 1 compares full and separable).
    #[arg(long, value_delimiter = ',', default_values_t = Table1Options::default().variants)]
    pub variants: Vec<Variant>,
    /// Tap layouts, comma-separated: world (the window scaled to R's projection) and pixel
    /// (one tap a pixel, as the paper's Eq. (1) and its Table 1).
    #[arg(long, value_delimiter = ',', default_values_t = Table1Options::default().layouts)]
    pub layouts: Vec<TapLayout>,
    /// Interleaved rounds: every configuration runs once a round.
    #[arg(long, default_value_t = Table1Options::default().rounds)]
    pub rounds: u32,
    /// Timed frames per configuration and round.
    #[arg(long, default_value_t = Table1Options::default().frames)]
    pub frames: u32,
    /// Untimed warm-up frames per configuration and round, before its timed ones.
    #[arg(long, default_value_t = Table1Options::default().warmup)]
    pub warmup: u32,
    /// AO radius (default: the scene's suggestion).
    #[arg(long, conflicts_with = "radius_px")]
    pub radius: Option<f32>,
    /// Cost against radius instead: at each size, R set so that its projection at the scene's
    /// median depth is each of these many pixels (world layout; comma-separated).
    #[arg(long, value_delimiter = ',')]
    pub radius_px: Vec<f32>,
    /// Also time every configuration with the depth MIP (its prefilter counted as an AO pass),
    /// side by side with the same configuration without it, and measure what the MIP changes in
    /// the image (RMSE and Yee against the same variant without it).
    #[arg(long)]
    pub depth_mip: bool,
    /// Also time every configuration's floor twin (the same taps at the same positions, without
    /// the estimator's maths) in the same rounds, and report each AO pass's time over its floor.
    #[arg(long)]
    pub floors: bool,
    /// What the taps read, comma-separated: gbuffer, r32f, r16f; each configuration is timed
    /// with each, in the same rounds (the first is Table 1 proper's).
    #[arg(long, value_delimiter = ',', default_values_t = Table1Options::default().tap_depths)]
    pub tap_depths: Vec<TapDepth>,
    /// The blurs, comma-separated: bilateral, separable, box; each configuration is timed with
    /// each, in the same rounds ("AO + blur" figures use the first).
    #[arg(long, value_delimiter = ',', default_values_t = Table1Options::default().blurs)]
    pub blurs: Vec<BlurKind>,
    /// Also time cross-polar and cross-naive as the two passes they ran as before (pass 1's
    /// line through an image), in the same rounds.
    #[arg(long)]
    pub two_pass_cross: bool,
    /// Interleaved pattern side.
    #[arg(long, default_value_t = Table1Options::default().pattern)]
    pub pattern: u32,
    /// Also write time_vs_size.png, or time_vs_radius.png (into --out, or the current folder).
    #[arg(long)]
    pub plot: bool,
    /// The AO's resolutions to time each configuration at, against the G-buffer's (`1`, `1/2`;
    /// `--ao-scales 1,1/2` adds the half-resolution table): at 1/2 the downsample and the upsample
    /// are AO passes.
    #[arg(long, value_delimiter = ',', default_values_t = Table1Options::default().ao_scales)]
    pub ao_scales: Vec<AoScale>,
    /// Also time every configuration with deinterleaved taps (`--deinterleave`), side by side
    /// with it interleaved, and report each AO pass's ns a tap both ways.
    #[arg(long)]
    pub deinterleave: bool,
    /// Also time every configuration of a technique with a bent normal (gtao, vb) computing it
    /// (`render --effects ...,bent`), side by side with it without, at full resolution; table1.md
    /// gains the bent normal's cost.
    #[arg(long)]
    pub bent_normals: bool,
}

impl Default for Table1Options {
    fn default() -> Self {
        Table1Options {
            width: 1024,
            height: 768,
            sizes: vec![5, 11, 21],
            techniques: Technique::ALL.to_vec(),
            variants: vec![Variant::Full, Variant::Separable],
            layouts: TapLayout::ALL.to_vec(),
            rounds: 5,
            frames: 2,
            warmup: 1,
            radius: None,
            radius_px: Vec::new(),
            depth_mip: false,
            floors: false,
            tap_depths: vec![AoParams::default().tap_depth],
            blurs: vec![AoParams::default().blur_kind],
            two_pass_cross: false,
            pattern: 4,
            plot: false,
            ao_scales: vec![AoScale::Full],
            deinterleave: false,
            bent_normals: false,
        }
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct PassStats {
    #[serde(rename = "name")]
    pub pass: PassId,
    pub ms: Spread,
    /// Estimator taps per pixel of this pass (blur: its window).
    pub taps_per_pixel: u64,
    /// Median time per tap per pixel, in nanoseconds.
    pub ns_per_tap: f64,
    /// With `--floors`, an AO pass's floor twin: its median time, and the pass's time over it.
    pub floor_ms: Option<f64>,
    pub over_floor: Option<f64>,
    /// The bytes of the image an AO pass's taps read: the G-buffer (16 a pixel, with the depth
    /// MIP's levels where they read it) or the compact chain; 0 for the other passes.
    pub tap_image_bytes: u64,
}

/// [`PassStats::tap_image_bytes`] of `pass` at `width` × `height`.
fn tap_image_bytes(pass: &crate::ao::plan::Pass, width: u32, height: u32) -> u64 {
    use crate::ao::technique::TapDepth;
    if !pass.kernel().walks_taps() {
        return 0;
    }
    let levels = pass.spec.mip_levels;
    let texels = |w: u32, h: u32, from: u32| (from..=levels).map(|l| u64::from(w >> l) * u64::from(h >> l)).sum::<u64>();
    match pass.spec.tap_depth {
        TapDepth::Gbuffer => {
            let mip = if levels > 0 { texels(crate::gpu::depth_mip_base(width) * 2, crate::gpu::depth_mip_base(height) * 2, 1) } else { 0 };
            16 * (u64::from(width) * u64::from(height) + mip)
        }
        format => {
            let bytes = if format == TapDepth::R16f { 2 } else { 4 };
            let side = |n| if pass.spec.deinterleave { crate::ao::plan::layers_side(n, pass.spec.pattern) } else { crate::gpu::tap_depth_base(n, levels > 0) };
            let (w, h) = (side(width), side(height));
            bytes * texels(w, h, 0)
        }
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct ConfigResult {
    pub technique: Technique,
    pub variant: Variant,
    pub size: u32,
    pub layout: TapLayout,
    /// R, in scene units.
    pub radius: f32,
    /// In a radius sweep, R's projection at the scene's median depth, in pixels.
    pub radius_px: Option<f32>,
    /// Whether the far taps read the depth MIP (its prefilter is one of the AO passes).
    pub depth_mip: bool,
    /// What the taps read (a compact chain's prefilter is one of the AO passes).
    pub tap_depth: TapDepth,
    /// The blur of "AO + blur".
    pub blur: BlurKind,
    /// A cross form run as two passes.
    pub two_pass_cross: bool,
    /// The AO's resolution against the G-buffer's.
    pub ao_scale: AoScale,
    /// Deinterleaved taps.
    pub deinterleave: bool,
    /// The AO passes compute the bent normal too, and the blur filters it.
    pub bent_normals: bool,
    /// With the MIP: the final AO against the same configuration's without it.
    pub mip_error: Option<MipError>,
    /// The AO passes alone (no G-buffer, no blur).
    pub ao_ms: Spread,
    /// AO passes + blur.
    pub ao_blur_ms: Spread,
    /// The whole frame, G-buffer included.
    pub frame_ms: Spread,
    pub passes: Vec<PassStats>,
    /// The AO passes' median in each round (the speed-up's spread is taken over these).
    pub ao_ms_per_round: Vec<f64>,
    /// AO + blur's median in each round.
    pub ao_blur_ms_per_round: Vec<f64>,
    /// Device memory the AO passes use (their images and the frame table).
    pub ao_memory_bytes: u64,
}

/// The 5th, 50th and 95th percentiles of a quantity over the covered pixels.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Percentiles {
    pub p5: f32,
    pub median: f32,
    pub p95: f32,
}

/// What the depth MIP changes in a configuration's final AO image (blurred), against the same
/// configuration without it, over the covered pixels.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct MipError {
    pub rmse: f64,
    /// Pixels Yee's model calls visibly different, and whether the image as a whole differs.
    pub yee_failing_pixels: usize,
    pub yee_visible: bool,
}

/// One level of the host CPU's caches (Linux's /sys/devices/system/cpu/cpu0/cache): on a CPU
/// device (lavapipe) they decide what a pass's footprint costs.
#[derive(Clone, Debug, Serialize)]
pub struct CpuCache {
    pub level: u32,
    /// Data, Instruction or Unified.
    #[serde(rename = "type")]
    pub kind: String,
    pub size_kib: u64,
    /// How many logical CPUs share it.
    pub shared_by: usize,
}

/// The device, and the host CPU it runs on (or beside): its model and caches, where the OS says.
#[derive(Clone, Debug, Serialize)]
pub struct DeviceSection {
    #[serde(flatten)]
    pub info: DeviceInfo,
    pub cpu_model: Option<String>,
    pub cpu_caches: Vec<CpuCache>,
}

impl std::ops::Deref for DeviceSection {
    type Target = DeviceInfo;
    fn deref(&self) -> &DeviceInfo {
        &self.info
    }
}

impl DeviceSection {
    /// `info` with the host's CPU model (/proc/cpuinfo) and caches (sysfs); empty where they
    /// cannot be read (another OS).
    pub fn of(info: &DeviceInfo) -> DeviceSection {
        let cpu_model = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|t| t.lines().find(|l| l.starts_with("model name")).and_then(|l| l.split_once(':')).map(|(_, v)| v.trim().to_string()));
        let mut cpu_caches = Vec::new();
        for i in 0..16 {
            let dir = format!("/sys/devices/system/cpu/cpu0/cache/index{i}");
            let read = |f: &str| std::fs::read_to_string(format!("{dir}/{f}")).ok().map(|t| t.trim().to_string());
            let (Some(level), Some(kind), Some(size)) = (read("level"), read("type"), read("size")) else { break };
            let size_kib = match size.strip_suffix('K') {
                Some(k) => k.parse().unwrap_or(0),
                None => size.strip_suffix('M').and_then(|m| m.parse::<u64>().ok()).map_or(0, |m| m * 1024),
            };
            let shared_by = read("shared_cpu_list").map_or(1, |l| cpu_list_len(&l));
            cpu_caches.push(CpuCache { level: level.parse().unwrap_or(0), kind, size_kib, shared_by });
        }
        DeviceSection { info: info.clone(), cpu_model, cpu_caches }
    }
}

/// The number of CPUs in a sysfs list such as "0-3,8".
fn cpu_list_len(list: &str) -> usize {
    list.split(',')
        .map(|part| match part.split_once('-') {
            Some((a, b)) => b.trim().parse::<usize>().unwrap_or(0).saturating_sub(a.trim().parse().unwrap_or(0)) + 1,
            None => 1,
        })
        .sum()
}

#[derive(Clone, Debug, Serialize)]
pub struct Table1Report {
    pub device: DeviceSection,
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub triangles: usize,
    /// R (in a radius sweep, the scene's suggestion, which the sweep replaces).
    pub radius: f32,
    /// The median linear depth of the covered pixels: a radius sweep's R is its pixels times
    /// this over the focal length.
    pub median_depth: f32,
    /// R's projection R f / z over the covered pixels, in pixels (for `radius`): how much of
    /// the screen the world layout's window spans, and how far past the pixel layout's k it
    /// reaches.
    pub radius_projection_px: Percentiles,
    pub pattern: u32,
    /// The AO kernels' workgroup on this device (`gpu::workgroup_size`).
    pub workgroup: [u32; 2],
    pub schedule: Schedule,
    pub results: Vec<ConfigResult>,
    #[serde(skip)]
    pub markdown: String,
    #[serde(skip)]
    pub csv: String,
    /// Whether [`Report::write`](crate::experiments::report::Report::write) draws the plot too (`Table1Options::plot`).
    #[serde(skip)]
    pub plot: bool,
}

impl Table1Options {
    /// Checks every parameter, against the scene's suggested radius where none is given: what
    /// the command line calls before it opens a device, and [`run`] again.
    pub fn check(&self, scene: &Scene) -> Result<()> {
        if self.frames == 0 || self.rounds == 0 {
            return Err(Error::InvalidParameter("--rounds and --frames must be at least 1".into()));
        }
        if self.sizes.is_empty() || self.techniques.is_empty() || self.variants.is_empty() || self.layouts.is_empty() {
            return Err(Error::InvalidParameter("nothing to run: give at least one size, technique, variant and layout".into()));
        }
        if self.radius.is_some() && !self.radius_px.is_empty() {
            return Err(Error::InvalidParameter("--radius and --radius-px: give one (a radius sweep sets R itself)".into()));
        }
        if self.tap_depths.is_empty() || self.blurs.is_empty() || self.ao_scales.is_empty() {
            return Err(Error::InvalidParameter("--tap-depths, --blurs and --ao-scales: give at least one of each".into()));
        }
        if self.radius_px.iter().any(|&px| !(px.is_finite() && px > 0.0)) {
            return Err(Error::InvalidParameter(format!("--radius-px {:?}: every radius must be a positive number of pixels", self.radius_px)));
        }
        // A sweep's radii need the G-buffer; every other parameter is checked here.
        for (params, _) in self.configs(&[(self.radius.unwrap_or(scene.suggested_radius), None)]) {
            params.validate()?;
        }
        Ok(())
    }

    /// Every configuration to time, at each (R, R f / z in pixels) of `radii`: layout × radius ×
    /// size × technique × the variants that apply to it, each then with the depth MIP where
    /// asked. A radius sweep runs in the world layout: in the pixel one the taps do not depend
    /// on R.
    fn configs(&self, radii: &[(f32, Option<f32>)]) -> Vec<(AoParams, Option<f32>)> {
        let layouts: &[TapLayout] = if self.radius_px.is_empty() { &self.layouts } else { &[TapLayout::World] };
        let mut configs = Vec::new();
        for &layout in layouts {
            for &(radius, radius_px) in radii {
                for &size in &self.sizes {
                    for &technique in &self.techniques {
                        for &variant in self.variants.iter().filter(|v| v.applies_to(technique)) {
                                            let base = AoParams { technique, variant, size, radius, pattern: self.pattern, blur: true, layout, ..AoParams::default() };
                            let two_pass: &[bool] = if self.two_pass_cross && variant.is_cross() { &[false, true] } else { &[false] };
                            for &tap_depth in &self.tap_depths {
                                for &blur_kind in &self.blurs {
                                    for (&two_pass_cross, &ao_scale) in two_pass.iter().flat_map(|t| self.ao_scales.iter().map(move |s| (t, s))) {
                                        let params = AoParams { tap_depth, blur_kind, two_pass_cross, ao_scale, ..base };
                                        configs.push((params, radius_px));
                                        if self.depth_mip {
                                            configs.push((AoParams { depth_mip: true, ..params }, radius_px));
                                        }
                                        if self.deinterleave && params.tap_depth != TapDepth::Gbuffer {
                                            configs.push((AoParams { deinterleave: true, ..params }, radius_px));
                                        }
                                        if self.bent_normals && technique.kind().bent_normal && ao_scale == AoScale::Full {
                                            configs.push((AoParams { bent_normals: true, ..params }, radius_px));
                                        }
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        configs
    }
}

/// Runs the benchmark on `device`, reporting its frames to `progress`.
pub fn run(device: &Arc<Device>, scene: &Scene, options: &Table1Options, progress: &dyn Progress) -> Result<Table1Report> {
    options.check(scene)?;
    let radius = options.radius.unwrap_or(scene.suggested_radius);
    if device.info.timestamp_valid_bits == 0 {
        return Err(Error::Other(format!("device {:?} has no timestamps on its queue; Table 1 needs them", device.info.name)));
    }
    let mut frame = Frame::ao_only(device, scene, options.width, options.height)?;
    let (depths, covered) = coverage(&mut frame)?;
    let median_depth = quantile(&depths, 0.5);
    let radius_projection_px = radius_projection(radius, frame.intrinsics.focal, &depths);
    let sweep: Vec<(f32, Option<f32>)> = if options.radius_px.is_empty() {
        vec![(radius, None)]
    } else {
        options.radius_px.iter().map(|&px| (px * median_depth / frame.intrinsics.focal, Some(px))).collect()
    };
    let configs = options.configs(&sweep);
    let radii_px: Vec<Option<f32>> = configs.iter().map(|c| c.1).collect();
    let configs: Vec<AoParams> = configs.into_iter().map(|c| c.0).collect();
    let plans: Vec<Plan> = configs.iter().map(|params| Plan::new(params, frame.intrinsics, options.width, options.height)).collect();
    // Each configuration, then (with --floors) its floor twin, in the same rounds.
    let to_time: Vec<Plan> = plans.iter().flat_map(|plan| std::iter::once(plan.clone()).chain(options.floors.then(|| plan.clone().floor_twin()))).collect();

    let schedule = Schedule { rounds: options.rounds, warmup: options.warmup, frames: options.frames };
    progress.stage("frames", to_time.len() as u64 * schedule.total_frames());
    let mut timed = measure_interleaved(&mut frame, &to_time, schedule, &|plan| {
        let p = &plan.params;
        progress.message(&format!("{} {} k={} {}", p.technique, p.variant, p.size, p.layout));
        progress.advance(1)
    })?
    .into_iter();
    progress.finish();
    let timed: Vec<(Vec<FrameTimings>, Option<Vec<FrameTimings>>)> =
        configs.iter().map(|_| (timed.next().unwrap_or_default(), if options.floors { timed.next() } else { None })).collect();
    let mut results = Vec::new();
    for (((params, plan), (frames, floor_frames)), &radius_px) in configs.iter().zip(&plans).zip(&timed).zip(&radii_px) {
        let series = |keep: &dyn Fn(PassId) -> bool| -> Vec<f64> { frames.iter().filter_map(|f| f.sum_ms(keep)).collect() };
        // A plan's passes are distinct, so a pass is found by its identity in every frame.
        let pass_ms = |frames: &[FrameTimings], id: PassId| {
            Spread::of(&frames.iter().filter_map(|f| f.passes.iter().find(|p| p.pass == id).and_then(|p| p.gpu_ms)).collect::<Vec<_>>())
        };
        let mut passes = Vec::new();
        for id in frames[0].passes.iter().map(|p| p.pass) {
            let ms = pass_ms(frames, id);
            let pass = plan.passes.iter().find(|p| p.id == id);
            let taps = pass.map_or(0, |p| Plan::taps_per_pixel(p));
            // each pass's pixels: at half resolution a quarter of the frame's, but the upsample's
            let pixels = pass.map_or(0.0, |p| f64::from(p.push.size[0]) * f64::from(p.push.size[1]));
            let ns_per_tap = if taps > 0 { ms.median * 1e6 / (taps as f64 * pixels) } else { f64::NAN };
            let has_floor = pass.is_some_and(|p| p.kernel().has_floor_twin());
            let floor_ms = floor_frames.as_deref().filter(|_| has_floor).map(|f| pass_ms(f, id).median);
            let tap_bytes = pass.map_or(0, |p| tap_image_bytes(p, p.push.size[0] as u32, p.push.size[1] as u32));
            passes.push(PassStats { pass: id, ms, taps_per_pixel: taps, ns_per_tap, floor_ms, over_floor: floor_ms.map(|f| ms.median / f), tap_image_bytes: tap_bytes });
        }
        let ao = series(&PassId::is_ao);
        let ao_blur = series(&|p| p != PassId::Gbuffer);
        let per_round = |v: &[f64]| v.chunks(schedule.frames as usize).map(|round| Spread::of(round).median).collect();
        results.push(ConfigResult {
            technique: params.technique,
            variant: params.variant,
            size: params.size,
            layout: params.layout,
            radius: params.radius,
            radius_px,
            depth_mip: params.depth_mip,
            tap_depth: params.tap_depth,
            blur: params.blur_kind,
            two_pass_cross: params.two_pass_cross,
            ao_scale: params.ao_scale,
            deinterleave: params.deinterleave,
            bent_normals: params.bent_normals,
            mip_error: if params.depth_mip { Some(mip_error(&mut frame, params, &covered)?) } else { None },
            ao_ms: Spread::of(&ao),
            ao_blur_ms: Spread::of(&ao_blur),
            frame_ms: Spread::of(&series(&|_| true)),
            passes,
            ao_ms_per_round: per_round(&ao),
            ao_blur_ms_per_round: per_round(&ao_blur),
            ao_memory_bytes: frame.ao_memory_bytes(plan)?,
        });
    }

    let mut report = Table1Report {
        device: DeviceSection::of(&device.info),
        scene: scene.name.clone(),
        width: options.width,
        height: options.height,
        triangles: frame.triangle_count,
        radius,
        median_depth,
        radius_projection_px,
        pattern: options.pattern,
        workgroup: crate::gpu::workgroup_size(&device.info),
        schedule,
        results,
        markdown: String::new(),
        csv: String::new(),
        plot: options.plot,
    };
    report.markdown = report::table1_markdown(&report, options);
    report.csv = report::csv(&report)?;
    Ok(report)
}

/// The final AO of `with_mip` against the same configuration without the MIP, over the covered
/// pixels.
fn mip_error(frame: &mut Frame, with_mip: &AoParams, covered: &[bool]) -> Result<MipError> {
    let mut final_ao = |params: &AoParams| -> Result<Vec<f32>> {
        frame.record_ao(params)?;
        frame.run()?;
        frame.read_ao()
    };
    let without = final_ao(&AoParams { depth_mip: false, ..*with_mip })?;
    let with = final_ao(with_mip)?;
    let (w, h) = (frame.width, frame.height);
    let perceptual = yee(&RgbImage::from_grey(w, h, &without), &RgbImage::from_grey(w, h, &with), &YeeOptions::default());
    Ok(MipError { rmse: rmse(&with, &without, covered), yee_failing_pixels: perceptual.failing_pixels, yee_visible: perceptual.visible })
}

/// The scene's G-buffer, read once: the median linear depth over the pixels it covers, and which
/// pixels those are.
fn coverage(frame: &mut Frame) -> Result<(Vec<f32>, Vec<bool>)> {
    frame.run_gbuffer()?;
    let texels = frame.read_gbuffer()?.texels;
    let covered: Vec<bool> = texels.iter().map(|t| is_covered(t)).collect();
    let mut depths: Vec<f32> = texels.iter().map(|t| t[3]).filter(|&z| z > 0.0).collect();
    if depths.is_empty() {
        return Err(Error::Other("the scene covers no pixel from its camera: nothing to time".into()));
    }
    depths.sort_by(|a, b| a.total_cmp(b));
    Ok((depths, covered))
}

/// R f / z over the covered pixels' sorted depths: far pixels project R smallest, so the 5th
/// percentile of the projection is the 95th of the depth.
fn radius_projection(radius: f32, focal: f32, depths: &[f32]) -> Percentiles {
    let at = |q| radius * focal / quantile(depths, q);
    Percentiles { p5: at(0.95), median: at(0.5), p95: at(0.05) }
}

/// The value at quantile `q` of sorted, non-empty `values`: index ⌊q n⌋ (the upper median).
fn quantile(values: &[f32], q: f64) -> f32 {
    values[((values.len() as f64 * q) as usize).min(values.len() - 1)]
}

#[cfg(test)]
mod tests {
    use super::radius_projection;

    #[test]
    fn radius_projection_takes_far_pixels_for_its_low_percentile() {
        // f = 8, R = 1: depths 1, 2, 4 project to 8, 4, 2 px
        let p = radius_projection(1.0, 8.0, &[1.0, 2.0, 4.0]);
        assert_eq!((p.p5, p.median, p.p95), (2.0, 4.0, 8.0));
    }
}
