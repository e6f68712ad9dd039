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

use crate::ao::is_covered;
use crate::error::{Error, Result};
use crate::eval::metrics::{rmse, yee, RgbImage, YeeOptions};
use crate::output;
use crate::experiments::report::{csv_text, write_text, Fixed, MarkdownTable, Report, Shown};
use crate::progress::Progress;
use crate::gpu::{Frame, FrameTimings};
use crate::ao::PassId;
use crate::ao::plan::Plan;
use crate::scene::Scene;
use crate::ao::technique::{AoParams, BlurKind, TapDepth, TapLayout, Technique, Variant};
use crate::experiments::timing::Spread;
use crate::experiments::timing::{measure_interleaved, Schedule};
use crate::vk::{Device, DeviceInfo};
use std::sync::Arc;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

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
    /// Techniques, comma-separated (the paper's three and GTAO).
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
            let (w, h) = (crate::gpu::tap_depth_base(width, levels > 0), crate::gpu::tap_depth_base(height, levels > 0));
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
    /// Whether [`Report::write`] draws the plot too (`Table1Options::plot`).
    #[serde(skip)]
    pub plot: bool,
}

/// The paper's GTX 480 figures (ms, 1024×768, ~50k triangles): (full, separable) per size.
fn paper_ms(technique: Technique, variant: Variant, size: u32) -> Option<f64> {
    let row = match (technique, size) {
        (Technique::Crytek, 5) => (3.2, 3.4),
        (Technique::Crytek, 11) => (13.9, 5.8),
        (Technique::Crytek, 21) => (49.7, 9.9),
        (Technique::Vo, 5) => (3.5, 3.6),
        (Technique::Vo, 11) => (14.8, 5.9),
        (Technique::Vo, 21) => (51.9, 9.9),
        (Technique::Hbao, 5) => (3.6, 3.5),
        (Technique::Hbao, 11) => (15.0, 6.0),
        (Technique::Hbao, 21) => (51.9, 10.2),
        _ => return None,
    };
    match variant {
        Variant::Full => Some(row.0),
        Variant::Separable => Some(row.1),
        _ => None,
    }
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
        if self.tap_depths.is_empty() || self.blurs.is_empty() {
            return Err(Error::InvalidParameter("--tap-depths and --blurs: give at least one of each".into()));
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
                                    for &two_pass_cross in two_pass {
                                        let params = AoParams { tap_depth, blur_kind, two_pass_cross, ..base };
                                        configs.push((params, radius_px));
                                        if self.depth_mip {
                                            configs.push((AoParams { depth_mip: true, ..params }, radius_px));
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
    let pixels = options.width as f64 * options.height as f64;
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
            let ns_per_tap = if taps > 0 { ms.median * 1e6 / (taps as f64 * pixels) } else { f64::NAN };
            let has_floor = pass.is_some_and(|p| p.kernel().has_floor_twin());
            let floor_ms = floor_frames.as_deref().filter(|_| has_floor).map(|f| pass_ms(f, id).median);
            let tap_bytes = pass.map_or(0, |p| tap_image_bytes(p, options.width, options.height));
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
    report.markdown = if options.radius_px.is_empty() { markdown(&report, options) } else { radius_markdown(&report, options) };
    if options.depth_mip {
        report.markdown.push_str(&mip_markdown(&report, options));
    }
    if options.radius_px.is_empty() {
        report.markdown.push_str(&variants_markdown(&report, options));
    }
    report.csv = csv(&report)?;
    Ok(report)
}

impl Table1Report {
    /// The plot: time against size, or against radius for a radius sweep.
    pub fn write_plot(&self, dir: &Path) -> Result<PathBuf> {
        output::create_dir(dir)?;
        if self.results.iter().any(|c| c.radius_px.is_some()) {
            let path = dir.join("time_vs_radius.png");
            plots::time_vs_radius(self, &path)?;
            Ok(path)
        } else {
            let path = dir.join("time_vs_size.png");
            plots::time_vs_size(self, &path)?;
            Ok(path)
        }
    }
}

impl Report for Table1Report {
    /// table1.md, table1.csv, table1.json, and the plot when it was asked for.
    fn write(&self, dir: &Path) -> Result<Vec<PathBuf>> {
        output::create_dir(dir)?;
        let mut files = vec![write_text(dir, "table1.md", &self.markdown)?, write_text(dir, "table1.csv", &self.csv)?];
        let json = dir.join("table1.json");
        output::write_json(&json, self)?;
        files.push(json);
        if self.plot {
            files.push(self.write_plot(dir)?);
        }
        Ok(files)
    }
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

/// One configuration of a run, by all that tells it apart.
fn find_config(r: &Table1Report, layout: TapLayout, t: Technique, v: Variant, k: u32, radius_px: Option<f32>, depth_mip: bool) -> Option<&ConfigResult> {
    r.results.iter().find(|c| c.layout == layout && c.technique == t && c.variant == v && c.size == k && c.radius_px == radius_px && c.depth_mip == depth_mip)
}

/// A configuration of Table 1 proper (without the depth MIP; the first tap depth and blur, the
/// cross in one pass: the configurations come in that order).
fn find(r: &Table1Report, layout: TapLayout, t: Technique, v: Variant, k: u32) -> Option<&ConfigResult> {
    find_config(r, layout, t, v, k, None, false)
}

/// A configuration without the MIP, by its taps, blur and passes too.
fn find_exact(r: &Table1Report, layout: TapLayout, t: Technique, v: Variant, k: u32, tap: TapDepth, blur: BlurKind, two_pass: bool) -> Option<&ConfigResult> {
    r.results.iter().find(|c| {
        c.layout == layout
            && c.technique == t
            && c.variant == v
            && c.size == k
            && c.radius_px.is_none()
            && !c.depth_mip
            && c.tap_depth == tap
            && c.blur == blur
            && c.two_pass_cross == two_pass
    })
}

/// A configuration's name in the per-pass table: the variant, and whatever sets it apart.
fn config_label(c: &ConfigResult, options: &Table1Options) -> String {
    let mut label = c.variant.to_string();
    if c.depth_mip {
        label.push_str(" + MIP");
    }
    if c.two_pass_cross {
        label.push_str(", two passes");
    }
    if options.tap_depths.len() > 1 {
        label.push_str(&format!(", taps {}", c.tap_depth));
    }
    if options.blurs.len() > 1 {
        label.push_str(&format!(", blur {}", c.blur));
    }
    label
}

/// A speed-up both ways: the median of the per-round ratios (with their min–max), and the ratio
/// of the two configurations' minimum times (noise only adds time, so each minimum is its
/// configuration's least disturbed frame).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct SpeedUp {
    pub per_round: Spread,
    pub of_minima: f64,
}

/// full / cheap, of the AO passes (`blur` false) or of AO + blur.
pub fn speed_up(full: &ConfigResult, cheap: &ConfigResult, blur: bool) -> SpeedUp {
    let (f, c) = if blur { (&full.ao_blur_ms_per_round, &cheap.ao_blur_ms_per_round) } else { (&full.ao_ms_per_round, &cheap.ao_ms_per_round) };
    let ratios: Vec<f64> = f.iter().zip(c).map(|(f, c)| f / c).collect();
    let of_minima = if blur { full.ao_blur_ms.min / cheap.ao_blur_ms.min } else { full.ao_ms.min / cheap.ao_ms.min };
    SpeedUp { per_round: Spread::of(&ratios), of_minima }
}

fn markdown(r: &Table1Report, options: &Table1Options) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "## Table 1 — {} ({}, driver {})", r.device.name, r.device.kind, r.device.driver_version);
    let _ = writeln!(
        s,
        "\n{}×{}, scene `{}` ({} triangles), radius {} (R f / z over the covered pixels: median {:.0} px, 5–95 % {:.0}–{:.0} px), \
         pattern {}×{}, workgroups {}×{}; every configuration timed in {} interleaved rounds \
         of {} warm-up and {} timed frame(s): median of the {} timed frames (min–max in brackets). \
         Times are the AO passes alone.\n",
        r.width,
        r.height,
        r.scene,
        r.triangles,
        r.radius,
        r.radius_projection_px.median,
        r.radius_projection_px.p5,
        r.radius_projection_px.p95,
        r.pattern,
        r.pattern,
        r.workgroup[0],
        r.workgroup[1],
        r.schedule.rounds,
        r.schedule.warmup,
        r.schedule.frames,
        r.schedule.timed_frames()
    );
    let techniques = &options.techniques;
    for &layout in &options.layouts {
        let (title, what) = match layout {
            TapLayout::World => ("World layout", "The k×k window scaled to the sphere of radius R around P: the tap step is (R f / z) / h pixels"),
            TapLayout::Pixel => ("Pixel layout", "The paper's Eq. (1): one tap a pixel of a k×k window, R only bounding which occluders count; the paper's Table 1 ran this one"),
        };
        let _ = writeln!(s, "\n### {title}\n\n{what}.{}\n", if layout == TapLayout::Pixel { " The paper's GTX 480 figures in parentheses." } else { "" });
        // The paper's figures stand beside the layout it measured.
        let paper_figures = |t: Technique, v: Variant, k: u32| if layout == TapLayout::Pixel { paper_ms(t, v, k) } else { None };
        let mut table = MarkdownTable::new(["Size", "Samples / Separable"].into_iter().chain(techniques.iter().map(|t| t.cited())));
        for &k in &options.sizes {
            for &v in &options.variants {
                let samples = match v {
                    Variant::Full => format!("{k}×{k} / no"),
                    Variant::Separable => format!("{k}×2 / yes"),
                    other => format!("{other}"),
                };
                let times = techniques.iter().map(|&t| match find(r, layout, t, v, k) {
                    Some(c) => {
                        let paper = paper_figures(t, v, k).map(|p| format!(" ({p} ms)")).unwrap_or_default();
                        format!("{:.1} ms [{:.1}–{:.1}]{paper}", c.ao_ms.median, c.ao_ms.min, c.ao_ms.max)
                    }
                    None => "–".into(),
                });
                table.row([k.to_string(), samples].into_iter().chain(times));
            }
        }
        s.push_str(&table.finish());
        for &cheap in options.variants.iter().filter(|&&v| v != Variant::Full && options.variants.contains(&Variant::Full)) {
            let _ = writeln!(
                s,
                "\n**Speed-up full / {cheap}, {layout} layout** (AO passes, then AO + {} blur after the slash; each as **the ratio of the two \
                 configurations' minimum times** — noise on a shared machine only adds time, so a minimum is the least disturbed frame — then \
                 the median of the per-round ratios, the AO's with their min–max; {}the sample-count bound is k²/2k = k/2)\n",
                options.blurs[0],
                if layout == TapLayout::Pixel { "the paper's figures in parentheses; " } else { "" }
            );
            let mut table = MarkdownTable::new(std::iter::once("Size").chain(techniques.iter().map(|t| t.cited())).chain(["bound"]));
            for &k in &options.sizes {
                let speedups = techniques.iter().map(|&t| match (find(r, layout, t, Variant::Full, k), find(r, layout, t, cheap, k)) {
                    (Some(f), Some(sep)) => {
                        let paper = match (paper_figures(t, Variant::Full, k), paper_figures(t, cheap, k)) {
                            (Some(a), Some(b)) => format!(" ({:.1}×)", a / b),
                            _ => String::new(),
                        };
                        let (ao, blurred) = (speed_up(f, sep, false), speed_up(f, sep, true));
                        format!(
                            "**{:.2}×** · {:.2}× [{:.2}–{:.2}] / **{:.2}×** · {:.2}×{paper}",
                            ao.of_minima, ao.per_round.median, ao.per_round.min, ao.per_round.max, blurred.of_minima, blurred.per_round.median
                        )
                    }
                    _ => "–".into(),
                });
                table.row(std::iter::once(k.to_string()).chain(speedups).chain([format!("{:.1}×", k as f64 / 2.0)]));
            }
            s.push_str(&table.finish());
        }
    }
    let _ = writeln!(s, "\n**Per pass**: median ms, and ns per tap per pixel (the full form's taps should cost no more than the separable passes')\n");
    let floors = r.results.iter().any(|c| c.passes.iter().any(|p| p.floor_ms.is_some()));
    if floors {
        let _ = writeln!(
            s,
            "With `--floors`, each AO pass beside its floor twin — the same taps at the same positions, each fetch kept alive by a sum and \
             nothing else (glsl/include/estimator_floor.glsl), timed in the same rounds: the floor is the pass's memory traffic on this \
             device, and time / floor what its arithmetic adds.\n"
        );
    }
    let floor_columns: &[&str] = if floors { &["floor ms", "÷ floor"] } else { &[] };
    let mut table = MarkdownTable::new(["layout", "technique", "variant", "k", "pass", "ms", "taps/px", "ns/tap"].iter().chain(floor_columns).chain(&["AO memory"]));
    for c in &r.results {
        for p in c.passes.iter().filter(|p| p.pass != PassId::Gbuffer) {
            let floor = match (floors, p.floor_ms, p.over_floor) {
                (false, ..) => vec![],
                (true, Some(f), Some(x)) => vec![format!("{f:.2}"), format!("{x:.2}×")],
                (true, ..) => vec!["–".into(), "–".into()],
            };
            let cells = [c.layout.to_string(), c.technique.to_string(), config_label(c, options), c.size.to_string(), p.pass.to_string(), format!("{:.2}", p.ms.median), p.taps_per_pixel.to_string(), format!("{:.3}", p.ns_per_tap)];
            table.row(cells.into_iter().chain(floor).chain([format!("{:.1} MiB", c.ao_memory_bytes as f64 / (1 << 20) as f64)]));
        }
    }
    s.push_str(&table.finish());
    s
}

/// A radius sweep's table: per technique, variant and size, the AO passes' time at each radius,
/// and each cheaper form's speed-up over the full form.
fn radius_markdown(r: &Table1Report, options: &Table1Options) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "## Cost against radius — {} ({}, driver {})", r.device.name, r.device.kind, r.device.driver_version);
    let _ = writeln!(
        s,
        "\n{}×{}, scene `{}` ({} triangles), world layout, pattern {}×{}; R set so that its projection R f / z at the scene's median \
         depth z = {:.3} is the given number of pixels; every configuration timed in {} interleaved rounds of {} warm-up and {} timed \
         frame(s): median of the {} timed frames. Times are the AO passes alone, in ms; the speed-up is full / the form, the median of \
         the per-round ratios.\n",
        r.width,
        r.height,
        r.scene,
        r.triangles,
        r.pattern,
        r.pattern,
        r.median_depth,
        r.schedule.rounds,
        r.schedule.warmup,
        r.schedule.frames,
        r.schedule.timed_frames()
    );
    let mut table = MarkdownTable::new(["technique".to_string(), "variant".into(), "k".into()].into_iter().chain(options.radius_px.iter().map(|px| format!("{px} px"))));
    let mip_states: &[bool] = if options.depth_mip { &[false, true] } else { &[false] };
    for &t in &options.techniques {
        for &v in options.variants.iter().filter(|v| v.applies_to(t)) {
            for (&k, &mip) in options.sizes.iter().flat_map(|k| mip_states.iter().map(move |m| (k, m))) {
                let times = options.radius_px.iter().map(|&px| {
                    let at = |variant: Variant| find_config(r, TapLayout::World, t, variant, k, Some(px), mip);
                    match (at(v), at(Variant::Full)) {
                        (Some(c), Some(f)) if v != Variant::Full => format!("{:.1} ({:.2}×)", c.ao_ms.median, speedup_per_round(f, c).median),
                        (Some(c), _) => format!("{:.1}", c.ao_ms.median),
                        _ => "–".into(),
                    }
                });
                table.row([t.to_string(), format!("{v}{}", if mip { " + MIP" } else { "" }), k.to_string()].into_iter().chain(times));
            }
        }
    }
    s.push_str(&table.finish());
    s
}

