//! The accumulator for a moving camera (#34): on a still camera every option leaves the running
//! mean of the classic accumulator bit for bit; the Catmull-Rom read returns a constant and a
//! linear ramp moved by a sub-pixel step, and blurs a round trip less than the bilinear read;
//! the variance clip leaves a history inside its box alone and puts one outside it on the box;
//! the footprint rejection follows the depth; `--sources` takes an orbit's error apart; and bad
//! input is a clear error. (GPU = CPU for each option, still and moving, is
//! `the_accumulation_equals_its_cpu_twin_still_and_moving` in tests/temporal.rs.)

mod common;

use common::*;
use glam::{IVec2, Vec2, Vec3};
use sepao::ao::temporal::{Accumulator, HistoryBlend, HistoryClip, HistoryFilter, Rejection, ReprojectionBlock, Temporal};
use sepao::cpu::temporal::{neighbourhood_box, reprojected_history, reprojected_history_shifted, surface_at, History};
use sepao::cpu::GBuffer;
use sepao::experiments::temporal::CameraPath;
use sepao::gpu::Frame;
use sepao::scene::{self, Camera};
use sepao::{AoParams, Technique, Variant};

/// The classic accumulator, each engine option alone on top of it, and all of them. (The
/// min–max clamp is not among them: it bounds a still pixel's history too, by design.)
fn accumulators() -> Vec<(&'static str, Accumulator)> {
    let c = Accumulator::CLASSIC;
    vec![
        ("classic", c),
        ("catmull-rom", Accumulator { filter: HistoryFilter::CatmullRom, ..c }),
        ("variance clip", Accumulator { clip: HistoryClip::Variance, ..c }),
        ("footprint rejection", Accumulator { rejection: Rejection::Footprint, ..c }),
        ("adaptive blend", Accumulator { blend: HistoryBlend::Adaptive, ..c }),
        ("engine", Accumulator::ENGINE),
    ]
}

/// Eight frames of a still camera, the frame index counting up, with each accumulator: every
/// one's accumulated AO and frame counts equal the classic accumulator's bit for bit (each option
/// acts only where a pixel moved, or reads a pixel centre with the weights (0, 1, 0, 0)), and the
/// classic one is the running mean of the eight frames (within 1e-5, as tests/temporal.rs
/// measures it). So the still-camera study does not move.
#[test]
fn a_still_camera_keeps_the_running_mean_with_every_option() {
    let device = Gpu::new();
    let scene = default_scene();
    let (w, h) = (96, 72);
    let mut frame = Frame::ao_only(&device, &scene, w, h).unwrap();
    let single = AoParams { technique: Technique::Crytek, variant: Variant::SeparablePolar, size: 9, radius: scene.suggested_radius, ..AoParams::default() };
    let n = 8;
    let mut mean = vec![0.0f64; (w * h) as usize];
    for i in 0..n {
        frame.record_ao(&AoParams { frame_index: i, ..single }).unwrap();
        frame.run().unwrap();
        for (m, v) in mean.iter_mut().zip(frame.read_ao().unwrap()) {
            *m += v as f64 / n as f64;
        }
    }
    let mean: Vec<f32> = mean.iter().map(|&m| m as f32).collect();
    let mut classic: Option<(Vec<f32>, Vec<[f32; 2]>)> = None;
    for (name, accumulator) in accumulators() {
        frame.set_ao(&AoParams { temporal: Some(Temporal::default().choosing(accumulator)), ..single }).unwrap();
        frame.record().unwrap();
        for i in 0..n {
            frame.set_frame_index(i).unwrap();
            frame.run().unwrap();
        }
        let (ao, history) = (frame.read_ao().unwrap(), frame.read_history().unwrap());
        let (worst, at) = max_abs_diff(&ao, &mean, w);
        eprintln!("{name}: {n} still frames against their mean: max {worst:.2e} at {at:?}");
        assert!(worst <= 1e-5, "{name}: {n} accumulated still frames differ from their mean by {worst} at {at:?}");
        match &classic {
            None => classic = Some((ao, history)),
            Some((classic_ao, classic_history)) => {
                assert!(ao == *classic_ao, "{name}: the accumulated AO of a still camera differs from the classic accumulator's");
                assert!(history == *classic_history, "{name}: the frame counts of a still camera differ from the classic accumulator's");
            }
        }
    }
    // With the min–max clamp, which does bound a still pixel, the adaptive blend still changes
    // nothing: it cuts a count only where the pixel moved.
    let mut clamped = Vec::new();
    for blend in [HistoryBlend::Fixed, HistoryBlend::Adaptive] {
        let accumulator = Accumulator { clip: HistoryClip::Minmax, blend, ..Accumulator::CLASSIC };
        frame.set_ao(&AoParams { temporal: Some(Temporal::default().choosing(accumulator)), ..single }).unwrap();
        frame.record().unwrap();
        for i in 0..n {
            frame.set_frame_index(i).unwrap();
            frame.run().unwrap();
        }
        clamped.push((frame.read_ao().unwrap(), frame.read_history().unwrap()));
    }
    assert!(clamped[0] == clamped[1], "min–max clamp: the adaptive blend changed a still camera's accumulation");
}

