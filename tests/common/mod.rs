//! Shared by the Vulkan integration tests: a validated device, the GPU/CPU comparison, and
//! the check that the validation layer said nothing — while running and at teardown.
#![allow(dead_code)]

use sepao::cpu::{run_plan, tap_step, GBuffer};
use sepao::gpu::Frame;
use sepao::ao::plan::Plan;
pub use sepao::ao::is_covered;
use sepao::scene::Scene;
use sepao::vk::{Device, InstanceOptions, ValidationLog};
use sepao::{AoParams, TapDepth, Technique};
use std::sync::Arc;

/// The test's GPU: a device with the Khronos validation layer and synchronisation validation
/// on, the one `SEPAO_TEST_DEVICE` names (an index or part of a name, as `--device` takes), else
/// the library's default choice (a GPU, else lavapipe). It derefs to the device. When it drops
/// (after everything the test declared later, which Rust drops first) it checks that nothing
/// else holds the device, destroys it, and fails on any validation message, including objects
/// still alive at vkDestroyDevice. A test that is already failing skips the checks.
pub struct Gpu {
    device: Option<Arc<Device>>,
    pub log: ValidationLog,
}

impl Gpu {
    pub fn new() -> Gpu {
        let options = InstanceOptions { validation: true, sync_validation: true, print_messages: true, ..Default::default() };
        let wanted = std::env::var("SEPAO_TEST_DEVICE").ok();
        let device = sepao::open_device(&options, wanted.as_deref()).expect("a Vulkan device with the validation layer (see README)");
        eprintln!("device: {}", device.info.name);
        let log = device.validation_log();
        Gpu { device: Some(device), log }
    }
}

impl std::ops::Deref for Gpu {
    type Target = Arc<Device>;
    fn deref(&self) -> &Arc<Device> {
        self.device.as_ref().expect("the device lives as long as the fixture")
    }
}

impl Drop for Gpu {
    fn drop(&mut self) {
        let Some(device) = self.device.take() else { return };
        if std::thread::panicking() {
            return;
        }
        assert_eq!(Arc::strong_count(&device), 1, "something still holds the device");
        drop(device);
        let messages = self.log.messages();
        assert!(messages.is_empty(), "validation layer reported {} message(s):\n{}", messages.len(), messages.join("\n"));
    }
}

/// A folder of the test's own under the system's temporary folder, removed when it drops, also
/// when the test fails.
pub struct Scratch(pub std::path::PathBuf);

impl Scratch {
    /// `sepao-NAME-PID`, empty.
    pub fn new(name: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("sepao-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create a scratch folder");
        Scratch(dir)
    }

    /// The folder as a command-line argument.
    pub fn arg(&self) -> &str {
        self.0.to_str().expect("a UTF-8 temporary folder")
    }
}

impl std::ops::Deref for Scratch {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        &self.0
    }
}

impl AsRef<std::path::Path> for Scratch {
    fn as_ref(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Every technique with every variant that applies to it.
pub fn configs() -> impl Iterator<Item = (Technique, sepao::Variant)> {
    Technique::ALL.into_iter().flat_map(|t| sepao::Variant::all_for(t).map(move |v| (t, v)))
}

/// The two tap sources every GPU = CPU suite runs over: the G-buffer's texels (16 bytes a
/// tap, `fetch_level`'s path) and the compact r32f depth chain, the default (`fetch_tap`'s
/// other path and the `tap_depth` pass). r16f, whose AO differs by design, has its own test
/// (tests/perf_forms.rs).
pub const TAP_SOURCES: [TapDepth; 2] = [TapDepth::Gbuffer, TapDepth::R32f];

/// Maximum absolute per-pixel difference, and where.
pub fn max_abs_diff(a: &[f32], b: &[f32], width: u32) -> (f32, (u32, u32)) {
    assert_eq!(a.len(), b.len());
    let mut worst = (0.0f32, (0, 0));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let d = (x - y).abs();
        if !(d <= worst.0) {
            worst = (if d.is_nan() { f32::INFINITY } else { d }, (i as u32 % width, i as u32 / width));
        }
    }
    worst
}

pub fn assert_all_finite(what: &str, values: &[f32]) {
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        panic!("{what}: value {i} is {}", values[i]);
    }
}

/// Renders `params` on the GPU and runs the same plan on the CPU over the GPU's own G-buffer.
/// Returns (gpu raw, cpu raw, gpu final, cpu final, gbuffer).
pub struct Compared {
    pub gpu_raw: Vec<f32>,
    pub cpu_raw: Vec<f32>,
    pub gpu: Vec<f32>,
    pub cpu: Vec<f32>,
    pub gbuffer: GBuffer,
}

pub fn compare(frame: &mut Frame, params: &AoParams) -> Compared {
    frame.record_ao(params).expect("record");
    frame.run().expect("run");
    let gbuffer = frame.read_gbuffer().expect("read gbuffer");
    let gpu_raw = frame.read_ao_raw().expect("read ao raw");
    let gpu = frame.read_ao().expect("read ao");
    let plan = Plan::new(params, frame.intrinsics, frame.width, frame.height);
    let reference = run_plan(&gbuffer, &plan);
    Compared { gpu_raw, cpu_raw: reference.ao_raw.clone(), gpu, cpu: reference.ao().to_vec(), gbuffer }
}

