//! `--ao-scale 1/2` (#31): the AO and its blur at half width and height from a downsampled
//! G-buffer, then a joint bilateral upsample to full size. GPU = CPU for the downsample (bit for
//! bit: it copies texels), the half-size AO and the upsampled output, every technique × variant,
//! every rule and filter, odd and tiny sizes; the open plane stays open; on a constant-depth plane
//! the joint upsample is the bilinear one, and at a step edge each side reads its own side alone;
//! bad settings are clear errors.

mod common;

use common::*;
use sepao::ao::plan::Plan;
use sepao::cpu::{downsample, run_plan, upsample, GBuffer};
use sepao::gpu::Frame;
use sepao::scene::plane_scene;
use sepao::{AoParams, AoScale, Downsample, Technique, Upsample, Variant};

/// Runs `params` on the GPU and its plan on the CPU over the GPU's G-buffer; checks the half-size
/// G-buffer texel for texel and the half-size and full-size AO within the per-pixel tolerance.
fn assert_half_matches(frame: &mut Frame, params: &AoParams, what: &str) {
    frame.record_ao(params).expect("record");
    frame.run().expect("run");
    let gbuffer = frame.read_gbuffer().expect("gbuffer");
    let plan = Plan::new(params, frame.intrinsics, frame.width, frame.height);
    let reference = run_plan(&gbuffer, &plan);
    let gpu_half = frame.read_ao_gbuffer().expect("the half-size gbuffer");
    let cpu_half = reference.gbuffer_half.as_ref().expect("the twin's half-size gbuffer");
    assert_eq!((gpu_half.width, gpu_half.height), (frame.width.div_ceil(2), frame.height.div_ceil(2)), "{what}: the half size rounds up");
    let differing = gpu_half.texels.iter().zip(&cpu_half.texels).filter(|(a, b)| a.map(f32::to_bits) != b.map(f32::to_bits)).count();
    assert_eq!(differing, 0, "{what}: the downsample's texels differ from the twin's");
    let (gpu_raw, gpu) = (frame.read_ao_raw().expect("raw"), frame.read_ao().expect("ao"));
    assert_eq!((gpu_raw.len(), gpu.len()), (gpu_half.texels.len(), (frame.width * frame.height) as usize), "{what}: image sizes");
    let tolerance = pixel_tolerance(params.technique);
    for (image, g, c, width) in [("half-size unblurred", &gpu_raw, &reference.ao_raw, gpu_half.width), ("upsampled", &gpu, &reference.ao_upsampled, frame.width)] {
        assert_all_finite(what, g);
        let (worst, at) = max_abs_diff(g, c, width);
        let beyond = g.iter().zip(c.iter()).filter(|(a, b)| (*a - *b).abs() > tolerance).count();
        eprintln!("{what}: {image} GPU - CPU max {worst:.2e}, {beyond} pixel(s) beyond {tolerance:e}");
        assert!(
            beyond as f64 <= STEP_FLIP_BUDGET * g.len() as f64 && worst <= STEP_FLIP_MAX,
            "{what}: {image} GPU and CPU differ by up to {worst} at {at:?}; {beyond} pixel(s) beyond {tolerance:e}"
        );
    }
}

/// Every technique × variant at half resolution with the default rule and filter, from both tap
/// sources, on the default scene at an odd size (97 × 71: the AO runs at 49 × 36).
#[test]
fn half_resolution_matches_the_cpu_twin_for_every_technique_and_variant() {
    let device = Gpu::new();
    let scene = default_scene();
    let (w, h) = (97, 71);
    let mut frame = Frame::ao_only(&device, &scene, w, h).unwrap();
    for (technique, variant) in configs() {
        for tap_depth in TAP_SOURCES {
            let params = AoParams { technique, variant, size: 7, radius: scene.suggested_radius, ao_scale: AoScale::Half, tap_depth, ..AoParams::default() };
            assert_half_matches(&mut frame, &params, &format!("{technique} {variant} {tap_depth} taps at {w}×{h}"));
        }
    }
}