/// The depth MIP's table: each configuration's time without and with it, the cheaper forms'
/// speed-up over the full form when both have it, and what it changes in the image.
fn mip_markdown(r: &Table1Report, options: &Table1Options) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\n### Depth MIP\n\nEach configuration timed without and with the depth MIP in the same rounds. With it, taps d ≥ 16 px from the centre \
         read level ⌊log2 d⌋ − 3 (at most {}) of a point-sampled copy of the G-buffer; the AO time includes the prefilter that builds it \
         (in parentheses). Speed-up: full / the form, both with the MIP (median of per-round ratios). Error: the final (blurred) AO with \
         the MIP against the same configuration without it, RMSE over covered pixels, and the pixels Yee's model calls visibly \
         different (of {}).\n",
        crate::ao::plan::DEPTH_MIP_LEVELS,
        r.width * r.height
    );
    let sweep = !options.radius_px.is_empty();
    let radii: Vec<Option<f32>> = if sweep { options.radius_px.iter().map(|&p| Some(p)).collect() } else { vec![None] };
    let sweep_column: &[&str] = if sweep { &["R f/z, px"] } else { &[] };
    let mut table = MarkdownTable::new(
        ["layout", "technique", "variant", "k"].iter().chain(sweep_column).chain(&["without, ms", "with, ms (prefilter)", "with / without", "speed-up with MIP", "RMSE", "Yee px"]),
    );
    let layouts: &[TapLayout] = if sweep { &[TapLayout::World] } else { &options.layouts };
    for &layout in layouts {
        for &t in &options.techniques {
            for &v in options.variants.iter().filter(|v| v.applies_to(t)) {
                for &k in &options.sizes {
                    for &px in &radii {
                        let (Some(off), Some(on)) = (find_config(r, layout, t, v, k, px, false), find_config(r, layout, t, v, k, px, true)) else { continue };
                        let prefilter = on.passes.iter().find(|p| p.pass == PassId::DepthMip).map_or(f64::NAN, |p| p.ms.median);
                        let speedup = match find_config(r, layout, t, Variant::Full, k, px, true) {
                            Some(full) if v != Variant::Full => {
                                let x = speedup_per_round(full, on);
                                format!("{:.2}× [{:.2}–{:.2}]", x.median, x.min, x.max)
                            }
                            _ => "–".into(),
                        };
                        // Without a measured error its two columns are one dash.
                        let err = on.mip_error.map_or(vec!["–".to_string()], |e| vec![format!("{:.4}", e.rmse), format!("{}{}", e.yee_failing_pixels, if e.yee_visible { " (visible)" } else { "" })]);
                        let cells = [layout.to_string(), t.to_string(), v.to_string(), k.to_string()].into_iter().chain(px.map(|p| p.to_string()));
                        let times = [format!("{:.1}", off.ao_ms.median), format!("{:.1} ({:.2})", on.ao_ms.median, prefilter), format!("{:.2}", on.ao_ms.median / off.ao_ms.median), speedup];
                        table.row(cells.chain(times).chain(err));
                    }
                }
            }
        }
    }
    s.push_str(&table.finish());
    s
}