/// The plane seen from above, and the same camera stepped sideways by `pixels` pixels' worth:
/// (before, after, the block that reprojects `after` into `before`).
fn sideways(device: &Gpu, pixels: f32) -> (GBuffer, GBuffer, ReprojectionBlock) {
    let scene = scene::plane_scene(0.0);
    let mut frame = Frame::ao_only(device, &scene, 48, 36).unwrap();
    let depth = Vec3::from(scene.camera.eye).y;
    let step = pixels * depth / frame.intrinsics.focal;
    let moved = Camera { eye: (Vec3::from(scene.camera.eye) + Vec3::X * step).into(), target: (Vec3::from(scene.camera.target) + Vec3::X * step).into(), ..scene.camera };
    frame.run_gbuffer().unwrap();
    let before = frame.read_gbuffer().unwrap();
    frame.set_camera(moved).unwrap();
    frame.run_gbuffer().unwrap();
    let after = frame.read_gbuffer().unwrap();
    let block = ReprojectionBlock::new(moved.view(), Some((scene.camera.view(), frame.intrinsics)), &Temporal::default(), scene.suggested_radius);
    (before, after, block)
}

/// A history whose texel q holds `value(q)`, one frame each.
fn history_of(g: &GBuffer, value: impl Fn(IVec2) -> f32) -> History {
    let values = (0..g.height as i32).flat_map(|y| (0..g.width as i32).map(move |x| IVec2::new(x, y))).map(|q| [value(q), 1.0]).collect();
    History { values, gbuffer: g.clone() }
}

/// A step of 0.37 px: the Catmull-Rom read of a constant history returns the constant (measured
/// within 6.0e-8), and of a ramp along x returns the ramp at the reprojected place (measured
/// within 1.2e-7); bound 1e-6 for both, 8× the larger, wherever its 4 × 4
/// lies inside the image; the bilinear read reproduces both as well, so the ramp shows the
/// Catmull-Rom weights are right, not that they are better (the round trip below does).
#[test]
fn the_catmull_rom_read_returns_a_constant_and_a_ramp() {
    let device = Gpu::new();
    let step = 0.37;
    let (before, after, block) = sideways(&device, step);
    let catmull_rom = Accumulator { filter: HistoryFilter::CatmullRom, ..Accumulator::CLASSIC };
    let ramp = |x: f32| 0.2 + 0.01 * x;
    for (what, history, expected) in [
        ("constant", history_of(&before, |_| 0.625), Box::new(|_: Vec2| 0.625f32) as Box<dyn Fn(Vec2) -> f32>),
        ("ramp", history_of(&before, |q| ramp(q.x as f32)), Box::new(|s: Vec2| ramp(s.x))),
    ] {
        let (mut worst, mut checked) = (0.0f32, 0);
        for y in 2..after.height as i32 - 2 {
            for x in 2..after.width as i32 - 3 {
                let p = IVec2::new(x, y);
                let read = reprojected_history(&block, Some(&history), &surface_at(&after, p), p, catmull_rom);
                assert_eq!(read.count, 1.0, "{what}: pixel {p:?} lost its history");
                let s = p.as_vec2() + Vec2::new(step, 0.0);
                worst = worst.max((read.value - expected(s)).abs());
                checked += 1;
            }
        }
        eprintln!("{what}: Catmull-Rom read {step} px over, {checked} pixels, max error {worst:.2e}");
        assert!(checked > 1000 && worst <= 1e-6, "{what}: the Catmull-Rom read is {worst} off");
    }
}

