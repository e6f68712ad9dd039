//! The visibility-bitmask technique (`vb`, glsl/include/estimator_vb.glsl) against GTAO, of which
//! it is the thick-slab generalisation: with a thickness beyond the scene, every tap's interval
//! reaches its side's tangent and the bitmask is GTAO's occluded arc, rounded to sectors.
//!
//! The bound, derived: the sectors are equal shares of a slice's open visibility â_open, and an
//! interval's ends are rounded to the nearest sector boundary, so each side's horizon moves the
//! slice's occluded visibility by at most â_open / 64, and the slice's by â_open / 32. The full
//! form's star is Σ occluded / Σ â_open over its slices, so its OCC moves by at most 1/32 at any
//! pixel. Float rounding adds GTAO's own GPU = CPU tolerance (3e-5).

mod common;

use common::*;
use sepao::gpu::Frame;
use sepao::scene::Scene;
use sepao::{AoParams, TapLayout, Technique, Variant};

const SECTOR_BOUND: f32 = 1.0 / 32.0 + 3e-5;

/// Every covered pixel of the default and the interior scene, both layouts, GPU and CPU: `vb`
/// full with T = 10⁶ is GTAO full within [`SECTOR_BOUND`]. The rounding to the nearest
/// boundary is unbiased, so the mean difference is far below the bound: measured when this was
/// written (128 × 96, k = 11), at most 0.0105 at a pixel and 0.00079 on average (the interior,
/// world layout), the same on GPU and CPU; the mean's bound is twice that.
#[test]
fn with_a_thickness_beyond_the_scene_vb_full_is_gtao_full_within_one_sector() {
    let device = Gpu::new();
    for name in ["default", "interior"] {
        let scene = Scene::load(name).expect("a built-in scene");
        let mut frame = Frame::ao_only(&device, &scene, 128, 96).unwrap();
        for layout in TapLayout::ALL {
            let base = AoParams { variant: Variant::Full, size: 11, radius: scene.suggested_radius, layout, blur: false, ..AoParams::default() };
            let gtao = compare(&mut frame, &AoParams { technique: Technique::Gtao, ..base });
            let vb = compare(&mut frame, &AoParams { technique: Technique::Vb, thickness: 1e6, ..base });
            let covered: Vec<usize> = (0..gtao.gbuffer.texels.len()).filter(|&i| gtao.gbuffer.texels[i][3] > 0.0).collect();
            assert!(covered.len() > 1000, "{name}: the scene covers the image");
            for (side, a, b) in [("GPU", &gtao.gpu_raw, &vb.gpu_raw), ("CPU", &gtao.cpu_raw, &vb.cpu_raw)] {
                let diffs: Vec<f32> = covered.iter().map(|&i| (a[i] - b[i]).abs()).collect();
                let max = diffs.iter().copied().fold(0.0f32, f32::max);
                let mean = diffs.iter().sum::<f32>() / diffs.len() as f32;
                let signed = covered.iter().map(|&i| b[i] - a[i]).sum::<f32>() / covered.len() as f32;
                let occluded = covered.iter().filter(|&&i| a[i] < 0.95).count();
                eprintln!("{name} {layout} {side}: |vb(T = 1e6) − gtao| max {max:.5}, mean {mean:.6}, mean signed {signed:+.6} over {} px ({occluded} with AO < 0.95)", covered.len());
                assert!(max <= SECTOR_BOUND, "{name} {layout} {side}: {max} beyond one sector ({SECTOR_BOUND})");
                assert!(mean < 0.0016, "{name} {layout} {side}: mean difference {mean}");
                assert!(occluded > 100, "{name}: GTAO finds occlusion to compare");
            }
        }
    }
}

