//! `sepao`: render AO images, list devices, and run the Table 1 benchmark.

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use sepao::experiments::render::{Still, StillOptions};
use sepao::experiments::report::Report;
use sepao::experiments::table1::{self, Table1Options};
use sepao::scene::{Effect, Scene};
use sepao::vk::{self, InstanceOptions};
use sepao::{AoParams, Technique, Variant};
use std::path::{Path, PathBuf};

#[derive(Parser)]
#[command(name = "sepao", version, about = "Separable Approximation of Ambient Occlusion (Huang et al., EG 2011) on Vulkan")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Args, Clone, Debug)]
struct DeviceArgs {
    /// Vulkan device: an index or part of a name (see `sepao info`); default: the environment's
    /// SEPAO_DEVICE, else a GPU, else lavapipe.
    #[arg(long, env = "SEPAO_DEVICE")]
    device: Option<String>,
    /// Enable the Khronos validation layer (with synchronisation validation) and print its
    /// messages; any message makes the command fail.
    #[arg(long)]
    validation: bool,
}

/// The scene and its AO, as `render` and `view` take them.
#[derive(Args, Clone, Debug)]
struct SceneArgs {
    /// A built-in scene (see `sepao scenes`), an OBJ file, a glTF 2.0 file (.gltf, .glb) or a scene file (.toml).
    #[arg(long, default_value = "default")]
    scene: String,
    /// Default: the scene file's resolution, else 1024.
    #[arg(long)]
    width: Option<u32>,
    /// Default: the scene file's resolution, else 768.
    #[arg(long)]
    height: Option<u32>,
    /// crytek, vo, hbao or gtao (default: the scene file's, else crytek).
    #[arg(long)]
    technique: Option<Technique>,
    /// full, separable, separable-global, cross-naive, cross-polar (Crytek and VO),
    /// separable-whole-lines, single-axis or single-axis-2k (default: the scene file's, else
    /// separable). separable-naive and separable-polar are aliases of cross-naive and
    /// cross-polar.
    #[arg(long)]
    variant: Option<Variant>,
    /// Kernel size k: odd, 3 … 63 (default: the scene file's, else 11).
    #[arg(long, conflicts_with = "preset")]
    size: Option<u32>,
    /// A quality preset instead of --size: low, medium, high or ultra (4, 8, 18, 54 samples
    /// a pixel), mapped to the technique and variant's kernel size.
    #[arg(long)]
    preset: Option<sepao::Preset>,
    /// The AO's strength in the shading and in ao.png: AO^power (default: the scene's; 2.2
    /// for the default and interior scenes, else 1). ao.exr and report.json keep the raw AO.
    #[arg(long)]
    power: Option<f32>,
    /// AO radius in scene units (default: the scene file's, else the scene's suggestion).
    #[arg(long)]
    radius: Option<f32>,
    /// Interleaved pattern side m (1, 2, 4 or 8).
    #[arg(long)]
    pattern: Option<u32>,
    /// Where the taps lie: world (the window scaled to R's projection) or pixel (one tap a
    /// pixel, the paper's Eq. (1); R only bounds which occluders count). Default: the scene
    /// file's, else world.
    #[arg(long)]
    layout: Option<sepao::TapLayout>,
    /// Taps 16 px or more from the centre read a depth MIP (SAO's point-sampled chain, built
    /// by a prefilter pass) instead of the G-buffer (default: the scene file's, else off).
    #[arg(long)]
    depth_mip: bool,
    /// What the AO taps read: gbuffer (16 bytes a tap), r32f (a 4-byte depth image, the same
    /// AO; the default) or r16f (2 bytes, half-float depths).
    #[arg(long)]
    tap_depth: Option<sepao::TapDepth>,
    /// Which blur: separable (the geometric weight x then y; the default), bilateral (the same
    /// weight over the whole window) or box (no geometric weight).
    #[arg(long)]
    blur: Option<sepao::BlurKind>,
    /// The effects, comma-separated: ao, blur, shading, direct, shadows (default: the scene
    /// file's, else ao,blur).
    #[arg(long, value_delimiter = ',')]
    effects: Option<Vec<Effect>>,
    /// Leave the blur out of the default effects.
    #[arg(long)]
    no_blur: bool,
    /// Which of a scene file's or glTF file's cameras to render from (1 = the first).
    #[arg(long, default_value_t = 1)]
    camera: usize,
    /// Put the camera here instead (x,y,z in scene units). An OBJ given to --scene is
    /// framed from outside its bounding box; to look at a closed interior (a room, an
    /// atrium) from within, give --eye and --target.
    #[arg(long, value_delimiter = ',', num_args = 1)]
    eye: Option<Vec<f32>>,
    /// Look at this point (x,y,z).
    #[arg(long, value_delimiter = ',', num_args = 1)]
    target: Option<Vec<f32>>,
    /// Vertical field of view, degrees.
    #[arg(long)]
    fov: Option<f32>,
}

