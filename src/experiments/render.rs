//! One frame of the effects a scene calls for, as `sepao render` makes it: the scene file's
//! settings with the command line's overrides, checked before any device opens; the frame run
//! in bands of rows (`Frame::run_tiled`); and a report that writes the images and
//! `report.json`.

use crate::ao::is_covered;
use crate::ao::plan::Plan;
use crate::ao::overrides::{check_power, AoOverrides};
use crate::ao::technique::{AoParams, Preset, Technique, Variant};
use crate::error::{Error, Result};
use crate::output;
use crate::progress::Progress;
use crate::gpu::{Frame, FrameOutputs, PassTiming};
use crate::ao::PassId;
use crate::experiments::report::Report;
use crate::scene::framing::FramingKind;
use crate::scene::{Camera, Effect, Scene};
use crate::vk::{Device, DeviceInfo};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

/// What `sepao render` and `sepao view` are asked for: every `None` falls back to the scene
/// file's setting, then to the default. Its doc comments are the commands' `--help`.
#[derive(Clone, Debug, clap::Args)]
pub struct StillOptions {
    /// A built-in scene (see `sepao scenes`), an OBJ file, a glTF 2.0 file (.gltf, .glb) or a scene file (.toml).
    #[arg(long, default_value = "default")]
    pub scene: String,
    /// Default: the scene file's resolution, else 1024.
    #[arg(long)]
    pub width: Option<u32>,
    /// Default: the scene file's resolution, else 768.
    #[arg(long)]
    pub height: Option<u32>,
    /// The AO parameters, over the scene file's `[ao]`.
    #[command(flatten)]
    pub ao: AoOverrides,
    /// The effects, comma-separated: ao, blur, shading, direct, shadows, bent (default: the
    /// scene file's, else ao,blur). `bent` computes the bent normal beside the AO (gtao, vb) and
    /// writes bent.png and bent.exr; with shading, the ambient light is the sky's gradient
    /// looked up along it.
    #[arg(long, value_delimiter = ',')]
    pub effects: Option<Vec<Effect>>,
    /// With shading: the AO through the multi-bounce fit with the albedo ([JWPJ16]), the light
    /// the occluders bounce back (default: off).
    #[arg(long)]
    pub multibounce: bool,
    /// Leave the blur out of the default effects.
    #[arg(long)]
    pub no_blur: bool,
    /// Which of a scene file's or glTF file's cameras to render from (1 = the first).
    #[arg(long, default_value_t = 1)]
    pub camera: usize,
    /// Put the camera here instead (x,y,z in scene units). A model that names no camera (an
    /// OBJ, a glTF file without one) is first seen from inside when its geometry closes around
    /// its middle (a room, an atrium) and from outside when it is an object (report.json's
    /// `framing` says which); --eye and --target choose another view.
    #[arg(long, value_delimiter = ',', num_args = 1)]
    pub eye: Option<Vec<f32>>,
    /// Look at this point (x,y,z).
    #[arg(long, value_delimiter = ',', num_args = 1)]
    pub target: Option<Vec<f32>>,
    /// Vertical field of view, degrees.
    #[arg(long)]
    pub fov: Option<f32>,
    /// The longest one submission should run, in ms (the AO passes run in bands of rows sized
    /// to it): `render`'s `--submit-ms`.
    #[arg(skip = DEFAULT_SUBMIT_MS)]
    pub submit_ms: f64,
    /// Frame `n` of the per-frame rotation of the interleaved frames (0: a single frame's):
    /// `render`'s `--frame-index`.
    #[arg(skip)]
    pub frame_index: u32,
}

/// The longest a submission should run, in ms, unless `render --submit-ms` says otherwise: well
/// under the couple of seconds after which a desktop GPU's watchdog resets the device.
pub const DEFAULT_SUBMIT_MS: f64 = 500.0;

/// A frame ready to render: the scene with its camera, and every setting resolved and checked.
pub struct Still {
    scene: Scene,
    width: u32,
    height: u32,
    effects: Vec<Effect>,
    params: AoParams,
    preset: Option<Preset>,
    submit: Duration,
    multibounce: bool,
}

