//! Accumulation over frames (#21): the reprojection (a still camera maps every pixel onto
//! itself, a sideways step moves the history by its projection, an object moved aside rejects
//! the history where it stood), GPU = CPU for the accumulation pass still and moving, N frames
//! of a still camera are the mean of the N single frames, the history's memory is the plan's,
//! and bad input is a clear error.

mod common;

use common::*;
use glam::{IVec2, Vec3};
use sepao::ao::plan::Plan;
use sepao::ao::temporal::{Accumulator, BlurOrder, HistoryBlend, HistoryClip, HistoryFilter, Rejection, ReprojectionBlock, Temporal, FRAME_SEQUENCE_PERIOD};
use sepao::cpu::temporal::{reproject, reprojected_history, History};
use sepao::cpu::{run_plan_accumulating, GBuffer, KernelContext};
use sepao::experiments::temporal::CameraPath;
use sepao::gpu::Frame;
use sepao::scene::{self, Camera, Scene};
use sepao::{AoParams, Technique, Variant};

/// The surface at pixel p of a G-buffer, as the kernels reconstruct it.
fn surface(gbuffer: &GBuffer, p: IVec2) -> sepao::cpu::Surface {
    let frames = sepao::ao::pattern::FrameTable { pattern: 1, dir_count: 1, dirs: vec![[4096, 0]] };
    let push = sepao::ao::plan::AoPush {
        size: [gbuffer.width as i32, gbuffer.height as i32],
        principal: gbuffer.intrinsics.principal,
        inv_focal: 1.0 / gbuffer.intrinsics.focal,
        ..Default::default()
    };
    use sepao::ao::plan::{KernelSpec, Mode};
    let spec = KernelSpec { mode: Mode::Full, technique: Some(Technique::Crytek), floor: false, half_taps: 0, dir_count: 1, pattern: 1, mip_levels: 0, tap_depth: sepao::TapDepth::Gbuffer, deinterleave: false, bent: false };
    KernelContext { gbuffer, frames: &frames, spec, push, floor: false }.fetch_surface(p)
}

fn gbuffer_of(frame: &mut Frame) -> GBuffer {
    frame.run_gbuffer().unwrap();
    frame.read_gbuffer().unwrap()
}

fn covered_pixels(g: &GBuffer) -> impl Iterator<Item = IVec2> + '_ {
    (0..g.height as i32).flat_map(move |y| (0..g.width as i32).map(move |x| IVec2::new(x, y))).filter(|p| is_covered(&g.texels[(p.y * g.width as i32 + p.x) as usize]))
}

/// Every covered pixel of the default scene reprojects onto its own centre through a camera that
/// did not move: measured within 1.5e-5 px; bound 1e-3 px (the snap to a pixel centre is 1/1024).
#[test]
fn a_still_camera_reprojects_every_pixel_onto_itself() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 96, 72).unwrap();
    let g = gbuffer_of(&mut frame);
    let view = scene.camera.view();
    let block = ReprojectionBlock::new(view, Some((view, frame.intrinsics)), &Temporal::default(), scene.suggested_radius);
    let mut worst = 0.0f32;
    for p in covered_pixels(&g) {
        let (_, _, s) = reproject(&block, &surface(&g, p)).expect("in front of the camera");
        worst = worst.max((s - p.as_vec2()).abs().max_element());
    }
    eprintln!("still camera: farthest reprojection {worst:.2e} px from the pixel");
    assert!(worst <= 1e-3, "a pixel reprojects {worst} px away from itself");
}