/// A history of cos(2π x / 6) read half a pixel off and back eight times (the resampling study's
/// round trip): the bilinear reads keep 0.1001 of its amplitude (measured; a round trip of two-tap
/// means multiplies it by (1 + cos(π/3)) / 2 = 0.75, eight of them by 0.100), the Catmull-Rom
/// reads 0.6591 (their response at half a pixel, 9/8 cos(π/6) − 1/8 cos(π/2) = 0.974 a read,
/// 0.657 for sixteen). Bound: Catmull-Rom keeps at least 5× what bilinear keeps, and at least
/// 0.6 of the wave.
#[test]
fn the_catmull_rom_read_blurs_a_round_trip_less_than_the_bilinear_read() {
    let device = Gpu::new();
    let (g, _, _) = sideways(&device, 0.0);
    let view = scene::plane_scene(0.0).camera.view();
    let block = ReprojectionBlock::new(view, Some((view, g.intrinsics)), &Temporal::default(), 1.0);
    let wave = |x: i32| 0.5 + 0.25 * (std::f32::consts::TAU * x as f32 / 6.0).cos();
    let mut kept = Vec::new();
    for filter in [HistoryFilter::Bilinear, HistoryFilter::CatmullRom] {
        let accumulator = Accumulator { filter, ..Accumulator::CLASSIC };
        let mut history = history_of(&g, |q| wave(q.x));
        for _ in 0..8 {
            for shift in [Vec2::new(0.5, 0.0), Vec2::new(-0.5, 0.0)] {
                let values = (0..g.height as i32)
                    .flat_map(|y| (0..g.width as i32).map(move |x| IVec2::new(x, y)))
                    .enumerate()
                    .map(|(i, p)| {
                        let read = reprojected_history_shifted(&block, Some(&history), &surface_at(&g, p), p, accumulator, shift);
                        if read.count > 0.0 { [read.value, 1.0] } else { history.values[i] }
                    })
                    .collect();
                history = History { values, gbuffer: g.clone() };
            }
        }
        // the wave's amplitude left in the middle row, away from the image's sides
        let y = g.height as i32 / 2;
        let row: Vec<f32> = (12..g.width as i32 - 12).map(|x| history.values[(y * g.width as i32 + x) as usize][0]).collect();
        let amplitude = (row.iter().cloned().fold(f32::MIN, f32::max) - row.iter().cloned().fold(f32::MAX, f32::min)) / 0.5;
        eprintln!("{filter}: after 8 round trips the wave keeps {amplitude:.4} of its amplitude");
        kept.push(amplitude);
    }
    assert!(kept[1] >= 5.0 * kept[0] && kept[1] >= 0.6, "Catmull-Rom kept {} of the wave, bilinear {}", kept[1], kept[0]);
}

