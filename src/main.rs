//! `sepao`: render AO images, list devices, and run the Table 1 benchmark.

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use sepao::experiments::render::{Still, StillOptions};
use sepao::experiments::report::Report;
use sepao::experiments::table1::{self, Table1Options};
use sepao::scene::Scene;
use sepao::vk::{self, InstanceOptions};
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

/// A command that can also `--from` a stored report: every option that measures conflicts with
/// `--from`, which is every argument but `--from` itself, where the report goes, how quiet, and
/// the device (which `--from` does not open). Computed from the command, so a new option
/// conflicts without a list to keep.
fn from_conflicts_with_measuring(command: clap::Command) -> clap::Command {
    const KEEP: [&str; 6] = ["from", "out", "quiet", "device", "validation", "help"];
    let measuring: Vec<clap::Id> = command.get_arguments().map(|a| a.get_id().clone()).filter(|id| !KEEP.contains(&id.as_str())).collect();
    command.mut_arg("from", |from| from.conflicts_with_all(measuring))
}

/// An AO flag's help for a command that reads no scene file's `[ao]`: its default is the next one.
fn no_scene_file(arg: clap::Arg) -> clap::Arg {
    match arg.get_help().map(|h| h.to_string().replace("the scene file's, else ", "")) {
        Some(help) => arg.help(help),
        None => arg,
    }
}

/// `--radius`'s help where no scene suggests one: `sepao shaders` writes it into the push constants.
fn shader_radius(arg: clap::Arg) -> clap::Arg {
    let default = sepao::AoParams::default().radius;
    arg.help(format!("AO radius R in scene units, which enters the push constants (default: {default})"))
}

fn parse_scale(text: &str) -> Result<sepao::viewer::settings::RenderScale, String> {
    sepao::viewer::settings::RenderScale::parse(text).map_err(|e| e.to_string())
}