impl SceneArgs {
    fn options(self, submit_ms: f64) -> StillOptions {
        let SceneArgs { scene, width, height, technique, variant, size, preset, power, radius, pattern, layout, depth_mip, tap_depth, blur, effects, no_blur, camera, eye, target, fov } = self;
        StillOptions {
            scene,
            width,
            height,
            technique,
            variant,
            size,
            preset,
            power,
            radius,
            pattern,
            layout,
            depth_mip,
            tap_depth,
            blur_kind: blur,
            effects,
            no_blur,
            camera,
            eye,
            target,
            fov,
            submit_ms,
            frame_index: 0,
        }
    }
}

fn parse_scale(text: &str) -> Result<sepao::viewer::settings::RenderScale, String> {
    sepao::viewer::settings::RenderScale::parse(text).map_err(|e| e.to_string())
}

/// `sepao table1`'s command line: [`Table1Options`] with `--quiet`; its defaults are the
/// library's (`Table1Options::default()`), so they are written once.
#[derive(Clone, Debug, clap::Args)]
struct Table1Args {
    /// A built-in scene (see `sepao scenes`), an OBJ file, a glTF 2.0 file (.gltf, .glb) or a scene file (.toml).
    #[arg(long, default_value = "default")]
    scene: String,
    #[arg(long, default_value_t = Table1Options::default().width)]
    width: u32,
    #[arg(long, default_value_t = Table1Options::default().height)]
    height: u32,
    /// Kernel sizes, comma-separated (odd, 3 … 63).
    #[arg(long, value_delimiter = ',', default_values_t = Table1Options::default().sizes)]
    sizes: Vec<u32>,
    /// Techniques, comma-separated (the paper's three and GTAO).
    #[arg(long, value_delimiter = ',', default_values_t = Table1Options::default().techniques)]
    techniques: Vec<Technique>,
    /// Variants, comma-separated (Table 1 compares full and separable).
    #[arg(long, value_delimiter = ',', default_values_t = Table1Options::default().variants)]
    variants: Vec<Variant>,
    /// Tap layouts, comma-separated: world (the window scaled to R's projection) and pixel
    /// (one tap a pixel, as the paper's Eq. (1) and its Table 1).
    #[arg(long, value_delimiter = ',', default_values_t = Table1Options::default().layouts)]
    layouts: Vec<sepao::TapLayout>,
    /// Interleaved rounds: every configuration runs once a round.
    #[arg(long, default_value_t = Table1Options::default().rounds)]
    rounds: u32,
    /// Timed frames per configuration and round.
    #[arg(long, default_value_t = Table1Options::default().frames)]
    frames: u32,
    /// Untimed warm-up frames per configuration and round, before its timed ones.
    #[arg(long, default_value_t = Table1Options::default().warmup)]
    warmup: u32,
    /// AO radius (default: the scene's suggestion).
    #[arg(long, conflicts_with = "radius_px")]
    radius: Option<f32>,
    /// Cost against radius instead: at each size, R set so that its projection at the scene's
    /// median depth is each of these many pixels (world layout; comma-separated).
    #[arg(long, value_delimiter = ',')]
    radius_px: Vec<f32>,
    /// Also time every configuration with the depth MIP (its prefilter counted as an AO pass),
    /// side by side with the same configuration without it, and measure what the MIP changes in
    /// the image (RMSE and Yee against the same variant without it).
    #[arg(long)]
    depth_mip: bool,
    /// Also time every configuration's floor twin (the same taps at the same positions, without
    /// the estimator's maths) in the same rounds, and report each AO pass's time over its floor.
    #[arg(long)]
    floors: bool,
    /// What the taps read, comma-separated: gbuffer, r32f, r16f; each configuration is timed
    /// with each, in the same rounds.
    #[arg(long, value_delimiter = ',', default_values_t = Table1Options::default().tap_depths)]
    tap_depths: Vec<sepao::TapDepth>,
    /// The blurs, comma-separated: bilateral, separable, box; each configuration is timed with
    /// each, in the same rounds ("AO + blur" figures use the first).
    #[arg(long, value_delimiter = ',', default_values_t = Table1Options::default().blurs)]
    blurs: Vec<sepao::BlurKind>,
    /// Also time cross-polar and cross-naive as the two passes they ran as before (pass 1's
    /// line through an image), in the same rounds.
    #[arg(long)]
    two_pass_cross: bool,
    /// Interleaved pattern side.
    #[arg(long, default_value_t = Table1Options::default().pattern)]
    pattern: u32,
    /// Write table1.md, table1.csv and table1.json here.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also write time_vs_size.png, or time_vs_radius.png (into --out, or the current folder).
    #[arg(long)]
    plot: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    #[command(flatten)]
    device: DeviceArgs,
}