/// A thinner slab lets more light through: on the default scene `vb` full brightens as T falls,
/// pixel by pixel (a thinner slab's interval is inside a thicker one's, its back never above its
/// front, and the rounding of the ends is monotone), and at T → 0 it is all but unoccluded: a
/// slab of no thickness sets a sector only where it lies on the sector's middle.
#[test]
fn vb_brightens_pixel_by_pixel_as_the_thickness_falls() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 96, 72).unwrap();
    let r = scene.suggested_radius;
    let mut previous: Option<Vec<f32>> = None;
    for t in [1e6, 2.0 * r, 0.5 * r, 0.1 * r, 1e-6 * r] {
        let params = AoParams { technique: Technique::Vb, variant: Variant::Full, size: 11, radius: r, thickness: t, blur: false, ..AoParams::default() };
        let c = compare(&mut frame, &params);
        let mean = c.gpu_raw.iter().sum::<f32>() / c.gpu_raw.len() as f32;
        eprintln!("vb full, T = {t}: mean AO {mean:.5}");
        if let Some(thicker) = &previous {
            let darker = thicker.iter().zip(&c.gpu_raw).filter(|(a, b)| **b < **a - 1e-5).count();
            assert_eq!(darker, 0, "T = {t}: {darker} pixels darker than with a thicker slab");
        }
        previous = Some(c.gpu_raw);
    }
    let thinnest = previous.unwrap();
    let marked = thinnest.iter().filter(|&&a| a < 1.0 - 1e-5).count();
    let mean = thinnest.iter().sum::<f32>() / thinnest.len() as f32;
    eprintln!("T → 0: {marked} of {} pixels below 1, mean AO {mean:.6}", thinnest.len());
    assert!(marked * 100 < thinnest.len() && mean > 0.999, "T → 0: {marked} pixels occluded, mean AO {mean}");
}