impl Still {
    /// Loads the scene and resolves the settings: every mistake is an error here, before a
    /// device is opened.
    pub fn new(options: &StillOptions) -> Result<Still> {
        let invalid = |message: String| Error::InvalidParameter(message);
        let mut scene = Scene::load(&options.scene)?;
        if options.camera != 1 {
            let count = 1 + scene.extra_cameras.len();
            let camera = options.camera;
            scene.camera = scene.extra_cameras.get(camera.wrapping_sub(2)).copied().ok_or_else(|| invalid(format!("--camera {camera}: the scene has {count} camera(s), numbered from 1")))?;
        }
        let point = |what: &str, v: &Option<Vec<f32>>| -> Result<Option<[f32; 3]>> {
            match v {
                None => Ok(None),
                Some(v) if v.len() == 3 && v.iter().all(|c| c.is_finite()) => Ok(Some([v[0], v[1], v[2]])),
                Some(v) => Err(invalid(format!("--{what} {v:?}: give three finite numbers, x,y,z"))),
            }
        };
        if let Some(e) = point("eye", &options.eye)? {
            scene.camera.eye = e;
        }
        if let Some(t) = point("target", &options.target)? {
            scene.camera.target = t;
        }
        if let Some(f) = options.fov {
            if !(f.is_finite() && f > 0.0 && f < 180.0) {
                return Err(invalid(format!("--fov {f}: the field of view must be between 0 and 180 degrees")));
            }
            scene.camera.fov_y_deg = f;
        }
        if scene.camera.eye == scene.camera.target {
            return Err(invalid("--eye and --target are the same point".into()));
        }
        if options.eye.is_some() || options.target.is_some() || options.fov.is_some() {
            // Planes a scene file gave belong to its own eye: a moved camera gets its own.
            scene.camera.fit_clip_planes(scene.mesh.bounds());
            scene.framing = None;
        }
        let settings = &scene.settings;
        let width = options.width.or(settings.resolution.map(|r| r.0)).unwrap_or(1024);
        let height = options.height.or(settings.resolution.map(|r| r.1)).unwrap_or(768);
        let effects = options.effects.clone().or_else(|| settings.effects.clone()).unwrap_or_else(|| {
            if options.no_blur { vec![Effect::Ao] } else { vec![Effect::Ao, Effect::Blur] }
        });
        // The command line's parameters over the scene file's, over the defaults.
        let ao = options.ao.over(&settings.ao);
        let params = AoParams { blur: effects.contains(&Effect::Blur), bent_normals: effects.contains(&Effect::Bent), frame_index: options.frame_index, ..ao.resolve(scene.suggested_radius) };
        crate::ao::temporal::check_frame_index(options.frame_index)?;
        if effects.contains(&Effect::Ao) {
            params.validate()?;
            ao.check_applicable(&params)?;
        }
        if let Some(p) = options.ao.power {
            check_power(p).map_err(|e| invalid(format!("--power {e}")))?;
        }
        scene.settings.ao = ao;
        let ms = options.submit_ms;
        if !(ms.is_finite() && ms > 0.0) {
            return Err(invalid(format!("--submit-ms {ms}: must be a positive number of milliseconds")));
        }
        let multibounce = options.multibounce;
        if multibounce && !effects.contains(&Effect::Shading) {
            return Err(invalid("--multibounce: it changes the final shading, and the effects have no shading (add shading to --effects)".into()));
        }
        Ok(Still { scene, width, height, effects, params, preset: ao.choice.preset, submit: Duration::from_secs_f64(ms / 1e3), multibounce })
    }

