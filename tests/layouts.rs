//! The two tap layouts (#15): the paper's pixel layout (one tap a pixel of a k×k window) runs
//! the same kernels as the world layout (the window scaled to R's projection) with a step of
//! one pixel, so the GPU equals its CPU twin in it too (from both tap sources), and wherever the world layout's step
//! comes out at exactly one pixel the two layouts give the same image.

mod common;

use sepao::ao::is_covered;
use common::*;
use sepao::cpu::tap_step;
use sepao::gpu::Frame;
use sepao::ao::plan::Plan;
use sepao::{AoParams, TapLayout, Technique, Variant};

#[test]
fn the_pixel_layout_matches_the_cpu_reference() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 96, 72).unwrap();
    for ((technique, variant), tap_depth) in configs().flat_map(|c| TAP_SOURCES.map(|t| (c, t))) {
        let params = AoParams { technique, variant, size: 9, radius: scene.suggested_radius, layout: TapLayout::Pixel, tap_depth, ..AoParams::default() };
        let c = assert_matches_reference(&mut frame, &params);
        // Four pixels each side still reach the creases of this scene at 96×72.
        let darkest = c.cpu.iter().copied().fold(1.0f32, f32::min);
        assert!(darkest < 0.9, "{technique} {variant}: no occlusion (min AO {darkest})");
    }
}

/// Where the world layout's step rounds to exactly one pixel (4 quarter pixels) the two layouts
/// fetch the same taps, so every variant whose pixel reads only its own taps — the full form,
/// the single lines, the naive and polar crosses — gives the same value there, bit for bit.
/// (The transports also read neighbours' lines, whose steps differ.) At 256 × 192 with k = 41,
/// h = 20 steps a half-line, the step is one pixel where R f / z lies in [20, 25) px: measured,
/// 7 447 of the 46 281 covered pixels (16 %), and 7 853 for the line of 2k taps at k = 21
/// (h' = k = 21); the test asks for half the least measured share, 8 %.
#[test]
fn the_layouts_agree_where_the_world_step_is_one_pixel() {
    let device = Gpu::new();
    let scene = default_scene();
    let (w, h) = (256, 192);
    let mut frame = Frame::ao_only(&device, &scene, w, h).unwrap();
    for technique in Technique::ALL {
        for variant in [Variant::Full, Variant::SingleAxis, Variant::SingleAxis2k, Variant::SeparableNaive, Variant::SeparablePolar] {
            if !variant.applies_to(technique) {
                continue;
            }
            // About 20 steps a half-line: k = 41, or 21 for the line of 2k taps.
            let size = if variant == Variant::SingleAxis2k { 21 } else { 41 };
            for tap_depth in TAP_SOURCES {
                let world = AoParams { technique, variant, size, radius: scene.suggested_radius, blur: false, tap_depth, ..AoParams::default() };
                let pixel = AoParams { layout: TapLayout::Pixel, ..world };
                let a = compare(&mut frame, &world);
                let b = compare(&mut frame, &pixel);
                let plan = Plan::new(&world, frame.intrinsics, w, h);
                // the estimator's pass (not the compact taps' prefilter, whose steps mean nothing)
                let push = &plan.passes.iter().find(|p| p.kernel().has_floor_twin()).expect("an estimator pass").push;
                let covered = a.gbuffer.texels.iter().filter(|t| is_covered(t)).count();
                let one_pixel: Vec<usize> = (0..a.gbuffer.texels.len())
                    .filter(|&i| {
                        let depth = a.gbuffer.texels[i][3];
                        depth > 0.0 && tap_step(push, depth) == 4
                    })
                    .collect();
                eprintln!("{technique} {variant} {tap_depth} taps: world step of one pixel at {} of {covered} covered pixels", one_pixel.len());
                assert!(one_pixel.len() * 100 >= covered * 8, "{technique} {variant}: only {} pixels with a one-pixel step", one_pixel.len());
                for &i in &one_pixel {
                    assert_eq!(a.gpu_raw[i].to_bits(), b.gpu_raw[i].to_bits(), "{technique} {variant}: pixel {i}: world {} against pixel {}", a.gpu_raw[i], b.gpu_raw[i]);
                }
                // And elsewhere they differ: the layouts are not the same image.
                assert!(a.gpu_raw.iter().zip(&b.gpu_raw).any(|(x, y)| x != y), "{technique} {variant}: the layouts gave the same image");
            }
        }
    }
}