impl From<&Table1Args> for Table1Options {
    fn from(a: &Table1Args) -> Table1Options {
        Table1Options {
            width: a.width,
            height: a.height,
            sizes: a.sizes.clone(),
            techniques: a.techniques.clone(),
            variants: a.variants.clone(),
            layouts: a.layouts.clone(),
            rounds: a.rounds,
            frames: a.frames,
            warmup: a.warmup,
            radius: a.radius,
            radius_px: a.radius_px.clone(),
            depth_mip: a.depth_mip,
            floors: a.floors,
            tap_depths: a.tap_depths.clone(),
            blurs: a.blurs.clone(),
            two_pass_cross: a.two_pass_cross,
            pattern: a.pattern,
            plot: a.plot,
        }
    }
}

/// The library's progress, drawn as an indicatif bar on stderr (hidden with `--quiet`, and by
/// indicatif itself when stderr is not a terminal).
struct Bar(indicatif::ProgressBar);

impl Bar {
    fn new(quiet: bool) -> Bar {
        let bar = if quiet { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(0) };
        bar.set_style(
            indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} {prefix}  {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Bar(bar)
    }
}

impl sepao::progress::Progress for Bar {
    fn stage(&self, what: &str, len: u64) {
        self.0.reset();
        self.0.set_length(len);
        self.0.set_prefix(what.to_string());
    }
    fn message(&self, message: &str) {
        self.0.set_message(message.to_string());
    }
    fn advance(&self, steps: u64) {
        self.0.inc(steps);
    }
    fn finish(&self) {
        self.0.finish_and_clear();
    }
}

/// The validation logs of the devices this process opened with `--validation`; `main` fails
/// when any of them holds a message, so a validated run cannot pass with a validation error.
static VALIDATION_LOGS: std::sync::Mutex<Vec<vk::ValidationLog>> = std::sync::Mutex::new(Vec::new());

fn watch_validation(log: vk::ValidationLog) {
    if let Ok(mut logs) = VALIDATION_LOGS.lock() {
        logs.push(log);
    }
}

fn validation_message_count() -> usize {
    VALIDATION_LOGS.lock().map(|logs| logs.iter().map(|l| l.messages().len()).sum()).unwrap_or(0)
}

impl DeviceArgs {
    fn open(&self) -> sepao::Result<std::sync::Arc<vk::Device>> {
        let options = InstanceOptions { validation: self.validation, sync_validation: self.validation, print_messages: true, ..Default::default() };
        let device = sepao::open_device(&options, self.device.as_deref())?;
        if self.validation {
            watch_validation(device.validation_log());
        }
        Ok(device)
    }
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene: the effects it calls for (default: AO and its blur). Writes ao.png and
    /// ao.exr (with AO), final.png (with shading), normals.png, depth.png and report.json.
    Render {
        #[command(flatten)]
        scene: SceneArgs,
        /// The longest a submission should run, in ms: each AO pass runs in bands of workgroup
        /// rows sized to it (a desktop GPU's watchdog resets a device whose submission runs for
        /// a couple of seconds). The image does not depend on it.
        #[arg(long, default_value_t = 500.0)]
        submit_ms: f64,
        /// Frame N of the per-frame rotation of the interleaved frames (a golden-ratio sequence
        /// within each layout's symmetry; 0, the default, is a single frame's pattern; 0 … 4180).
        #[arg(long, default_value_t = 0)]
        frame_index: u32,
        #[arg(long, default_value = "out")]
        out: PathBuf,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// The scene live in a window: the effects it calls for, a controls panel, the variant
    /// beside the full form (split screen, difference, Yee map) and every pass's GPU time.
    /// Keys: WASD/arrows move, Q/E down and up, Shift faster, drag to look (or orbit), scroll,
    /// P prints the camera, F1 hides the panel, Esc quits.
    View {
        #[command(flatten)]
        scene: SceneArgs,
        /// Present as fast as frames come (MAILBOX, else IMMEDIATE, where the surface offers
        /// them) instead of FIFO.
        #[arg(long)]
        no_vsync: bool,
        /// The render resolution as a fraction of the window's: 1, 1/2 or 1/4 (upscaled to the
        /// window).
        #[arg(long, default_value = "1", value_parser = parse_scale)]
        scale: sepao::viewer::settings::RenderScale,
        /// Frames the rolling medians of the timings are over.
        #[arg(long, default_value_t = 30)]
        median_frames: usize,
        /// Drive the viewer with a fixed sequence of steps (see docs/commands.md); the exit
        /// code says whether it reached its `quit`.
        #[arg(long)]
        script: Option<PathBuf>,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// List the built-in scenes.
    Scenes,
    /// What accuracy costs in time: every technique × variant × size, timed, against `full`
    /// and against a ray-traced truth. Writes tradeoff.md, tradeoff.csv, tradeoff.json and
    /// tradeoff.png.
    Tradeoff {
        #[arg(long, default_value = "default")]
        scene: String,
        #[arg(long, value_delimiter = ',', default_value = "5,11,21")]
        sizes: Vec<u32>,
        /// Run at quality presets instead of sizes (`--presets` alone: all four; or a list):
        /// every technique and variant at the size its preset maps it to.
        #[arg(long, value_delimiter = ',', num_args = 0.., default_missing_value = "low,medium,high,ultra")]
        presets: Option<Vec<sepao::Preset>>,
        #[arg(long, default_value_t = 512)]
        width: u32,
        #[arg(long, default_value_t = 384)]
        height: u32,
        #[arg(long)]
        radius: Option<f32>,
        /// Where the taps lie, for every configuration: world or pixel (see `render --help`).
        #[arg(long, default_value = "world")]
        layout: sepao::TapLayout,
        /// Interleaved timing rounds: every configuration runs once a round.
        #[arg(long, default_value_t = 5)]
        rounds: u32,
        /// Timed frames per configuration and round.
        #[arg(long, default_value_t = 2)]
        frames: u32,
        /// Untimed frames per configuration and round, before its timed ones.
        #[arg(long, default_value_t = 1)]
        warmup: u32,
        /// Rays per pixel of the ray-traced truths.
        #[arg(long, default_value_t = 1024)]
        rays: u32,
        /// The depth truth's shell behind every visible surface, in R.
        #[arg(long, default_value_t = 0.5)]
        depth_thickness: f32,
        /// Where the references are cached.
        #[arg(long, default_value = "target/truth-cache")]
        cache: PathBuf,
        #[arg(long, default_value = "out/tradeoff")]
        out: PathBuf,
        /// Measure nothing: read a stored tradeoff.json, mark its frontiers by the current rule
        /// and write the report (tables, CSV, JSON, plot) to --out.
        #[arg(long, value_name = "TRADEOFF_JSON", conflicts_with_all = ["scene", "sizes", "presets", "width", "height", "radius", "layout", "rounds", "frames", "warmup", "rays", "depth_thickness", "cache"])]
        from: Option<PathBuf>,
        #[arg(long)]
        quiet: bool,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// The kernels of one plan as self-contained GLSL compute shaders (includes expanded,
    /// constants inlined, its specialisation constants' defaults set), each with its SPIR-V,
    /// the frame table as data, and a README of the passes, their bindings and barriers.
    Shaders {
        /// crytek, vo, hbao or gtao.
        #[arg(long, default_value = "crytek")]
        technique: Technique,
        #[arg(long, default_value = "separable-polar")]
        variant: Variant,
        /// Kernel size k: odd, 3 … 63.
        #[arg(long, default_value_t = 11, conflicts_with = "preset")]
        size: u32,
        /// A quality preset instead of --size (low, medium, high, ultra).
        #[arg(long)]
        preset: Option<sepao::Preset>,
        /// AO radius R in scene units (it enters the push constants).
        #[arg(long, default_value_t = sepao::AoParams::default().radius)]
        radius: f32,
        /// Interleaved pattern side m (1, 2, 4 or 8).
        #[arg(long, default_value_t = sepao::AoParams::default().pattern)]
        pattern: u32,
        #[arg(long, default_value = "world")]
        layout: sepao::TapLayout,
        #[arg(long)]
        depth_mip: bool,
        /// Leave the blur pass out of the plan.
        #[arg(long)]
        no_blur: bool,
        /// The image the dispatch sizes and push constants are written for.
        #[arg(long, default_value_t = 1024)]
        width: u32,
        #[arg(long, default_value_t = 768)]
        height: u32,
        /// The vertical field of view of the push constants' focal length, degrees.
        #[arg(long, default_value_t = 45.0)]
        fov: f32,
        #[arg(long, default_value = "out/shaders")]
        out: PathBuf,
    },
    /// The paper's Figs. 2, 3 and 4 on a scene, for every technique, as captioned PNGs.
    Figures {
        #[arg(long, default_value = "default")]
        scene: String,
        #[arg(long, default_value_t = 384)]
        width: u32,
        #[arg(long, default_value_t = 288)]
        height: u32,
        #[arg(long, default_value_t = 11)]
        size: u32,
        #[arg(long)]
        radius: Option<f32>,
        #[arg(long, default_value = "out/figures")]
        out: PathBuf,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Every metric for two images (PNG or EXR): RMSE, PSNR, SSIM, FLIP and Yee 2004.
    Compare {
        a: PathBuf,
        b: PathBuf,
        /// Write the Yee difference image here (white = no visible difference, black = visible).
        #[arg(long)]
        diff: Option<PathBuf>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// List the Vulkan devices.
    Info {
        #[arg(long)]
        validation: bool,
    },
    /// Accuracy across frames: every technique × variant × size accumulated over frames (the
    /// interleaved frames turning each frame) along a camera path, against converged `full`.
    /// Writes temporal.md, temporal.csv, temporal.json and the plots.
    Temporal {
        #[arg(long, default_value = "default")]
        scene: String,
        #[arg(long, value_delimiter = ',', default_value = "11")]
        sizes: Vec<u32>,
        /// Frame counts at which the error is measured (rising; the last is how many frames run).
        #[arg(long, value_delimiter = ',', default_value = "1,2,4,8,16,32,64")]
        frames: Vec<u32>,
        /// static, orbit (0.5° a frame about the target) or dolly (towards the target).
        #[arg(long, default_value = "static")]
        path: sepao::experiments::temporal::CameraPath,
        #[arg(long, value_delimiter = ',', default_value = "crytek,vo,hbao,gtao")]
        techniques: Vec<Technique>,
        /// Variants, each where it applies (default: all).
        #[arg(long, value_delimiter = ',')]
        variants: Option<Vec<Variant>>,
        #[arg(long, default_value_t = 256)]
        width: u32,
        #[arg(long, default_value_t = 192)]
        height: u32,
        #[arg(long)]
        radius: Option<f32>,
        /// No blur at all.
        #[arg(long)]
        no_blur: bool,
        /// Which blur: separable (the default), bilateral or box (as render's --blur).
        #[arg(long = "blur", default_value = "separable")]
        blur_kind: sepao::BlurKind,
        /// What the AO taps read: r32f (the default), gbuffer or r16f (as render's --tap-depth).
        #[arg(long, default_value = "r32f")]
        tap_depth: sepao::TapDepth,
        /// Where the blur runs: before the accumulation (on each frame) or after it.
        #[arg(long, default_value = "before")]
        blur_order: sepao::ao::temporal::BlurOrder,
        /// Clamp the reprojected history to this frame's 3 × 3 neighbourhood.
        #[arg(long)]
        clamp: bool,
        /// N: a running mean for N frames, then an exponential history of weight 1/N.
        #[arg(long, default_value_t = 64)]
        history: u32,
        /// Converged full: doubling its frames changes it by less than this RMSE.
        #[arg(long, default_value_t = 2e-4)]
        converge_tolerance: f64,
        /// Converged full: at most this many frames.
        #[arg(long, default_value_t = 256)]
        converge_max: u32,
        #[arg(long, default_value = "target/truth-cache")]
        cache: PathBuf,
        #[arg(long, default_value = "out/temporal")]
        out: PathBuf,
        /// Measure nothing: read a stored temporal.json and write its tables and plots to --out.
        #[arg(long, value_name = "TEMPORAL_JSON", conflicts_with_all = ["scene", "sizes", "frames", "path", "techniques", "variants", "width", "height", "radius", "no_blur", "blur_kind", "tap_depth", "blur_order", "clamp", "history", "converge_tolerance", "converge_max", "cache"])]
        from: Option<PathBuf>,
        #[arg(long)]
        quiet: bool,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// The paper's Table 1: full against separable, per technique and size, from GPU timestamps.
    Table1(Table1Args),
    /// Every variant of every technique against `full`: RMSE and axis-aligned error structure.
    Ablation {
        #[arg(long, default_value = "default")]
        scene: String,
        #[arg(long, default_value_t = 1024)]
        width: u32,
        #[arg(long, default_value_t = 768)]
        height: u32,
        #[arg(long, default_value_t = 11)]
        size: u32,
        #[arg(long)]
        radius: Option<f32>,
        #[arg(long, default_value_t = 4)]
        pattern: u32,
        #[arg(long)]
        no_blur: bool,
        /// Write ablation.md, ablation.json and every variant's AO image here.
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        device: DeviceArgs,
    },
}


fn main() {
    let cli = Cli::parse();
    if let Err(e) = run(cli) {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
    let messages = validation_message_count();
    if messages > 0 {
        eprintln!("error: the validation layer reported {messages} message(s) (printed above as `vulkan: …`)");
        std::process::exit(1);
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Info { validation } => {
            let instance = vk::Instance::new(&InstanceOptions { validation, sync_validation: validation, print_messages: true, ..Default::default() })?;
            if validation {
                watch_validation(instance.validation_log());
            }
            let devices = vk::list_devices(&instance)?;
            if devices.is_empty() {
                return Err(sepao::Error::NoDevice.into());
            }
            for d in devices {
                println!(
                    "{}: {} ({}), Vulkan {}, driver {}, timestamps: {} bits × {} ns, max image {}",
                    d.index, d.name, d.kind, d.api_version, d.driver_version, d.timestamp_valid_bits, d.timestamp_period_ns, d.max_image_dimension_2d
                );
            }
            Ok(())
        }
        Command::Tradeoff { from: Some(stored), out, .. } => {
            let report = sepao::experiments::tradeoff::TradeoffReport::read(&stored)?;
            report.write(&out)?;
            print!("{}", report.markdown());
            Ok(())
        }
        Command::Tradeoff { scene, sizes, presets, width, height, radius, layout, rounds, frames, warmup, rays, depth_thickness, cache, out, from: None, quiet, device } => {
            let scene = Scene::load(&scene)?;
            let device = device.open()?;
            let schedule = sepao::experiments::timing::Schedule { rounds, warmup, frames };
            let presets = presets.unwrap_or_default();
            let options = sepao::experiments::tradeoff::TradeoffOptions { sizes, presets, width, height, radius, layout, schedule, rays, seed: 1, depth_thickness, cache };
            let report = sepao::experiments::tradeoff::run(&device, &scene, &options, &Bar::new(quiet))?;
            report.write(&out)?;
            print!("{}", report.markdown());
            Ok(())
        }
        Command::Shaders { technique, variant, size, preset, radius, pattern, layout, depth_mip, no_blur, width, height, fov, out } => {
            let size = preset.map_or(size, |p| p.size_for(technique, variant));
            let params = sepao::AoParams { technique, variant, size, radius, pattern, layout, depth_mip, blur: !no_blur, ..sepao::AoParams::default() };
            let options = sepao::experiments::shader_export::ShaderExportOptions { params, width, height, fov_y_deg: fov, ..Default::default() };
            for path in sepao::experiments::shader_export::export(&options)?.write(&out)? {
                println!("wrote {}", path.display());
            }
            Ok(())
        }
        Command::Figures { scene, width, height, size, radius, out, device } => {
            let scene = Scene::load(&scene)?;
            let device = device.open()?;
            let options = sepao::experiments::figures::FiguresOptions { width, height, size, radius };
            for path in sepao::experiments::figures::run(&device, &scene, &options)?.write(&out)? {
                println!("wrote {}", path.display());
            }
            Ok(())
        }
        Command::Compare { a, b, diff, json } => {
            let report = sepao::eval::compare::compare_files(&a, &b, diff.as_deref())?;
            if json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                print!("{}", report.text());
            }
            Ok(())
        }
        Command::Scenes => {
            for (name, about) in sepao::scene::builtin_descriptions() {
                println!("{name:>18}  {about}");
            }
            Ok(())
        }
        Command::Render { scene, submit_ms, frame_index, out, device } => {
            let options = StillOptions { frame_index, ..scene.options(submit_ms) };
            let still = Still::new(&options)?;
            let device = device.open()?;
            let report = still.render(&device, &Bar::new(false))?;
            report.write(&out)?;
            for p in &report.summary.passes {
                println!("{:>16}: {}", p.pass.name(), p.gpu_ms.map(|m| format!("{m:.3} ms")).unwrap_or("n/a".into()));
            }
            println!("wrote {}", out.display());
            Ok(())
        }
        Command::View { scene, no_vsync, scale, median_frames, script, device } => {
            let options = sepao::viewer::ViewOptions {
                still: scene.options(500.0),
                device: device.device,
                validation: device.validation,
                vsync: !no_vsync,
                scale,
                median_frames,
                script,
            };
            let outcome = sepao::viewer::run(&options)?;
            if let Some(log) = outcome.validation {
                watch_validation(log);
            }
            Ok(())
        }
        Command::Ablation { scene, width, height, size, radius, pattern, no_blur, out, device } => {
            let scene = Scene::load(&scene)?;
            let base = AoParams { size, radius: radius.unwrap_or(scene.suggested_radius), pattern, blur: !no_blur, ..AoParams::default() };
            base.validate()?;
            let device = device.open()?;
            let options = sepao::experiments::ablation::AblationOptions { width, height, base };
            let report = sepao::experiments::ablation::run(&device, &scene, &options)?;
            if let Some(dir) = &out {
                report.write(dir)?;
            }
            print!("{}", report.markdown);
            Ok(())
        }
        Command::Temporal { from: Some(stored), out, .. } => {
            let report = sepao::experiments::temporal::TemporalReport::read(&stored)?;
            report.write(&out)?;
            print!("{}", report.markdown());
            Ok(())
        }
        Command::Temporal { scene, sizes, frames, path, techniques, variants, width, height, radius, no_blur, blur_kind, tap_depth, blur_order, clamp, history, converge_tolerance, converge_max, cache, out, from: None, quiet, device } => {
            use sepao::experiments::temporal::{self, TemporalOptions};
            let temporal = sepao::ao::temporal::Temporal { history, blur: blur_order, clamp, ..Default::default() };
            let variants = variants.unwrap_or_else(|| Variant::ALL.to_vec());
            let options = TemporalOptions { sizes, frames, path, techniques, variants, width, height, radius, blur: !no_blur, blur_kind, tap_depth, temporal, converge_tolerance, converge_max, cache };
            options.check()?;
            let scene = Scene::load(&scene)?;
            let device = device.open()?;
            let report = temporal::run(&device, &scene, &options, &Bar::new(quiet))?;
            report.write(&out)?;
            print!("{}", report.markdown());
            Ok(())
        }
        Command::Table1(args) => {
            let scene = Scene::load(&args.scene)?;
            let options = Table1Options::from(&args);
            options.check(&scene)?;
            let device = args.device.open()?;
            let report = table1::run(&device, &scene, &options, &Bar::new(args.quiet)).context("table1")?;
            match &args.out {
                Some(dir) => drop(report.write(dir)?),
                None if args.plot => drop(report.write_plot(Path::new("."))?),
                None => {}
            }
            print!("{}", report.markdown);
            Ok(())
        }
    }
}