    /// The scene, with the camera the options chose.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The resolution (width, height).
    pub fn resolution(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    pub fn effects(&self) -> &[Effect] {
        &self.effects
    }

    /// The shading's AO through the multi-bounce fit (`--multibounce`).
    pub fn multibounce(&self) -> bool {
        self.multibounce
    }

    /// The AO parameters (its size the preset's, when a preset was given).
    pub fn params(&self) -> AoParams {
        self.params
    }

    pub fn preset(&self) -> Option<Preset> {
        self.preset
    }

    /// Renders the frame on `device`, reporting the AO passes' bands to `progress` (one stage a
    /// pass, its rows of workgroups the steps).
    pub fn render(&self, device: &Arc<Device>, progress: &dyn Progress) -> Result<StillReport> {
        let (width, height) = (self.width, self.height);
        let mut frame = Frame::new(device, &self.scene, width, height, &self.effects, &self.params)?;
        frame.set_multibounce(self.multibounce);
        let mut current: Option<(PassId, u32)> = None;
        let timings = frame.run_tiled(self.submit, &mut |pass, done, rows| {
            let before = match current {
                Some((p, d)) if p == pass => d,
                _ => {
                    progress.stage(pass.name(), rows as u64);
                    0
                }
            };
            progress.advance((done - before) as u64);
            current = Some((pass, done));
        })?;
        progress.finish();
        let outputs = frame.outputs()?;
        let ao_power = self.scene.settings.ao_power();
        let stat = |f: fn(&[f32]) -> f32| outputs.ao.as_deref().map(f);
        let ao_params = frame.ao_params();
        let texels = &outputs.gbuffer.texels;
        let coverage = texels.iter().filter(|t| is_covered(t)).count() as f64 / texels.len().max(1) as f64;
        let ao_min = stat(|a| a.iter().copied().fold(f32::INFINITY, f32::min));
        let warnings = blank_render_warnings(coverage, ao_min, &self.scene, ao_params.map(|p| p.radius));
        for warning in &warnings {
            eprintln!("warning: {warning}");
        }
        let summary = StillSummary {
            device: device.info.clone(),
            scene: self.scene.name.clone(),
            width,
            height,
            triangles: self.scene.mesh.triangle_count(),
            camera: self.scene.camera,
            framing: self.scene.framing,
            coverage,
            effects: self.effects.iter().map(|e| e.to_string()).collect(),
            technique: ao_params.map(|p| p.technique),
            variant: ao_params.map(|p| p.variant),
            params: ao_params,
            preset: self.preset,
            samples_per_pixel: ao_params.map(|p| Plan::ao_taps_per_output_pixel(&p)),
            ao_power,
            multibounce: self.multibounce,
            passes: timings.passes,
            image_memory_bytes: frame.image_memory_bytes(),
            ao_min,
            ao_mean: stat(|a| a.iter().sum::<f32>() / a.len() as f32),
            ao_max: stat(|a| a.iter().copied().fold(f32::NEG_INFINITY, f32::max)),
            warnings,
        };
        Ok(StillReport { summary, outputs })
    }
}

/// `report.json`: what was rendered, how, and what each pass took.
#[derive(Clone, Debug, Serialize)]
pub struct StillSummary {
    pub device: DeviceInfo,
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub triangles: usize,
    pub camera: Camera,
    /// The side the framing chose, when the camera is the framing's (no camera given).
    pub framing: Option<FramingKind>,
    /// The fraction of the pixels that show geometry.
    pub coverage: f64,
    pub effects: Vec<String>,
    /// The AO technique and variant, when the frame ran AO.
    pub technique: Option<Technique>,
    pub variant: Option<Variant>,
    pub params: Option<AoParams>,
    /// The preset the size came from, if one was given, and the AO's taps per pixel.
    pub preset: Option<Preset>,
    pub samples_per_pixel: Option<u64>,
    /// The power ao.png and the shading raise the AO to (the stats below are of the raw AO).
    pub ao_power: f32,
    /// The shading's AO went through the multi-bounce fit.
    pub multibounce: bool,
    /// Each pass's GPU time in this one frame (a single frame, not a benchmark).
    pub passes: Vec<PassTiming>,
    /// Device memory of the frame's images.
    pub image_memory_bytes: u64,
    pub ao_min: Option<f32>,
    pub ao_mean: Option<f32>,
    pub ao_max: Option<f32>,
    /// What [`blank_render_warnings`] found (also printed to stderr).
    pub warnings: Vec<String>,
}

/// Below this fraction of its pixels showing geometry a frame counts as blank.
pub const BLANK_COVERAGE: f64 = 0.01;
/// AO above this at every pixel reads as white: no pixel is one 8-bit grey level below 1.
pub const BLANK_AO: f32 = 1.0 - 1.0 / 255.0;

/// The warnings for a frame that shows nothing: under [`BLANK_COVERAGE`] of the pixels covered,
/// or (with AO) no pixel darker than [`BLANK_AO`]. Each names the likely causes and the flags
/// or scene-file keys that fix them. A warning, not an error: an open plane or a lone convex
/// object reads AO 1 rightly.
pub fn blank_render_warnings(coverage: f64, ao_min: Option<f32>, scene: &Scene, radius: Option<f32>) -> Vec<String> {
    let (lo, hi) = scene.mesh.bounds();
    let camera = &scene.camera;
    let bounds = format!("the scene's bounds run from {} to {}", fmt_point(lo), fmt_point(hi));
    let place = format!("place it with --eye x,y,z --target x,y,z [--fov DEG] ({bounds}; the camera is at {} looking at {})", fmt_point(camera.eye.into()), fmt_point(camera.target.into()));
    let planes = format!(
        "the near plane lies beyond the geometry, or the far plane before it (near {}, far {}): in a scene file leave the [[camera]]'s near and far out, and they are derived from the eye and the bounds",
        camera.near, camera.far
    );
    let mut warnings = Vec::new();
    if coverage < BLANK_COVERAGE {
        warnings.push(format!(
            "only {:.2} % of the pixels show geometry. Likely causes:\n  - the camera is outside a closed model or looks away from it: {place};\n  - {planes};\n  - the model's scale does not suit the camera: give the scene file's [[mesh]] a scale, or move the eye (--eye) to the model.",
            coverage * 100.0
        ));
    } else if ao_min.is_some_and(|a| a > BLANK_AO) {
        let scale = match radius {
            Some(r) => format!("the radius R = {r} does not suit the model's scale (diagonal {}): set --radius, or the scene file's [ao] radius", (hi - lo).length()),
            None => "the AO radius does not suit the model's scale: set --radius".to_string(),
        };
        warnings.push(format!(
            "the AO is 1 at every pixel (none below {BLANK_AO:.4}). Likely causes:\n  - the camera sees only the outside of a closed model: {place};\n  - {planes};\n  - {scale}."
        ));
    }
    warnings
}

fn fmt_point(p: glam::Vec3) -> String {
    format!("{},{},{}", p.x, p.y, p.z)
}

/// A rendered frame: its summary and its images.
pub struct StillReport {
    pub summary: StillSummary,
    pub outputs: FrameOutputs,
}

impl Report for StillReport {
    /// ao.png (16-bit grey, raised to the display power) and ao.exr (the raw AO) with AO,
    /// bent.png (normals.png's encoding) and bent.exr with the bent normal, final.png with
    /// shading, normals.png, depth.png and report.json.
    fn write(&self, dir: &Path) -> Result<Vec<PathBuf>> {
        output::create_dir(dir)?;
        let (w, h) = (self.summary.width, self.summary.height);
        let mut files = Vec::new();
        if let Some(ao) = &self.outputs.ao {
            files.push(dir.join("ao.png"));
            output::write_ao_png(&dir.join("ao.png"), ao, w, h, self.summary.ao_power)?;
            files.push(dir.join("ao.exr"));
            output::write_ao_exr(&dir.join("ao.exr"), ao, w, h)?;
        }
        if let Some(bent) = &self.outputs.bent {
            files.push(dir.join("bent.png"));
            output::write_bent_png(&dir.join("bent.png"), bent, w, h)?;
            files.push(dir.join("bent.exr"));
            output::write_bent_exr(&dir.join("bent.exr"), bent, w, h)?;
        }
        if let Some(rgba) = &self.outputs.final_rgba {
            files.push(dir.join("final.png"));
            output::write_rgba_png(&dir.join("final.png"), rgba, w, h)?;
        }
        for (name, write) in [("normals.png", output::write_normals_png as fn(&Path, &_) -> Result<()>), ("depth.png", output::write_depth_png)] {
            files.push(dir.join(name));
            write(&dir.join(name), &self.outputs.gbuffer)?;
        }
        files.push(dir.join("report.json"));
        output::write_json(&dir.join("report.json"), &self.summary)?;
        Ok(files)
    }
}
