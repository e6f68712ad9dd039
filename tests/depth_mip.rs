//! The depth MIP (#15 §2): taps 16 px or more from the centre read a point-sampled copy of the
//! G-buffer, level ⌊log2 d⌋ − 3 (ao_common.glsl). The GPU equals its CPU twin with it, for every
//! technique and variant, in both layouts and from both tap sources (the G-buffer taps read the
//! levels through the rgba32f MIP, the compact taps through their depth chain); it changes
//! nothing where no tap reaches 16 px; and
//! only the plans that use it allocate it. (An open plane through it: tests/open_plane.rs.)

mod common;

use sepao::ao::is_covered;
use common::*;
use sepao::gpu::Frame;
use sepao::ao::plan::Plan;
use sepao::{AoParams, TapLayout, Variant};

/// At 128 × 96 with k = 11 and R = 4× the scene's suggestion, the world layout's far taps read
/// levels 1–3 (measured: 10 859, 6 911 and 1 392 of the 11 569 covered pixels reach each; 1 136
/// reach level 3 with the 2k line, whose quarter-pixel step rounds differently); at R = 16× every
/// level to 5 (11 569, 11 569, 10 859, 6 939 and 1 520); the pixel layout at k = 41 reaches 20 px,
/// level 1, everywhere. The test asks for 5 % of the covered pixels at the deepest level named
/// (the least measured, 9.8 %, halved). Each image also differs from the same variant's without the MIP:
/// the levels are read.
#[test]
fn the_depth_mip_matches_the_cpu_reference() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 128, 96).unwrap();
    for ((technique, variant), tap_depth) in configs().flat_map(|c| TAP_SOURCES.map(|t| (c, t))) {
        let main_forms = matches!(variant, Variant::Full | Variant::Separable);
        for (layout, size, scale, deepest) in [(TapLayout::World, 11, 4.0, 3), (TapLayout::World, 11, 16.0, 5), (TapLayout::Pixel, 41, 1.0, 1)] {
            if scale != 4.0 && !main_forms {
                continue;
            }
            // the G-buffer taps read the levels through the depth MIP, the r32f taps through the chain
            let params = AoParams { technique, variant, size, radius: scale * scene.suggested_radius, layout, depth_mip: true, tap_depth, ..AoParams::default() };
            let with = assert_matches_reference(&mut frame, &params);
            let covered = with.gbuffer.texels.iter().filter(|t| is_covered(t)).count();
            let reaching: Vec<usize> = (1..=5).map(|l| pixels_reaching_level(&with, &params, &frame, l)).collect();
            eprintln!("{technique} {variant} {layout} {tap_depth} taps R ×{scale}: of {covered} covered pixels, {reaching:?} reach levels 1–5");
            let deep = reaching[deepest as usize - 1];
            assert!(deep * 20 >= covered, "{technique} {variant} {layout}: only {deep} of {covered} pixels reach level {deepest}");
            let without = compare(&mut frame, &AoParams { depth_mip: false, ..params });
            let changed = with.gpu_raw.iter().zip(&without.gpu_raw).filter(|(a, b)| a != b).count();
            assert!(changed > 0, "{technique} {variant} {layout}: the depth MIP changed no pixel");
        }
    }
}

/// Where every tap lies within 16 px of its centre (R = half the suggestion, k = 5, at
/// 128 × 96), every tap reads the G-buffer itself: bit-equal images.
#[test]
fn without_far_taps_the_depth_mip_changes_nothing() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 128, 96).unwrap();
    for ((technique, variant), tap_depth) in configs().flat_map(|c| TAP_SOURCES.map(|t| (c, t))) {
        let params = AoParams { technique, variant, size: 5, radius: 0.5 * scene.suggested_radius, depth_mip: true, tap_depth, ..AoParams::default() };
        let with = compare(&mut frame, &params);
        assert_eq!(pixels_reaching_level(&with, &params, &frame, 1), 0, "{technique} {variant}: a tap reaches 16 px");
        let without = compare(&mut frame, &AoParams { depth_mip: false, ..params });
        for (i, (a, b)) in with.gpu.iter().zip(&without.gpu).enumerate() {
            assert_eq!(a.to_bits(), b.to_bits(), "{technique} {variant}: pixel {i}: {a} with the MIP, {b} without");
        }
    }
}

/// The MIP image is allocated by the first plan that uses it and counted in that plan's memory
/// alone: its five levels of rgba32f, of sides `depth_mip_base(n) >> (l - 1)`, hold about a third
/// of the G-buffer's bytes.
#[test]
fn only_plans_with_the_depth_mip_allocate_and_count_it() {
    let device = Gpu::new();
    let scene = default_scene();
    let (w, h) = (128, 96);
    let mut frame = Frame::ao_only(&device, &scene, w, h).unwrap();
    // the G-buffer taps: with compact ones the chain carries the MIP's levels (tests/perf_forms.rs)
    let plain = AoParams { radius: scene.suggested_radius, tap_depth: sepao::TapDepth::Gbuffer, ..AoParams::default() };
    let mip = AoParams { depth_mip: true, ..plain };
    let plan_of = |params: &AoParams| Plan::new(params, frame.intrinsics, w, h);
    let (plain_plan, mip_plan) = (plan_of(&plain), plan_of(&mip));
    frame.record_ao(&plain).unwrap();
    let before = frame.ao_memory_bytes(&plain_plan).unwrap();
    frame.record_ao(&mip).unwrap();
    let with = frame.ao_memory_bytes(&mip_plan).unwrap();
    assert_eq!(frame.ao_memory_bytes(&plain_plan).unwrap(), before, "the plan without the MIP counts it");
    // the levels' texels: 64×48, 32×24, 16×12, 8×6, 4×3 at 16 bytes
    let base = |n: u32| n.div_ceil(32) * 16;
    let texel_bytes: u64 = (0..5).map(|l| ((base(w) >> l) * (base(h) >> l)) as u64 * 16).sum();
    let extra = with - before;
    eprintln!("depth MIP: {extra} bytes allocated for {texel_bytes} bytes of texels (G-buffer {})", w * h * 16);
    // An allocation holds at least its texels; past them only the driver's alignment (measured
    // on lavapipe: 65 792 bytes for 65 472, 320 bytes of it), bounded here by a 4 KiB page a level.
    assert!(extra >= texel_bytes && extra <= texel_bytes + 5 * 4096, "the MIP takes {extra} bytes for {texel_bytes} bytes of texels");
}