/// Per-pixel bound of |GPU − CPU|, by technique. The largest differences measured over the
/// suite's comparisons on lavapipe (docs/results/lavapipe/test_log/) are 2.4e-7 for Crytek, VO
/// and HBAO (float rounding in a different order of operations: the tap positions are integer
/// arithmetic on both sides), 1.21e-5 for GTAO (one pixel of `single-axis-2k` through the
/// depth MIP; 5.4e-6 without the MIP; and one pixel of 196,608 at 2.69e-5 at half resolution
/// with the checker downsample through the MIP, tests/half_resolution.rs, the next under 1e-5),
/// presumably because its OCC is the difference of two nearly equal integrals, and 9.5e-7 for
/// VB, whose OCC is a count of sectors times â_open (no such difference). The bounds leave a
/// margin of about four and two (1.1 over that one pixel); VB keeps GTAO's. On a
/// driver whose float differs from the CPU's, a sector's end can round the other way: that is
/// one sector of one slice, within [`STEP_FLIP_MAX`], and counted in [`STEP_FLIP_BUDGET`] (none
/// on lavapipe).
pub fn pixel_tolerance(technique: Technique) -> f32 {
    match technique {
        Technique::Gtao | Technique::Vb => 3e-5,
        _ => 1e-6,
    }
}
/// Pixels allowed beyond [`pixel_tolerance`]: on a driver whose division is not exact (Vulkan
/// allows 2.5 ULP) a tap step can round across a quarter-pixel boundary and move that pixel's
/// taps by one pixel (docs/shaders.md). None were seen on lavapipe; at most 0.1 % of the
/// pixels, each within [`STEP_FLIP_MAX`].
pub const STEP_FLIP_BUDGET: f64 = 1e-3;
pub const STEP_FLIP_MAX: f32 = 0.05;

/// Asserts GPU = CPU, for the unblurred and the final image: every pixel within
/// [`pixel_tolerance`] but for the step-flip budget.
pub fn assert_matches_reference(frame: &mut Frame, params: &AoParams) -> Compared {
    let c = compare(frame, params);
    assert_all_finite("gpu ao", &c.gpu);
    assert_all_finite("cpu ao", &c.cpu);
    let w = frame.width;
    let label = format!(
        "{} {} k={} {} layout, {} taps{} at {}×{}",
        params.technique,
        params.variant,
        params.size,
        params.layout,
        params.tap_depth,
        if params.depth_mip { " + MIP" } else { "" },
        frame.width,
        frame.height
    );
    let tolerance = pixel_tolerance(params.technique);
    for (what, gpu, cpu) in [("unblurred", &c.gpu_raw, &c.cpu_raw), ("final", &c.gpu, &c.cpu)] {
        let (worst, at) = max_abs_diff(gpu, cpu, w);
        let flips = gpu.iter().zip(cpu.iter()).filter(|(a, b)| (*a - *b).abs() > tolerance).count();
        eprintln!("{label}: GPU - CPU max {worst:.2e} {what}, {flips} pixel(s) beyond {tolerance:e}");
        assert!(
            flips as f64 <= STEP_FLIP_BUDGET * gpu.len() as f64 && worst <= STEP_FLIP_MAX,
            "{label}: {what} GPU and CPU differ by up to {worst} (at {at:?}); {flips} pixel(s) beyond {tolerance:e}"
        );
    }
    c
}

pub fn default_scene() -> Scene {
    Scene::load("default").expect("default scene")
}

/// The `sepao` binary with `args`, on the device `SEPAO_TEST_DEVICE` names (passed on as the
/// binary's `SEPAO_DEVICE`), its output collected.
pub fn sepao(args: &[&str]) -> std::process::Output {
    sepao_command().args(args).output().expect("run the sepao binary")
}

/// Each command line (arguments, a text its message must hold) exits non-zero with that text on
/// standard error, and without a panic.
pub fn assert_clear_errors(cases: &[(&[&str], &str)]) {
    for &(args, expected) in cases {
        let out = sepao(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(stderr.contains(expected), "{args:?}: expected {expected:?} in:\n{stderr}");
        assert!(!stderr.contains("panicked"), "{args:?} panicked:\n{stderr}");
    }
}

/// The `sepao` binary as a `Command`, on the device `SEPAO_TEST_DEVICE` names.
pub fn sepao_command() -> std::process::Command {
    let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_sepao"));
    if let Ok(device) = std::env::var("SEPAO_TEST_DEVICE") {
        command.env("SEPAO_DEVICE", device);
    }
    command
}

/// The covered pixels whose farthest tap reads level `level` or above: h·s ≥ 2^(level + 3) px.
pub fn pixels_reaching_level(c: &Compared, params: &AoParams, frame: &Frame, level: u32) -> usize {
    let plan = Plan::new(params, frame.intrinsics, frame.width, frame.height);
    // an estimator's pass, not a prefilter
    let pass = plan.passes.iter().find(|p| p.kernel().has_floor_twin()).expect("an AO pass");
    let (push, h) = (pass.push, pass.spec.half_taps as i64);
    let quarter_px = 4i64 << (level + 3);
    c.gbuffer.texels.iter().filter(|t| is_covered(t) && h * tap_step(&push, t[3]) as i64 >= quarter_px).count()
}

/// Writes `mesh` as an OBJ as a user's export might come: positions and faces only (no
/// normals), and a material library that does not exist.
pub fn write_obj(path: &std::path::Path, mesh: &sepao::scene::Mesh) {
    use std::io::Write;
    let mut out = std::io::BufWriter::new(std::fs::File::create(path).expect("create the OBJ"));
    writeln!(out, "mtllib missing.mtl\nusemtl stone").unwrap();
    for p in &mesh.positions {
        writeln!(out, "v {} {} {}", p.x, p.y, p.z).unwrap();
    }
    for t in mesh.indices.chunks_exact(3) {
        writeln!(out, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1).unwrap();
    }
    out.flush().unwrap();
}