/// A thickness is refused where it is wrong: 0, negative, NaN or infinite, by the parameters'
/// check; and `render` and `shaders` refuse a thickness given to a technique that has none,
/// naming the flag.
#[test]
fn a_bad_thickness_or_one_for_a_technique_without_one_is_a_clear_error() {
    for t in [0.0, -1.0, f32::NAN, f32::INFINITY] {
        let params = AoParams { technique: Technique::Vb, thickness: t, ..AoParams::default() };
        let message = params.validate().expect_err("a bad thickness is refused").to_string();
        assert!(message.contains("thickness"), "{t}: {message}");
    }
    let out = Scratch::new("thickness-cli");
    for (command, args, says) in [
        ("render", vec!["--technique", "gtao", "--thickness", "0.3"], "gtao has none"),
        ("shaders", vec!["--technique", "hbao", "--thickness", "0.3"], "hbao has none"),
        ("render", vec!["--technique", "vb", "--thickness", "0"], "--thickness"),
        ("render", vec!["--technique", "vb", "--thickness", "nan"], "--thickness"),
    ] {
        let mut all = vec![command, "--out", out.arg()];
        if command == "render" {
            all.extend(["--width", "32", "--height", "24"]);
        }
        all.extend(args.iter().copied());
        let run = sepao(&all);
        assert!(!run.status.success(), "{args:?} was accepted");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(stderr.contains(says), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

/// The hard case thickness is for (the built-in `pole-before-wall`: a pole a tenth of R thick,
/// 0.3 R before a wall): against the ray-traced mesh truth, `vb` full at its default thickness is
/// closer than GTAO full, which takes the pole for a solid height field and darkens the wall
/// behind it, and its naive cross keeps most of that. Measured when this was written (128 × 96,
/// k = 21, the blur on, 256 rays): RMSE GTAO 0.0739, vb 0.0449 (0.61 ×), vb's cross 0.0453; over
/// the halo alone (the wall and the floor within R of the pole's axis, 5502 px) GTAO 0.1043, vb
/// 0.0562 (0.54 ×). Bounds: vb at most 0.75 × GTAO's error, its cross at most 0.8 ×, vb over the
/// halo at most 0.7 ×.
#[test]
fn behind_a_thin_pole_vb_is_closer_to_the_mesh_truth_than_gtao() {
    use sepao::cpu::truth::{ray_traced_ao, TruthParams};
    let device = Gpu::new();
    let scene = Scene::load("pole-before-wall").expect("the built-in hard case");
    let mut frame = Frame::ao_only(&device, &scene, 128, 96).unwrap();
    let r = scene.suggested_radius;
    let base = AoParams { variant: Variant::Full, size: 21, radius: r, ..AoParams::default() };
    let gtao = compare(&mut frame, &AoParams { technique: Technique::Gtao, ..base });
    let vb = compare(&mut frame, &AoParams { technique: Technique::Vb, ..base });
    let cross = compare(&mut frame, &AoParams { technique: Technique::Vb, variant: Variant::SeparableNaive, ..base });
    let truth = ray_traced_ao(&scene.mesh, &scene.camera, &gtao.gbuffer, &TruthParams { radius: r, rays: 256, seed: 1 }).ao;
    let mask: Vec<bool> = gtao.gbuffer.texels.iter().map(|t| t[3] > 0.0).collect();
    let error = |ao: &[f32]| sepao::eval::metrics::rmse(ao, &truth, &mask);
    let (e_gtao, e_vb, e_cross) = (error(&gtao.gpu), error(&vb.gpu), error(&cross.gpu));
    eprintln!("pole before a wall, k = 21, against the mesh truth: GTAO {e_gtao:.4}, vb {e_vb:.4}, vb cross-naive {e_cross:.4}");
    // The halo alone: the wall and the floor within R of the pole's axis (world x = 0, z = 0.35),
    // the pole itself left out.
    let to_world = scene.camera.view().inverse();
    let g = &gtao.gbuffer;
    let halo: Vec<bool> = (0..g.texels.len())
        .map(|i| {
            let t = g.texels[i];
            if !(t[3] > 0.0) {
                return false;
            }
            let (x, y) = ((i as u32 % g.width) as f32 + 0.5, (i as u32 / g.width) as f32 + 0.5);
            let ray = glam::Vec3::new((x - g.intrinsics.principal[0]) / g.intrinsics.focal, -(y - g.intrinsics.principal[1]) / g.intrinsics.focal, -1.0);
            let w = to_world.transform_point3(ray * t[3]);
            let on_pole = w.x.abs() < 0.06 && (w.z - 0.35).abs() < 0.06;
            !on_pole && (w.x * w.x + (w.z - 0.35) * (w.z - 0.35)).sqrt() < r
        })
        .collect();
    let halo_error = |ao: &[f32]| sepao::eval::metrics::rmse(ao, &truth, &halo);
    eprintln!(
        "  over the wall and floor within R of the pole ({} px): GTAO {:.4}, vb {:.4}, vb cross-naive {:.4}",
        halo.iter().filter(|&&h| h).count(),
        halo_error(&gtao.gpu),
        halo_error(&vb.gpu),
        halo_error(&cross.gpu)
    );
    assert!(halo_error(&vb.gpu) <= 0.7 * halo_error(&gtao.gpu), "over the halo: vb against GTAO");
    assert!(e_vb <= 0.75 * e_gtao, "vb {e_vb} against GTAO {e_gtao}");
    assert!(e_cross <= 0.8 * e_gtao, "vb's cross {e_cross} against GTAO {e_gtao}");
}

/// GTAO's and vb's lines are divided by D(P), the pixel's mean open visibility (slice.glsl), so
/// that a line is linear in its slice and the mean of the naive cross over turned frames tends to
/// the star's ratio: accumulated, the two-line form converges to `full` instead of stopping at a
/// bias (docs/findings.md, "Accuracy across frames"). The mean of 16 turned frames of each
/// (default scene, 128 × 96, k = 11, no blur), RMSE of the cross's against `full`'s: measured when
/// this was written GTAO 0.0036, vb 0.0025; with a line divided by its own open visibility (the
/// former rule) GTAO read 0.0130. Bound: 0.007, twice the larger measured.
#[test]
fn averaged_over_turned_frames_the_naive_cross_of_gtao_and_vb_tends_to_full() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 128, 96).unwrap();
    let mean_of = |frame: &mut Frame, params: AoParams| {
        let n = 16;
        let mut sum = vec![0.0f64; 128 * 96];
        for i in 0..n {
            frame.record_ao(&AoParams { frame_index: i, ..params }).expect("record");
            frame.run().expect("run");
            for (s, a) in sum.iter_mut().zip(frame.read_ao_raw().expect("read")) {
                *s += a as f64 / n as f64;
            }
        }
        sum.into_iter().map(|s| s as f32).collect::<Vec<f32>>()
    };
    frame.run_gbuffer().unwrap();
    let mask: Vec<bool> = frame.read_gbuffer().unwrap().texels.iter().map(|t| t[3] > 0.0).collect();
    for technique in [Technique::Gtao, Technique::Vb] {
        let base = AoParams { technique, size: 11, radius: scene.suggested_radius, blur: false, ..AoParams::default() };
        let full = mean_of(&mut frame, AoParams { variant: Variant::Full, ..base });
        let cross = mean_of(&mut frame, AoParams { variant: Variant::SeparableNaive, ..base });
        let error = sepao::eval::metrics::rmse(&cross, &full, &mask);
        eprintln!("{technique}: the naive cross's mean of 16 turned frames against full's: RMSE {error:.4}");
        assert!(error < 0.007, "{technique}: {error}");
    }
}