/// The camera above the open plane steps sideways by 3 px's worth: pixel p shows what pixel
/// p + (3, 0) showed (measured within 1.9e-6 px; bound 1e-3), and on the GPU the history arrives
/// there: every pixel holds two frames but the three columns that came into view, which hold one.
#[test]
fn a_sideways_step_moves_the_history_by_its_projection() {
    let device = Gpu::new();
    let scene = scene::plane_scene(0.0);
    let (w, h) = (64u32, 48u32);
    let mut frame = Frame::ao_only(&device, &scene, w, h).unwrap();
    let depth = Vec3::from(scene.camera.eye).y;
    let step = 3.0 * depth / frame.intrinsics.focal;
    // plane_scene(0) looks down -y with +x to the right of the image
    let moved = Camera { eye: (Vec3::from(scene.camera.eye) + Vec3::X * step).into(), target: (Vec3::from(scene.camera.target) + Vec3::X * step).into(), ..scene.camera };
    let g0 = gbuffer_of(&mut frame);
    frame.set_camera(moved).unwrap();
    let g1 = gbuffer_of(&mut frame);
    assert!(covered_pixels(&g1).count() == (w * h) as usize, "the plane fills the view");
    let block = ReprojectionBlock::new(moved.view(), Some((scene.camera.view(), frame.intrinsics)), &Temporal::default(), scene.suggested_radius);
    let mut worst = 0.0f32;
    for p in covered_pixels(&g1) {
        let (_, _, s) = reproject(&block, &surface(&g1, p)).unwrap();
        worst = worst.max((s - (p.as_vec2() + glam::Vec2::new(3.0, 0.0))).abs().max_element());
    }
    eprintln!("sideways step: farthest reprojection {worst:.2e} px from p + (3, 0)");
    assert!(worst <= 1e-3, "the history moved by {worst} px more or less than its projection");
    drop(g0);

    frame.set_camera(scene.camera).unwrap();
    frame.set_ao(&AoParams { technique: Technique::Vo, variant: Variant::SeparablePolar, size: 5, radius: scene.suggested_radius, temporal: Some(Temporal::default()), ..AoParams::default() }).unwrap();
    frame.record().unwrap();
    frame.run().unwrap();
    frame.set_camera(moved).unwrap();
    frame.record().unwrap();
    frame.run().unwrap();
    let history = frame.read_history().unwrap();
    for y in 0..h {
        for x in 0..w {
            let expected = if x + 3 >= w { 1.0 } else { 2.0 };
            assert_eq!(history[(y * w + x) as usize][1], expected, "pixel ({x}, {y}): frames in its history");
        }
    }
}

/// A box on a floor, then the same box moved aside, seen by the same camera: where the box stood
/// and the floor shows now, the history is rejected; where the floor shows in both, it is kept.
#[test]
fn an_object_moved_aside_rejects_the_history_where_it_was() {
    let device = Gpu::new();
    let scene_with_box = |x: Option<f32>| {
        let mut m = scene::grid(Vec3::new(-4.0, 0.0, 4.0), Vec3::X * 8.0, Vec3::NEG_Z * 8.0, 8, 8);
        if let Some(x) = x {
            m.append(&scene::cuboid(Vec3::new(x, 0.5, 0.0), Vec3::splat(0.5), 2));
        }
        let camera = Camera { eye: [0.0, 4.0, 5.0], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y_deg: 45.0, near: 0.1, far: 50.0 };
        Scene::new("box", m, camera, 0.5)
    };
    let (before, after, floor) = (scene_with_box(Some(-1.5)), scene_with_box(Some(1.5)), scene_with_box(None));
    let [g0, g1, bare] = [&before, &after, &floor].map(|s| gbuffer_of(&mut Frame::ao_only(&device, s, 96, 72).unwrap()));
    let view = before.camera.view();
    let block = ReprojectionBlock::new(view, Some((view, g0.intrinsics)), &Temporal::default(), before.suggested_radius);
    let history = History { values: vec![[0.5, 5.0]; g0.texels.len()], gbuffer: g0.clone() };
    let (mut rejected, mut kept) = (0, 0);
    for p in covered_pixels(&g1) {
        let i = (p.y * g1.width as i32 + p.x) as usize;
        let (was, is, floor) = (g0.texels[i], g1.texels[i], bare.texels[i]);
        let h = reprojected_history(&block, Some(&history), &surface(&g1, p), p, Temporal::default().accumulator());
        let h = glam::Vec2::new(h.value, h.count);
        if was != floor && is == floor {
            // the box stood here, the floor shows now
            assert_eq!(h.y, 0.0, "pixel {p:?}: the floor where the box was kept its history");
            rejected += 1;
        } else if was == is {
            assert_eq!(h.to_array(), [0.5, 5.0], "pixel {p:?}: an unchanged pixel lost its history");
            kept += 1;
        }
    }
    eprintln!("object moved aside: {rejected} pixels rejected where it was, {kept} unchanged pixels kept");
    assert!(rejected > 100 && kept > 1000, "{rejected} rejected, {kept} kept: the test sees too few of either");
}