/// Two frames of an orbit (2° apart) with the variance clip alone (no blur, so the input is the
/// raw AO the GPU reads back; N = 64, so w = ½ after one frame): the history the pass used,
/// 2 A − a, equals the CPU's reprojected history where that lies inside the box of this frame's
/// 3 × 3 mean ± γσ, and the box's nearer edge where it lies outside (each within 4e-6: measured
/// 1.5e-6, the rounding of 2 A − a and of the box); both cases occur (5085 and 1262 pixels).
#[test]
fn the_variance_clip_changes_a_history_inside_its_box_by_nothing_and_puts_one_outside_on_it() {
    let device = Gpu::new();
    let scene = default_scene();
    let (w, h) = (96u32, 72u32);
    let mut frame = Frame::ao_only(&device, &scene, w, h).unwrap();
    let temporal = Temporal::default().choosing(Accumulator { clip: HistoryClip::Variance, ..Accumulator::CLASSIC });
    let params = AoParams { technique: Technique::Vo, variant: Variant::SeparablePolar, size: 7, blur: false, radius: scene.suggested_radius, temporal: Some(temporal), ..AoParams::default() };
    frame.set_ao(&params).unwrap();
    frame.record().unwrap();
    frame.run().unwrap();
    let previous = History { values: frame.read_history().unwrap(), gbuffer: frame.read_gbuffer().unwrap() };
    frame.set_camera(CameraPath::Orbit.camera(&scene.camera, 4, scene.mesh.bounds())).unwrap();
    frame.set_frame_index(1).unwrap();
    frame.record().unwrap();
    let block = frame.reprojection().unwrap();
    frame.run().unwrap();
    let (g, a, accumulated, counts) = (frame.read_gbuffer().unwrap(), frame.read_ao_raw().unwrap(), frame.read_ao().unwrap(), frame.read_history().unwrap());
    let (mut inside, mut outside, mut worst) = (0, 0, 0.0f32);
    for y in 0..h as i32 {
        for x in 0..w as i32 {
            let (p, i) = (IVec2::new(x, y), (y * w as i32 + x) as usize);
            if !is_covered(&g.texels[i]) {
                continue;
            }
            let read = reprojected_history(&block, Some(&previous), &surface_at(&g, p), p, temporal.accumulator());
            if read.count != 1.0 || counts[i][1] != 2.0 {
                continue; // rejected, or mixed with a rejected texel
            }
            let used = 2.0 * accumulated[i] - a[i];
            let (lo, hi) = neighbourhood_box(&g, &a, p, HistoryClip::Variance, temporal.gamma);
            let expected = if read.value < lo {
                outside += 1;
                lo
            } else if read.value > hi {
                outside += 1;
                hi
            } else {
                inside += 1;
                read.value
            };
            worst = worst.max((used - expected).abs());
        }
    }
    eprintln!("variance clip: {inside} histories inside the box, {outside} outside; history used vs expected max {worst:.2e}");
    assert!(inside > 100 && outside > 100, "{inside} inside, {outside} outside: the test sees too few of either");
    assert!(worst <= 4e-6, "the clipped history is {worst} from the box's rule");
}

/// The footprint rejection's bound follows the depth: a texel 1.5 footprints off p's tangent
/// plane is kept at any depth, one 2.5 footprints off is rejected at any depth, where the fixed
/// rejection (0.1 R) keeps both near the camera (a footprint is small there) and rejects both
/// far from it.
#[test]
fn the_footprint_rejection_follows_the_depth() {
    let focal = 200.0;
    let intrinsics = sepao::ao::Intrinsics { focal, principal: [24.0, 18.0] };
    let block = ReprojectionBlock::new(glam::Mat4::IDENTITY, Some((glam::Mat4::IDENTITY, intrinsics)), &Temporal::default(), 1.0);
    for depth in [0.5f32, 2.0, 10.0, 40.0] {
        // a G-buffer of a fronto-parallel plane at `depth`, the history texel (24, 18) moved off
        // it along the view axis by `off` footprints (the footprint there: depth / focal)
        let read = |off: f32, rejection: Rejection| {
            let mut texels = vec![[0.0, 0.0, 1.0, depth]; 48 * 36];
            let g = GBuffer { width: 48, height: 36, intrinsics, texels: texels.clone() };
            texels[18 * 48 + 24][3] = depth + off * depth / focal;
            let previous = GBuffer { texels, ..g.clone() };
            let history = History { values: vec![[0.25, 3.0]; 48 * 36], gbuffer: previous };
            let p = IVec2::new(24, 18);
            reprojected_history(&block, Some(&history), &surface_at(&g, p), p, Accumulator { rejection, ..Accumulator::CLASSIC }).count
        };
        assert_eq!(read(1.5, Rejection::Footprint), 3.0, "depth {depth}: 1.5 footprints off was rejected");
        assert_eq!(read(2.5, Rejection::Footprint), 0.0, "depth {depth}: 2.5 footprints off was kept");
        let fixed = (read(1.5, Rejection::Fixed), read(2.5, Rejection::Fixed));
        let expected = if 2.5 * depth / focal <= 0.1 { (3.0, 3.0) } else if 1.5 * depth / focal > 0.1 { (0.0, 0.0) } else { (3.0, 0.0) };
        assert_eq!(fixed, expected, "depth {depth}: the fixed rejection");
    }
}