/// Every downsample rule × upsample filter, with and without the blur (the upsample reads the
/// blurred or the unblurred AO), with the depth MIP, at sizes whose halves round up and a size
/// of one pixel: 1023 × 767 (512 × 384), 97 × 71, 3 × 2 (2 × 1) and 1 × 1.
#[test]
fn every_rule_and_filter_matches_the_twin_at_odd_and_tiny_sizes() {
    let device = Gpu::new();
    let scene = default_scene();
    for (w, h) in [(97, 71), (3, 2), (1, 1), (1023, 767)] {
        let mut frame = Frame::ao_only(&device, &scene, w, h).unwrap();
        for downsample in Downsample::ALL {
            for upsample in Upsample::ALL {
                for blur in [true, false] {
                    // the large image once a rule, the other settings at the small sizes
                    if w > 100 && !(blur && upsample == Upsample::Joint) {
                        continue;
                    }
                    let base = AoParams { technique: Technique::Gtao, variant: Variant::SeparableNaive, size: 5, radius: scene.suggested_radius, ..AoParams::default() };
                    let params = AoParams { ao_scale: AoScale::Half, downsample, upsample, blur, depth_mip: w > 100, ..base };
                    assert_half_matches(&mut frame, &params, &format!("{downsample} {upsample} blur {blur} at {w}×{h}"));
                }
            }
        }
    }
}

/// The open plane stays unoccluded at half resolution (AO ≥ 0.99, GPU and CPU, at every pixel),
/// face-on to grazing, every technique × variant, both filters.
#[test]
fn an_open_plane_stays_open_at_half_resolution() {
    let device = Gpu::new();
    let (w, h) = (64, 48);
    for angle in [0.0, 60.0, 85.0] {
        let scene = plane_scene(angle);
        let mut frame = Frame::ao_only(&device, &scene, w, h).unwrap();
        for (technique, variant) in configs() {
            for upsample in Upsample::ALL {
                let params = AoParams { technique, variant, size: 9, radius: 0.5, ao_scale: AoScale::Half, upsample, ..AoParams::default() };
                let c = compare(&mut frame, &params);
                for (image, values) in [("gpu", &c.gpu), ("cpu", &c.cpu), ("gpu half-size", &c.gpu_raw), ("cpu half-size", &c.cpu_raw)] {
                    assert_all_finite(image, values);
                    let min = values.iter().copied().fold(f32::INFINITY, f32::min);
                    assert!(min >= 0.99, "{angle}° {technique} {variant} {upsample} {image}: AO {min}");
                }
            }
        }
    }
}

/// A G-buffer of face-on planes (normal +z towards the camera), the depth of each pixel given.
fn planes(width: u32, height: u32, depth: impl Fn(u32, u32) -> f32) -> GBuffer {
    let texels = (0..height).flat_map(|y| (0..width).map(move |x| (x, y))).map(|(x, y)| [0.0, 0.0, 1.0, depth(x, y)]).collect();
    let intrinsics = sepao::ao::Intrinsics { focal: 20.0, principal: [width as f32 / 2.0, height as f32 / 2.0] };
    GBuffer { width, height, intrinsics, texels }
}

/// On a plane at constant depth every half-size texel is the same surface as the full-size
/// pixel, so the joint weights are the bilinear ones: the joint upsample of any half-size AO is
/// its bilinear upsample (within 1e-6, float rounding of the renormalisation), and of a constant
/// is that constant everywhere (within 1e-6), at an odd size whose last half-size column and row
/// stand for one full-size column and row.
#[test]
fn on_a_constant_depth_plane_the_joint_upsample_is_the_bilinear_one() {
    let full = planes(31, 17, |_, _| 4.0);
    for rule in Downsample::ALL {
        let half = downsample(&full, rule);
        assert_eq!((half.width, half.height), (16, 9));
        let ramp: Vec<f32> = (0..half.texels.len()).map(|i| ((i * 37) % 101) as f32 / 100.0).collect();
        let joint = upsample(&full, &half, &ramp, Upsample::Joint, 1.0, 0.5).unwrap();
        let bilinear = upsample(&full, &half, &ramp, Upsample::Bilinear, 1.0, 0.5).unwrap();
        let (worst, at) = max_abs_diff(&joint, &bilinear, full.width);
        assert!(worst <= 1e-6, "{rule}: joint and bilinear differ by {worst} at {at:?}");
        let constant = upsample(&full, &half, &vec![0.37; half.texels.len()], Upsample::Joint, 1.0, 0.5).unwrap();
        let short = upsample(&full, &half, &ramp[1..], Upsample::Joint, 1.0, 0.5).unwrap_err().to_string();
        assert!(short.contains("16×9") && short.contains("143 values"), "{short}");
        let (worst, at) = max_abs_diff(&constant, &vec![0.37; constant.len()], full.width);
        assert!(worst <= 1e-6, "{rule}: a constant half-size AO upsampled is off by {worst} at {at:?}");
    }
}