/// The accumulation settings each GPU = CPU case runs with: the engine accumulator (the
/// default), the classic one, and between them each option in some case.
fn cases() -> Vec<AoParams> {
    let t = Temporal::default();
    let classic = t.choosing(Accumulator::CLASSIC);
    vec![
        AoParams { technique: Technique::Crytek, variant: Variant::SeparablePolar, temporal: Some(t), ..AoParams::default() },
        AoParams { technique: Technique::Crytek, variant: Variant::SeparablePolar, temporal: Some(classic), ..AoParams::default() },
        AoParams { technique: Technique::Vo, variant: Variant::SeparableNaive, temporal: Some(Temporal { filter: HistoryFilter::CatmullRom, rejection: Rejection::Footprint, ..classic }), ..AoParams::default() },
        AoParams { technique: Technique::Hbao, variant: Variant::Full, temporal: Some(Temporal { clip: HistoryClip::Variance, blend: HistoryBlend::Adaptive, moving_history: 3, gamma: 0.5, ..classic }), ..AoParams::default() },
        AoParams { technique: Technique::Hbao, variant: Variant::SeparableNaive, temporal: Some(Temporal { blur: BlurOrder::After, clip: HistoryClip::Minmax, ..t.choosing(Accumulator::CLASSIC) }), ..AoParams::default() },
        AoParams { technique: Technique::Vo, variant: Variant::Full, blur: false, temporal: Some(Temporal { history: 3, ..t }), ..AoParams::default() },
        AoParams { technique: Technique::Gtao, variant: Variant::Separable, temporal: Some(Temporal { clip: HistoryClip::Minmax, ..t }), ..AoParams::default() },
    ]
}

/// Three frames of a still camera, then three of an orbit (2° a frame, so that the table's legs
/// and the spheres uncover the floor): each frame's accumulated AO and history on the GPU equal
/// the CPU twin's from the same previous history, every pixel within the technique's tolerance
/// but for a budget of 0.1 % (a rejection test whose two sides round apart; none measured, and
/// the largest difference 6.6e-7).
#[test]
fn the_accumulation_equals_its_cpu_twin_still_and_moving() {
    let device = Gpu::new();
    let scene = default_scene();
    let (w, h) = (96, 72);
    let mut frame = Frame::ao_only(&device, &scene, w, h).unwrap();
    for params in cases() {
        let params = AoParams { size: 7, radius: scene.suggested_radius, ..params };
        frame.set_camera(scene.camera).unwrap();
        frame.set_ao(&params).unwrap();
        let mut previous: Option<History> = None;
        for n in 0..6u32 {
            let camera = if n < 3 { scene.camera } else { orbit(&scene, n - 2) };
            frame.set_camera(camera).unwrap();
            frame.set_frame_index(n).unwrap();
            frame.record().unwrap();
            let block = frame.reprojection().expect("an accumulating plan");
            frame.run().unwrap();
            let g = frame.read_gbuffer().unwrap();
            let (gpu, gpu_history) = (frame.read_ao().unwrap(), frame.read_history().unwrap());
            let plan = Plan::new(&frame.ao_params().unwrap(), frame.intrinsics, w, h);
            let cpu = run_plan_accumulating(&g, &plan, &block, previous.as_ref());
            let label = format!("{} {} {:?} frame {n}", params.technique, params.variant, params.temporal.unwrap());
            let tolerance = pixel_tolerance(params.technique);
            let counts_gpu: Vec<f32> = gpu_history.iter().map(|v| v[1]).collect();
            let counts_cpu: Vec<f32> = cpu.history.iter().map(|v| v[1]).collect();
            for (what, a, b, tol) in [("AO", &gpu, &cpu.ao().to_vec(), tolerance), ("frame count", &counts_gpu, &counts_cpu, 1e-4)] {
                let (worst, at) = max_abs_diff(a, b, w);
                let beyond = a.iter().zip(b.iter()).filter(|(x, y)| (*x - *y).abs() > tol).count();
                eprintln!("{label}: {what} GPU - CPU max {worst:.2e} at {at:?}, {beyond} pixel(s) beyond {tol:e}");
                assert!(beyond as f64 <= 1e-3 * a.len() as f64, "{label}: {what}: {beyond} pixels differ beyond {tol} (max {worst} at {at:?})");
            }
            if n >= 3 {
                // a rejected pixel starts again at c' = 1 (a count the clip cut stays above 1 unless
                // the box had no width)
                assert!(counts_gpu.iter().zip(&g.coverage_mask()).any(|(&c, &m)| m && c == 1.0), "{label}: the orbit rejected no history");
            }
            previous = Some(History { values: gpu_history, gbuffer: g });
        }
    }
}

fn orbit(scene: &Scene, step: u32) -> Camera {
    CameraPath::Orbit.camera(&scene.camera, step * 4, scene.mesh.bounds())
}