/// `sepao table1`'s command line: the scene, [`Table1Options`] (which clap reads itself, with
/// the library's defaults), where to write and the device.
#[derive(Clone, Debug, clap::Args)]
struct Table1Args {
    /// A built-in scene (see `sepao scenes`), an OBJ file, a glTF 2.0 file (.gltf, .glb) or a scene file (.toml).
    #[arg(long, default_value = "default")]
    scene: String,
    #[command(flatten)]
    options: Table1Options,
    /// Write table1.md, table1.csv and table1.json here.
    #[arg(long)]
    out: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    #[command(flatten)]
    device: DeviceArgs,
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
        scene: StillOptions,
        /// The longest a submission should run, in ms: each AO pass runs in bands of workgroup
        /// rows sized to it (a desktop GPU's watchdog resets a device whose submission runs for
        /// a couple of seconds). The image does not depend on it.
        #[arg(long, default_value_t = sepao::experiments::render::DEFAULT_SUBMIT_MS)]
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
        scene: StillOptions,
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
        #[command(flatten)]
        options: sepao::experiments::tradeoff::TradeoffOptions,
        #[arg(long, default_value = "out/tradeoff")]
        out: PathBuf,
        /// Measure nothing: read a stored tradeoff.json, mark its frontiers by the current rule
        /// and write the report (tables, CSV, JSON, plot) to --out.
        // conflicts with every option that measures (`from_conflicts_with_measuring`)
        #[arg(long, value_name = "TRADEOFF_JSON")]
        from: Option<PathBuf>,
        #[arg(long)]
        quiet: bool,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// The kernels of one plan as self-contained GLSL compute shaders (includes expanded,
    /// constants inlined, its specialisation constants' defaults set), each with its SPIR-V,
    /// the frame table as data, and a README of the passes, their bindings and barriers.
    // The AO flags are render's, read by the same types; their defaults are the library's (the
    // radius, which enters the push constants, `AoParams::default`'s, as no scene suggests one).
    #[command(mut_arg("technique", no_scene_file), mut_arg("variant", no_scene_file), mut_arg("size", no_scene_file))]
    #[command(mut_arg("radius", shader_radius), mut_arg("layout", no_scene_file), mut_arg("depth_mip", no_scene_file))]
    Shaders {
        #[command(flatten)]
        choice: sepao::ao::overrides::AoChoice,
        #[command(flatten)]
        run: sepao::ao::overrides::AoRun,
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
        #[command(flatten)]
        options: sepao::experiments::figures::FiguresOptions,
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
    #[command(mut_arg("radius", no_scene_file), mut_arg("layout", no_scene_file), mut_arg("depth_mip", no_scene_file))]
    Temporal {
        #[arg(long, default_value = "default")]
        scene: String,
        #[command(flatten)]
        options: sepao::experiments::temporal::TemporalOptions,
        #[arg(long, default_value = "out/temporal")]
        out: PathBuf,
        /// Measure nothing: read a stored temporal.json and write its tables and plots to --out.
        // conflicts with every option that measures (`from_conflicts_with_measuring`)
        #[arg(long, value_name = "TEMPORAL_JSON")]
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
        #[command(flatten)]
        options: sepao::experiments::ablation::AblationOptions,
        /// Write ablation.md, ablation.json and every variant's AO image here.
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        device: DeviceArgs,
    },
}


fn main() {
    use clap::{CommandFactory, FromArgMatches};
    let command = Cli::command().mut_subcommand("tradeoff", from_conflicts_with_measuring).mut_subcommand("temporal", from_conflicts_with_measuring);
    let cli = Cli::from_arg_matches(&command.get_matches()).unwrap_or_else(|e| e.exit());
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
        Command::Tradeoff { scene, options, out, from: None, quiet, device } => {
            let scene = Scene::load(&scene)?;
            let device = device.open()?;
            let report = sepao::experiments::tradeoff::run(&device, &scene, &options, &Bar::new(quiet))?;
            report.write(&out)?;
            print!("{}", report.markdown());
            Ok(())
        }
        Command::Shaders { choice, run, no_blur, width, height, fov, out } => {
            let ao = sepao::ao::overrides::AoOverrides { choice, run, power: None };
            let params = sepao::AoParams { blur: !no_blur, ..ao.resolve(sepao::AoParams::default().radius) };
            ao.check_applicable(&params)?;
            let options = sepao::experiments::shader_export::ShaderExportOptions { params, width, height, fov_y_deg: fov, ..Default::default() };
            for path in sepao::experiments::shader_export::export(&options)?.write(&out)? {
                println!("wrote {}", path.display());
            }
            Ok(())
        }
        Command::Figures { scene, options, out, device } => {
            let scene = Scene::load(&scene)?;
            let device = device.open()?;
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
            let options = StillOptions { submit_ms, frame_index, ..scene };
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
                still: scene,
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
        Command::Ablation { scene, options, out, device } => {
            let scene = Scene::load(&scene)?;
            options.params(&scene).validate()?;
            let device = device.open()?;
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
        Command::Temporal { scene, options, out, from: None, quiet, device } => {
            use sepao::experiments::temporal;
            options.check()?;
            let scene = Scene::load(&scene)?;
            let device = device.open()?;
            if options.sources {
                let report = temporal::sources::run(&device, &scene, &options, &Bar::new(quiet))?;
                report.write(&out)?;
                print!("{}", report.markdown());
                return Ok(());
            }
            let report = temporal::run(&device, &scene, &options, &Bar::new(quiet))?;
            report.write(&out)?;
            print!("{}", report.markdown());
            Ok(())
        }
        Command::Table1(args) => {
            let scene = Scene::load(&args.scene)?;
            let options = &args.options;
            options.check(&scene)?;
            let device = args.device.open()?;
            let report = table1::run(&device, &scene, options, &Bar::new(args.quiet)).context("table1")?;
            match &args.out {
                Some(dir) => drop(report.write(dir)?),
                None if options.plot => drop(report.write_plot(Path::new("."))?),
                None => {}
            }
            print!("{}", report.markdown);
            Ok(())
        }
    }
}
