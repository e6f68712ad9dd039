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
/// check; and `render` refuses a thickness given to a technique that has none, naming the flag.
#[test]
fn a_bad_thickness_or_one_for_a_technique_without_one_is_a_clear_error() {
    for t in [0.0, -1.0, f32::NAN, f32::INFINITY] {
        let params = AoParams { technique: Technique::Vb, thickness: t, ..AoParams::default() };
        let message = params.validate().expect_err("a bad thickness is refused").to_string();
        assert!(message.contains("thickness"), "{t}: {message}");
    }
    let out = Scratch::new("thickness-cli");
    for (args, says) in [
        (vec!["--technique", "gtao", "--thickness", "0.3"], "gtao has none"),
        (vec!["--technique", "vb", "--thickness", "0"], "--thickness"),
        (vec!["--technique", "vb", "--thickness", "nan"], "--thickness"),
    ] {
        let mut all = vec!["render", "--width", "32", "--height", "24", "--out", out.arg()];
        all.extend(args.iter().copied());
        let run = sepao(&all);
        assert!(!run.status.success(), "{args:?} was accepted");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(stderr.contains(says), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}