/// N frames of a still camera, the frame index counting up, accumulate to the mean of the N
/// frames rendered alone (each at its index): max difference measured 1.2e-7 (blur before) and
/// 2.4e-7 (after, against the mean of the blurred frames: the blur is linear, with weights that
/// depend on the G-buffer only, so with a still camera the two orders agree); bound 1e-5.
#[test]
fn n_frames_of_a_still_camera_are_the_mean_of_the_n_single_frames() {
    let device = Gpu::new();
    let scene = default_scene();
    let (w, h) = (96, 72);
    let mut frame = Frame::ao_only(&device, &scene, w, h).unwrap();
    let n = 8;
    for order in BlurOrder::ALL {
        let single = AoParams { technique: Technique::Crytek, variant: Variant::SeparablePolar, size: 9, radius: scene.suggested_radius, ..AoParams::default() };
        let mut mean = vec![0.0f64; (w * h) as usize];
        for i in 0..n {
            frame.record_ao(&AoParams { frame_index: i, ..single }).unwrap();
            frame.run().unwrap();
            for (m, v) in mean.iter_mut().zip(frame.read_ao().unwrap()) {
                *m += v as f64 / n as f64;
            }
        }
        frame.set_ao(&AoParams { temporal: Some(Temporal { blur: order, ..Temporal::default() }), ..single }).unwrap();
        frame.record().unwrap();
        for i in 0..n {
            frame.set_frame_index(i).unwrap();
            frame.run().unwrap();
        }
        let accumulated = frame.read_ao().unwrap();
        let mean: Vec<f32> = mean.iter().map(|&m| m as f32).collect();
        let (worst, at) = max_abs_diff(&accumulated, &mean, w);
        eprintln!("blur {order:?}: {n} accumulated frames against their mean: max {worst:.2e} at {at:?}");
        assert!(worst <= 1e-5, "blur {order:?}: {n} accumulated frames differ from their mean by {worst} at {at:?}");
        let counts = frame.read_history().unwrap();
        let mask = frame.read_gbuffer().unwrap().coverage_mask();
        assert!(counts.iter().zip(&mask).all(|(c, &m)| c[1] == if m { n as f32 } else { 0.0 }), "every covered pixel holds {n} frames");
    }
}

/// The history's length is per-frame data: shortened between two runs it keeps the frames
/// accumulated so far and caps them at the new N from the next frame on.
#[test]
fn the_history_length_changes_without_losing_the_history() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 48, 36).unwrap();
    frame.set_ao(&AoParams { radius: scene.suggested_radius, temporal: Some(Temporal::default()), ..AoParams::default() }).unwrap();
    frame.record().unwrap();
    let frames_held = |frame: &Frame| frame.read_history().unwrap().iter().map(|v| v[1]).fold(0.0f32, f32::max);
    for i in 0..5 {
        frame.set_frame_index(i).unwrap();
        frame.run().unwrap();
    }
    assert_eq!(frames_held(&frame), 5.0);
    frame.set_history_length(3).unwrap();
    frame.run().unwrap();
    assert_eq!(frames_held(&frame), 3.0, "capped at the new N, the history kept (a reset would hold 1)");
    assert!(frame.set_history_length(0).is_err());
    frame.set_accumulation(None).unwrap();
    assert!(frame.set_history_length(8).is_err(), "a frame that does not accumulate has no history length");
}

/// The accumulation's images (its output r32f, the history rg32f read and written, the previous
/// G-buffer rgba32f: 36 bytes a pixel) and its block are counted in the plan's memory.
#[test]
fn the_history_memory_is_counted_with_the_plan() {
    let device = Gpu::new();
    let scene = default_scene();
    let (w, h) = (64, 48);
    let mut frame = Frame::ao_only(&device, &scene, w, h).unwrap();
    let plain = AoParams { radius: scene.suggested_radius, ..AoParams::default() };
    let accumulating = AoParams { temporal: Some(Temporal::default()), ..plain };
    frame.set_ao(&accumulating).unwrap();
    let (plain_plan, plan) = (Plan::new(&plain, frame.intrinsics, w, h), Plan::new(&accumulating, frame.intrinsics, w, h));
    let temporal = frame.temporal_memory_bytes(&plan).unwrap();
    assert!(temporal >= (w * h * 36) as u64, "{temporal} bytes for the history of {w}×{h}");
    assert_eq!(frame.ao_memory_bytes(&plan).unwrap(), frame.ao_memory_bytes(&plain_plan).unwrap() + temporal);
    assert_eq!(frame.temporal_memory_bytes(&plain_plan).unwrap(), 0);
}