/// A step edge in depth (a plane at z = 2 left of column `edge`, one at z = 6 from it on, 4 R
/// apart), at both parities of the edge and for every rule: the half-size AO is 0.3 on the near
/// texels and 0.9 on the far ones, and the joint upsample gives each full-size pixel its own
/// side's value (within 1e-6) up to the edge, where the bilinear control blends the two sides.
#[test]
fn at_a_step_edge_each_side_reads_its_own_side_alone() {
    for edge in [7, 8] {
        let full = planes(16, 6, |x, _| if x < edge { 2.0 } else { 6.0 });
        for rule in Downsample::ALL {
            let half = downsample(&full, rule);
            let half_ao: Vec<f32> = half.texels.iter().map(|t| if t[3] < 4.0 { 0.3 } else { 0.9 }).collect();
            let side = |i: usize| if full.texels[i][3] < 4.0 { 0.3 } else { 0.9 };
            let joint = upsample(&full, &half, &half_ao, Upsample::Joint, 1.0, 0.5).unwrap();
            let worst = joint.iter().enumerate().map(|(i, v)| (v - side(i)).abs()).fold(0.0f32, f32::max);
            assert!(worst <= 1e-6, "edge at {edge}, {rule}: a pixel reads the other side by {worst}");
            let bilinear = upsample(&full, &half, &half_ao, Upsample::Bilinear, 1.0, 0.5).unwrap();
            let blended = bilinear.iter().enumerate().filter(|&(i, v)| (v - side(i)).abs() > 0.1).count();
            assert!(blended > 0, "edge at {edge}, {rule}: the bilinear control blends nothing, so this edge tests nothing");
        }
    }
}

/// A frame refuses a plan that accumulates at half resolution even when it skipped
/// `AoParams::validate` (the history would be copied from the full-size G-buffer into half-size
/// images).
#[test]
fn a_frame_refuses_a_plan_that_accumulates_at_half_resolution() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 16, 12).unwrap();
    let params = AoParams { ao_scale: AoScale::Half, temporal: Some(Default::default()), ..AoParams::default() };
    let message = frame.set_plan(Plan::new(&params, frame.intrinsics, 16, 12)).unwrap_err().to_string();
    assert!(message.contains("--ao-scale 1/2") && message.contains("accumulation"), "{message}");
}

/// Bad settings are clear errors naming the flag: a scale other than 1 and 1/2, a downsample
/// rule or upsample filter at full resolution, and half resolution with accumulation.
#[test]
fn bad_scale_settings_are_clear_errors() {
    let scratch = Scratch::new("half-cli");
    let out = scratch.join("out");
    let out = out.to_str().unwrap();
    let expect_failure = |args: &[&str], says: &[&str]| {
        let output = sepao(args);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success() && !stderr.contains("panicked"), "{args:?}: {stderr}");
        for s in says {
            assert!(stderr.contains(s), "{args:?}: stderr does not say {s:?}:\n{stderr}");
        }
    };
    expect_failure(&["render", "--ao-scale", "1/3", "--out", out], &["--ao-scale", "1/3", "1, 1/2"]);
    expect_failure(&["render", "--downsample", "farthest", "--out", out], &["--downsample farthest", "--ao-scale 1/2"]);
    expect_failure(&["render", "--ao-scale", "1/2", "--upsample", "nearest", "--out", out], &["--upsample", "joint, bilinear"]);
    assert!(!std::path::Path::new(out).join("ao.png").exists(), "a refused render wrote an image");
    let accumulating = AoParams { ao_scale: AoScale::Half, temporal: Some(Default::default()), ..AoParams::default() };
    let message = accumulating.validate().unwrap_err().to_string();
    assert!(message.contains("--ao-scale 1/2") && message.contains("accumulation"), "{message}");
}