/// The tables of what sets configurations apart besides the variant: the taps (G-buffer or a
/// compact depth chain, with each AO pass's floor where timed), the blurs, and the cross in one
/// pass against two — each against the first of its kind, measured in the same rounds.
fn variants_markdown(r: &Table1Report, options: &Table1Options) -> String {
    let mut s = String::new();
    let ms = |c: &ConfigResult| format!("{:.1} (min {:.1})", c.ao_ms.median, c.ao_ms.min);
    let mib = |b: u64| b as f64 / (1 << 20) as f64;
    let rows = || {
        options.layouts.iter().flat_map(move |&layout| {
            options.techniques.iter().flat_map(move |&t| {
                options.variants.iter().filter(move |v| v.applies_to(t)).flat_map(move |&v| options.sizes.iter().map(move |&k| (layout, t, v, k)))
            })
        })
    };
    let (tap0, blur0) = (options.tap_depths[0], options.blurs[0]);
    if options.tap_depths.len() > 1 {
        let _ = writeln!(
            s,
            "\n### What the taps read\n\nEach configuration timed with its taps reading each source in the same rounds: `gbuffer` (16 bytes a tap), or a \
             compact depth chain (`r32f` 4 bytes, `r16f` 2) that the `tap_depth` pass writes from the G-buffer first (its time is part of the AO \
             time, and in parentheses). AO ms: median (minimum); against {tap0}: the ratio of the medians and of the minima. Per AO pass: its \
             median ms, over its floor twin's where `--floors` timed them, and the size of the image its taps read. Memory: the AO passes' images and frame table (the G-buffer, {:.1} MiB, \
             not counted: every form reads its centres).\n",
            mib(r.width as u64 * r.height as u64 * 16)
        );
        let mut table = MarkdownTable::new([
            "layout".to_string(), "technique".into(), "variant".into(), "k".into(), "taps".into(), "AO ms".into(), "prefilter ms".into(), format!("vs {tap0} (median · min)"), "passes (ms, ÷ floor, tap image)".into(), "AO memory".into(),
        ]);
        for (layout, t, v, k) in rows() {
            let Some(base) = find_exact(r, layout, t, v, k, tap0, blur0, false) else { continue };
            for &tap in &options.tap_depths {
                let Some(c) = find_exact(r, layout, t, v, k, tap, blur0, false) else { continue };
                let prefilter = c.passes.iter().find(|p| p.pass == PassId::TapDepth).map_or("–".into(), |p| format!("{:.2}", p.ms.median));
                let passes: Vec<String> = c
                    .passes
                    .iter()
                    .filter(|p| p.pass.is_ao() && p.pass != PassId::TapDepth)
                    .map(|p| {
                        let floor = p.over_floor.map(|x| format!(" ({x:.2}×)")).unwrap_or_default();
                        format!("{} {:.1}{floor} on {:.1} MiB", p.pass, p.ms.median, mib(p.tap_image_bytes))
                    })
                    .collect();
                table.row([
                    layout.to_string(),
                    t.to_string(),
                    v.to_string(),
                    k.to_string(),
                    tap.to_string(),
                    ms(c),
                    prefilter,
                    format!("{:.3} · {:.3}", c.ao_ms.median / base.ao_ms.median, c.ao_ms.min / base.ao_ms.min),
                    passes.join(", "),
                    format!("{:.1} MiB", mib(c.ao_memory_bytes)),
                ]);
            }
        }
        s.push_str(&table.finish());
    }
    if options.blurs.len() > 1 {
        let _ = writeln!(
            s,
            "\n### The blurs\n\nEach configuration timed with each blur in the same rounds (taps: {tap0}): the blur's passes, median ms (minimum), and AO + \
             blur's speed-up over `full` with the same blur (ratio of minima · median of per-round ratios).\n"
        );
        let mut table = MarkdownTable::new(["layout", "technique", "variant", "k", "blur", "blur ms", "AO + blur ms", "speed-up with this blur"]);
        for (layout, t, v, k) in rows() {
            for &blur in &options.blurs {
                let Some(c) = find_exact(r, layout, t, v, k, tap0, blur, false) else { continue };
                let blur_ms: Vec<f64> = c.passes.iter().filter(|p| p.pass.is_blur()).map(|p| p.ms.median).collect();
                let blur_min: f64 = c.passes.iter().filter(|p| p.pass.is_blur()).map(|p| p.ms.min).sum();
                let speedup = match find_exact(r, layout, t, Variant::Full, k, tap0, blur, false) {
                    Some(f) if v != Variant::Full => {
                        let x = speed_up(f, c, true);
                        format!("{:.2}× · {:.2}×", x.of_minima, x.per_round.median)
                    }
                    _ => "–".into(),
                };
                table.row([
                    layout.to_string(),
                    t.to_string(),
                    v.to_string(),
                    k.to_string(),
                    blur.to_string(),
                    format!("{:.2} (min {blur_min:.2})", blur_ms.iter().sum::<f64>()),
                    format!("{:.1} (min {:.1})", c.ao_blur_ms.median, c.ao_blur_ms.min),
                    speedup,
                ]);
            }
        }
        s.push_str(&table.finish());
    }
    if options.two_pass_cross {
        let _ = writeln!(
            s,
            "\n### The cross in one pass against two\n\nThe cross forms as one kernel walking both lines (`ao_cross`) and as the two passes \
             they ran as before (pass 1's line, or its polar sums, through an image), timed in the same rounds (taps: {tap0}). AO ms: median \
             (minimum); one / two: the ratio of the medians and of the minima; memory: the AO passes' images and frame table, `full`'s beside.\n"
        );
        let mut table = MarkdownTable::new(["layout", "technique", "variant", "k", "one pass, ms", "two passes, ms", "one / two (median · min)", "memory one / two", "full's memory"]);
        for (layout, t, v, k) in rows().filter(|row| row.2.is_cross()) {
            let (Some(one), Some(two)) = (find_exact(r, layout, t, v, k, tap0, blur0, false), find_exact(r, layout, t, v, k, tap0, blur0, true)) else { continue };
            let full = find_exact(r, layout, t, Variant::Full, k, tap0, blur0, false).map_or("–".into(), |f| format!("{:.1} MiB", mib(f.ao_memory_bytes)));
            table.row([
                layout.to_string(),
                t.to_string(),
                v.to_string(),
                k.to_string(),
                ms(one),
                ms(two),
                format!("{:.3} · {:.3}", one.ao_ms.median / two.ao_ms.median, one.ao_ms.min / two.ao_ms.min),
                format!("{:.1} / {:.1} MiB", mib(one.ao_memory_bytes), mib(two.ao_memory_bytes)),
                full,
            ]);
        }
        s.push_str(&table.finish());
    }
    s
}