#[test]
fn a_frame_index_past_the_sequence_is_an_error() {
    let err = AoParams { frame_index: FRAME_SEQUENCE_PERIOD, ..AoParams::default() }.validate().unwrap_err().to_string();
    assert!(err.contains(&format!("frame index {FRAME_SEQUENCE_PERIOD}")) && err.contains("modulo"), "{err}");
    AoParams { frame_index: FRAME_SEQUENCE_PERIOD - 1, ..AoParams::default() }.validate().unwrap();
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 16, 12).unwrap();
    assert!(frame.set_frame_index(3).is_err(), "a frame with no plan takes no frame index");
    frame.set_ao(&AoParams::default()).unwrap();
    assert!(frame.set_frame_index(FRAME_SEQUENCE_PERIOD).is_err());
    assert!(frame.record_ao(&AoParams { temporal: Some(Temporal { history: 0, ..Temporal::default() }), ..AoParams::default() }).is_err(), "a history of 0 frames");
}

/// Each bad command line ends in a message that names the mistake and a non-zero exit, never a
/// panic, before any configuration is accumulated (a camera that sees nothing, once its converged
/// `full` shows it).
#[test]
fn bad_temporal_input_is_a_clear_error() {
    let cases: [(&[&str], &str); 7] = [
        (&["render", "--frame-index", "4181", "--out", "/nonexistent/never"], "frame index 4181"),
        (&["temporal", "--frames", "0,4"], "each at least 1"),
        (&["temporal", "--frames", "8,4"], "must rise"),
        (&["temporal", "--frames", "1,3000"], "rotation sequence has 4181 frames"),
        (&["temporal", "--path", "sideways"], "unknown camera path \"sideways\""),
        (&["temporal", "--history", "0"], "history 0"),
        // 32° about a target 11 units ahead takes the interior's camera into its wall
        (
            &["temporal", "--scene", "interior", "--path", "orbit", "--frames", "1,64", "--width", "32", "--height", "24", "--sizes", "5", "--techniques", "crytek", "--variants", "full", "--quiet", "--out", "/nonexistent/never"],
            "sees only unoccluded surface (converged `full` has no covered pixel below 0.9961) after frame(s) 64",
        ),
    ];
    assert_clear_errors(&cases);
}

/// `sepao temporal` end to end, on a still camera and on the orbit: it writes its table, CSV,
/// JSON and both plots; every sample has an error against converged `full` and against the
/// technique's own reference (on the orbit, at that frame's camera: one reference per sampled
/// camera, cached), the orbit's samples their disoccluded share; and `--from` writes the same
/// table again from the JSON.
#[test]
fn the_temporal_command_reports_still_and_moving_cameras() {
    for path in ["static", "orbit"] {
        let dir = Scratch::new(&format!("temporal-{path}"));
        let cache = dir.join("cache");
        let out = dir.join("out");
        let o = sepao(&[
            "temporal", "--path", path, "--width", "40", "--height", "30", "--sizes", "5", "--techniques", "crytek,hbao", "--variants", "full,cross-naive",
            "--frames", "1,2,4", "--converge-max", "4", "--validation", "--quiet", "--cache", cache.to_str().unwrap(), "--out", out.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{path}: {stderr}");
        assert!(!stderr.contains("vulkan:"), "{path}: validation messages:\n{stderr}");
        for file in ["temporal.md", "temporal.csv", "error_vs_frames_k5.png", "error_vs_time_k5.png"] {
            assert!(out.join(file).exists(), "{path}: {file} missing");
        }
        let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("temporal.json")).unwrap()).unwrap();
        let rows = json["rows"].as_array().unwrap();
        assert_eq!(rows.len(), 4, "{path}: two techniques × two variants");
        for row in rows {
            let samples = row["samples"].as_array().unwrap();
            assert_eq!(samples.iter().map(|s| s["frames"].as_u64().unwrap()).collect::<Vec<_>>(), [1, 2, 4], "{path}");
            for s in samples {
                for key in ["rmse_vs_full", "rmse_vs_own"] {
                    let e = s[key].as_f64().unwrap_or_else(|| panic!("{path}: {key} missing in {s}"));
                    assert!(e.is_finite() && (0.0..1.0).contains(&e), "{path}: {key} = {e}");
                }
                assert_eq!(s["disoccluded_fraction"].is_null(), path == "static", "{path}: {s}");
            }
        }
        // The own references: one per technique on the still camera, one per technique and
        // sampled camera (frames 1, 2, 4) on the orbit.
        let cached = std::fs::read_dir(&cache).unwrap().count();
        assert_eq!(cached, if path == "static" { 2 } else { 2 * 3 }, "{path}: cached references");
        let again = dir.join("again");
        let o = sepao(&["temporal", "--from", out.join("temporal.json").to_str().unwrap(), "--quiet", "--out", again.to_str().unwrap()]);
        assert!(o.status.success(), "{path}: {}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(std::fs::read_to_string(again.join("temporal.md")).unwrap(), std::fs::read_to_string(out.join("temporal.md")).unwrap(), "{path}: --from");
    }
}