/// `sepao temporal --sources` on a short orbit writes its table and JSON: a lag for each
/// distance below the frames, the resampling with both filters, both rejections with shares that
/// are fractions, and the shares of the noise-free accumulation summing to one.
#[test]
fn the_sources_command_takes_an_orbits_error_apart() {
    let dir = Scratch::new("temporal-sources");
    let out = dir.join("out");
    let o = sepao(&["temporal", "--sources", "--path", "orbit", "--width", "40", "--height", "30", "--sizes", "5", "--techniques", "vo", "--frames", "9", "--converge-max", "8", "--validation", "--quiet", "--out", out.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(!stderr.contains("vulkan:"), "validation messages:\n{stderr}");
    assert!(out.join("sources.md").exists() && out.join("lag_d1.png").exists());
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("sources.json")).unwrap()).unwrap();
    let lags: Vec<u64> = json["lag"].as_array().unwrap().iter().map(|r| r["frames_apart"].as_u64().unwrap()).collect();
    assert_eq!(lags, [1, 2, 4, 8]);
    assert_eq!(json["resampling"].as_array().unwrap().len(), 2 * 2 * 2, "two filters × two N × two sample frames");
    // The resampling study on the CPU twin: Catmull-Rom drifts less than bilinear at every N and
    // frame count (measured at this size 0.0101–0.0106 against 0.0103–0.0109, 2–3 % less).
    let resampling = json["resampling"].as_array().unwrap();
    for r in resampling.iter().filter(|r| r["filter"] == "catmull-rom") {
        let bilinear = resampling.iter().find(|b| b["filter"] == "bilinear" && b["history"] == r["history"] && b["frames"] == r["frames"]).unwrap();
        let (c, b) = (r["rmse"].as_f64().unwrap(), bilinear["rmse"].as_f64().unwrap());
        eprintln!("resampling, N = {}, {} frames: Catmull-Rom {c:.5}, bilinear {b:.5}", r["history"], r["frames"]);
        assert!(c > 0.0 && c < b, "N = {}, {} frames: Catmull-Rom {c} against bilinear {b}", r["history"], r["frames"]);
    }
    let shift = json["half_pixel_shift"]["rmse_catmull_rom"].as_f64().unwrap();
    assert!(shift > 0.0 && shift < 0.1, "half a pixel sideways: {shift}");
    for r in json["rejection"].as_array().unwrap() {
        assert!(r["visible_pixels"].as_u64().unwrap() > 0);
    }
    for r in json["shares"].as_array().unwrap() {
        let e = r["rmse_accumulated"].as_f64().unwrap();
        assert!(e > 0.0 && e < 0.1, "the noise-free accumulation's error {e}");
    }
    let still = sepao(&["temporal", "--sources", "--path", "static", "--quiet", "--out", out.to_str().unwrap()]);
    assert!(!still.status.success() && String::from_utf8_lossy(&still.stderr).contains("give --path orbit or dolly"));
}

/// Bad accumulator input ends in a message that names it and a non-zero exit, never a panic.
#[test]
fn bad_accumulator_input_is_a_clear_error() {
    let cases: [(&[&str], &str); 5] = [
        (&["temporal", "--gamma", "0"], "gamma 0"),
        (&["temporal", "--gamma=-1"], "gamma -1"),
        (&["temporal", "--history-filter", "lanczos"], "unknown history filter \"lanczos\"; expected one of: bilinear, catmull-rom"),
        (&["temporal", "--clip", "box"], "unknown history clip \"box\"; expected one of: off, minmax, variance"),
        (&["temporal", "--moving-history", "0"], "moving history 0"),
    ];
    assert_clear_errors(&cases);
}