/// The speed-up full / separable in each round, from each configuration's median of that round.
fn speedup_per_round(full: &ConfigResult, separable: &ConfigResult) -> Spread {
    let ratios: Vec<f64> = full.ao_ms_per_round.iter().zip(&separable.ao_ms_per_round).map(|(f, s)| f / s).collect();
    Spread::of(&ratios)
}


/// table1.csv: a [`CsvRow`] per configuration.
fn csv(r: &Table1Report) -> Result<String> {
    csv_text(r.results.iter().map(CsvRow::of))
}

/// A row of table1.csv: a configuration and its times, rounded as the columns have them.
#[derive(Serialize)]
pub struct CsvRow {
    pub layout: TapLayout,
    pub technique: Technique,
    pub variant: Variant,
    pub size: u32,
    pub radius: Shown<f32>,
    pub radius_px: Option<Shown<f32>>,
    pub depth_mip: bool,
    pub tap_depth: TapDepth,
    pub blur: BlurKind,
    pub two_pass_cross: bool,
    pub ao_ms_median: Fixed<4>,
    pub ao_ms_min: Fixed<4>,
    pub ao_ms_max: Fixed<4>,
    pub ao_blur_ms_median: Fixed<4>,
    pub ao_blur_ms_min: Fixed<4>,
    pub ao_memory_bytes: u64,
}

impl CsvRow {
    fn of(c: &ConfigResult) -> CsvRow {
        CsvRow {
            layout: c.layout,
            technique: c.technique,
            variant: c.variant,
            size: c.size,
            radius: Shown(c.radius),
            radius_px: c.radius_px.map(Shown),
            depth_mip: c.depth_mip,
            tap_depth: c.tap_depth,
            blur: c.blur,
            two_pass_cross: c.two_pass_cross,
            ao_ms_median: Fixed(c.ao_ms.median),
            ao_ms_min: Fixed(c.ao_ms.min),
            ao_ms_max: Fixed(c.ao_ms.max),
            ao_blur_ms_median: Fixed(c.ao_blur_ms.median),
            ao_blur_ms_min: Fixed(c.ao_blur_ms.min),
            ao_memory_bytes: c.ao_memory_bytes,
        }
    }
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
