//! Shared by the Vulkan integration tests: a validated device, the GPU/CPU comparison, and
//! the check that the validation layer said nothing — while running and at teardown.
#![allow(dead_code)]

use sepao::cpu::{run_plan, GBuffer};
use sepao::gpu::Frame;
use sepao::ao::plan::Plan;
use sepao::scene::Scene;
use sepao::vk::{Device, InstanceOptions, ValidationLog};
use sepao::{AoParams, Technique};
use std::sync::Arc;

/// A device with the Khronos validation layer and synchronisation validation on. Tests must
/// end with [`finish`], which drops the device and fails on any message.
pub fn validated_device() -> (Arc<Device>, ValidationLog) {
    let options = InstanceOptions { validation: true, sync_validation: true, print_messages: true };
    let device = sepao::open_device(&options, None).expect("a Vulkan device with the validation layer (see README)");
    let log = device.validation_log();
    (device, log)
}

/// Drops what the test held (device last) and asserts that validation reported nothing,
/// including objects still alive at vkDestroyDevice.
pub fn finish(device: Arc<Device>, log: ValidationLog) {
    assert_eq!(Arc::strong_count(&device), 1, "something still holds the device");
    drop(device);
    let messages = log.messages();
    assert!(messages.is_empty(), "validation layer reported {} message(s):\n{}", messages.len(), messages.join("\n"));
}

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
/// arithmetic on both sides) and 1.06e-5 for GTAO (one pixel of `single-axis-2k` through the
/// depth MIP; 3.5e-6 without the MIP), presumably because its OCC is the difference of two
/// nearly equal integrals. The bounds leave a margin of about four and three.
pub fn pixel_tolerance(technique: Technique) -> f32 {
    match technique {
        Technique::Gtao => 3e-5,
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
    let label = format!("{} {} k={} {} layout at {}×{}", params.technique, params.variant, params.size, params.layout, frame.width, frame.height);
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
