//! `sepao`: render AO images, list devices, and run the Table 1 benchmark.

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};
use sepao::bench::{self, Table1Options};
use sepao::output;
use sepao::scene::Scene;
use sepao::vk::{self, InstanceOptions};
use sepao::{AoParams, Technique, Variant};
use serde::Serialize;
use std::path::PathBuf;

#[derive(Parser)]
#[command(name = "sepao", version, about = "Separable Approximation of Ambient Occlusion (Huang et al., EG 2011) on Vulkan")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Args, Clone)]
struct DeviceArgs {
    /// Vulkan device: an index or part of a name (see `sepao info`); default: a GPU, else lavapipe.
    #[arg(long)]
    device: Option<String>,
    /// Enable the Khronos validation layer and print its messages.
    #[arg(long)]
    validation: bool,
}

impl DeviceArgs {
    fn open(&self) -> sepao::Result<std::sync::Arc<vk::Device>> {
        let options = InstanceOptions { validation: self.validation, sync_validation: false, print_messages: true };
        sepao::open_device(&options, self.device.as_deref())
    }
}

#[derive(Subcommand)]
enum Command {
    /// Render one AO image and write ao.png, ao.exr, normals.png, depth.png and report.json.
    Render {
        /// A built-in scene (default, plane, plane-<degrees>) or an OBJ file.
        #[arg(long, default_value = "default")]
        scene: String,
        #[arg(long, default_value_t = 1024)]
        width: u32,
        #[arg(long, default_value_t = 768)]
        height: u32,
        /// crytek, vo or hbao.
        #[arg(long, default_value = "crytek")]
        technique: Technique,
        /// full, separable, separable-global, separable-naive, single-axis or single-axis-2k.
        #[arg(long, default_value = "separable")]
        variant: Variant,
        /// Kernel size k: odd, 3 … 63.
        #[arg(long, default_value_t = 11)]
        size: u32,
        /// AO radius in scene units (default: the scene's suggestion).
        #[arg(long)]
        radius: Option<f32>,
        /// Interleaved pattern side m (1, 2, 4 or 8).
        #[arg(long, default_value_t = 4)]
        pattern: u32,
        /// Skip the geometry-aware blur.
        #[arg(long)]
        no_blur: bool,
        #[arg(long, default_value = "out")]
        out: PathBuf,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// List the Vulkan devices.
    Info {
        #[arg(long)]
        validation: bool,
    },
    /// The paper's Table 1: full against separable, per technique and size, from GPU timestamps.
    Table1(Table1Options),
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

#[derive(Serialize)]
struct RenderReport<'a> {
    device: &'a vk::DeviceInfo,
    scene: &'a str,
    width: u32,
    height: u32,
    triangles: usize,
    camera: sepao::scene::Camera,
    technique: Technique,
    variant: Variant,
    params: AoParams,
    passes: &'a [sepao::render::PassTiming],
    ao_memory_bytes: u64,
    ao_min: f32,
    ao_mean: f32,
    ao_max: f32,
}

fn main() {
    let cli = Cli::parse();
    if let Err(e) = run(cli) {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Info { validation } => {
            let instance = vk::Instance::new(&InstanceOptions { validation, sync_validation: false, print_messages: true })?;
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
        Command::Render { scene, width, height, technique, variant, size, radius, pattern, no_blur, out, device } => {
            let scene = Scene::load(&scene)?;
            let params = AoParams {
                technique,
                variant,
                size,
                radius: radius.unwrap_or(scene.suggested_radius),
                pattern,
                blur: !no_blur,
                ..AoParams::default()
            };
            params.validate()?;
            let device = device.open()?;
            let (renderer, timings) = sepao::render_once(&device, &scene, width, height, &params)?;
            let gbuffer = renderer.read_gbuffer()?;
            let ao = renderer.read_ao()?;
            output::check_finite("ao", &ao, width)?;
            output::create_dir(&out)?;
            output::write_ao_png(&out.join("ao.png"), &ao, width, height)?;
            output::write_ao_exr(&out.join("ao.exr"), &ao, width, height)?;
            output::write_normals_png(&out.join("normals.png"), &gbuffer)?;
            output::write_depth_png(&out.join("depth.png"), &gbuffer)?;
            let report = RenderReport {
                device: &device.info,
                scene: &scene.name,
                width,
                height,
                triangles: renderer.triangle_count,
                camera: scene.camera,
                technique,
                variant,
                params,
                passes: &timings.passes,
                ao_memory_bytes: renderer.ao_memory_bytes(&params),
                ao_min: ao.iter().copied().fold(f32::INFINITY, f32::min),
                ao_mean: ao.iter().sum::<f32>() / ao.len() as f32,
                ao_max: ao.iter().copied().fold(f32::NEG_INFINITY, f32::max),
            };
            output::write_json(&out.join("report.json"), &report)?;
            drop(renderer);
            for p in &timings.passes {
                println!("{:>16}: {}", p.name, p.gpu_ms.map(|m| format!("{m:.3} ms")).unwrap_or("n/a".into()));
            }
            println!("wrote {}/{{ao.png, ao.exr, normals.png, depth.png, report.json}}", out.display());
            Ok(())
        }
        Command::Ablation { scene, width, height, size, radius, pattern, no_blur, out, device } => {
            let scene = Scene::load(&scene)?;
            let base = AoParams { size, radius: radius.unwrap_or(scene.suggested_radius), pattern, blur: !no_blur, ..AoParams::default() };
            base.validate()?;
            let device = device.open()?;
            let (rows, md) = sepao::ablation::run(&device, &scene, width, height, &base, out.as_deref())?;
            if let Some(dir) = &out {
                std::fs::write(dir.join("ablation.md"), &md).with_context(|| format!("{}", dir.display()))?;
                output::write_json(&dir.join("ablation.json"), &rows)?;
            }
            print!("{md}");
            Ok(())
        }
        Command::Table1(options) => {
            let report = bench::table1(&options).context("table1")?;
            print!("{}", report.markdown);
            Ok(())
        }
    }
}
