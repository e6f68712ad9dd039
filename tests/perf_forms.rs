//! The forms of #24 against what they replace and against their CPU twins: taps that read a
//! compact depth chain (r32f: the G-buffer taps' AO bit for bit; r16f: its CPU twin), the cross
//! in one pass (its CPU twin, and the two-pass form within the suite's float tolerance), and the
//! separable and box blurs (their CPU twins).

mod common;

use common::*;
use sepao::ao::plan::Plan;
use sepao::cpu::run_plan;
use sepao::gpu::Frame;
use sepao::{AoParams, BlurKind, TapDepth, TapLayout, Technique, Variant};

/// Raw and final AO of `params` on the GPU.
fn render(frame: &mut Frame, params: &AoParams) -> (Vec<f32>, Vec<f32>) {
    frame.record_ao(params).expect("record");
    frame.run().expect("run");
    (frame.read_ao_raw().expect("read raw"), frame.read_ao().expect("read ao"))
}

/// The settings each comparison runs at: the world layout, the pixel layout, and the world
/// layout with the depth MIP at 4× the radius (so taps reach its levels).
fn settings(suggested: f32) -> [(TapLayout, bool, f32); 3] {
    [(TapLayout::World, false, suggested), (TapLayout::Pixel, false, suggested), (TapLayout::World, true, 4.0 * suggested)]
}

#[test]
fn r32f_taps_give_the_g_buffer_taps_ao_bit_for_bit() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 96, 72).unwrap();
    for (technique, variant) in configs() {
        for (layout, depth_mip, radius) in settings(scene.suggested_radius) {
            // the G-buffer taps, named: the default is r32f, which this test compares them with
            let base = AoParams { technique, variant, size: 9, radius, layout, depth_mip, tap_depth: TapDepth::Gbuffer, ..AoParams::default() };
            let label = format!("{technique} {variant} {layout}{}", if depth_mip { " + MIP" } else { "" });
            let (raw, ao) = render(&mut frame, &base);
            let compact = AoParams { tap_depth: TapDepth::R32f, ..base };
            // not vacuous: the r32f plan reads its taps from the chain its own pass writes
            let plan = Plan::new(&compact, frame.intrinsics, frame.width, frame.height);
            assert_eq!(plan.passes.first().map(|p| p.id), Some(sepao::ao::PassId::TapDepth), "{label}: no tap depth pass");
            let (compact_raw, compact_ao) = render(&mut frame, &compact);
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            let differ = raw.iter().zip(&compact_raw).filter(|(a, b)| a.to_bits() != b.to_bits()).count();
            assert_eq!(differ, 0, "{label}: {differ} raw AO pixels differ with r32f taps");
            assert_eq!(bits(&ao), bits(&compact_ao), "{label}: the blurred AO differs with r32f taps");
            assert!(raw.iter().any(|&a| a < 0.95), "{label}: no occlusion to compare");
        }
    }
}

#[test]
fn r16f_taps_and_compact_floors_match_their_cpu_twins() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 96, 72).unwrap();
    for (technique, variant) in configs() {
        for (layout, depth_mip, radius) in settings(scene.suggested_radius) {
            let params = AoParams { technique, variant, size: 9, radius, layout, depth_mip, tap_depth: TapDepth::R16f, ..AoParams::default() };
            let c = assert_matches_reference(&mut frame, &params);
            // half-float depths do move the AO (how far, docs/findings.md measures: up to 0.89 at
            // a pixel here, HBAO's full form, whose near taps' elevations the rounding lifts)
            let (exact, _) = render(&mut frame, &AoParams { tap_depth: TapDepth::Gbuffer, ..params });
            let (worst, _) = max_abs_diff(&c.gpu_raw, &exact, frame.width);
            assert!(worst > 0.0, "{technique} {variant} {layout}: r16f taps give the exact depths' AO: was the chain read?");
            // the floor twins read what the taps read: here a depth and no normal
            for tap_depth in [TapDepth::R32f, TapDepth::R16f] {
                let plan = Plan::new(&AoParams { tap_depth, blur: false, ..params }, frame.intrinsics, frame.width, frame.height).floor_twin();
                frame.record_plan(plan.clone()).unwrap();
                frame.run().unwrap();
                let gpu = frame.read_ao_raw().unwrap();
                let cpu = run_plan(&frame.read_gbuffer().unwrap(), &plan).ao_raw;
                let (worst, at) = max_abs_diff(&gpu, &cpu, frame.width);
                assert!(worst <= pixel_tolerance(Technique::Crytek), "{technique} {variant} {tap_depth} floor: GPU and CPU differ by {worst} at {at:?}");
            }
        }
    }
}

#[test]
fn the_one_pass_cross_equals_the_two_pass_cross() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 96, 72).unwrap();
    for technique in Technique::ALL {
        for variant in [Variant::SeparableNaive, Variant::SeparablePolar].into_iter().filter(|v| v.applies_to(technique)) {
            for (layout, depth_mip, radius) in settings(scene.suggested_radius) {
                for tap_depth in [TapDepth::Gbuffer, TapDepth::R32f] {
                    let one = AoParams { technique, variant, size: 9, radius, layout, depth_mip, tap_depth, ..AoParams::default() };
                    let label = format!("{technique} {variant} {layout}{} taps {tap_depth}", if depth_mip { " + MIP" } else { "" });
                    let c = assert_matches_reference(&mut frame, &one);
                    let (two_raw, _) = render(&mut frame, &AoParams { two_pass_cross: true, ..one });
                    let (worst, at) = max_abs_diff(&c.gpu_raw, &two_raw, frame.width);
                    eprintln!("{label}: one pass - two passes max {worst:.2e}");
                    // the same sums in the same order: within the suite's GPU = CPU bound
                    assert!(worst <= pixel_tolerance(technique), "{label}: one pass and two differ by {worst} at {at:?}");
                }
            }
        }
    }
}

#[test]
fn the_separable_and_box_blurs_match_their_cpu_twins() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 96, 72).unwrap();
    for (technique, variant) in [(Technique::Crytek, Variant::SeparablePolar), (Technique::Hbao, Variant::SeparableNaive), (Technique::Gtao, Variant::Full)] {
        for pattern in [4, 2, 1] {
            let bilateral = AoParams { technique, variant, size: 9, radius: scene.suggested_radius, pattern, blur_kind: BlurKind::Bilateral, ..AoParams::default() };
            let (_, reference) = render(&mut frame, &bilateral);
            for blur_kind in [BlurKind::Separable, BlurKind::Box] {
                let params = AoParams { blur_kind, ..bilateral };
                let c = assert_matches_reference(&mut frame, &params);
                // a 1×1 pattern has a one-pixel window: every blur is then the identity
                let (worst, _) = max_abs_diff(&c.gpu, &reference, frame.width);
                let label = format!("{technique} {variant} m = {pattern} {blur_kind}");
                eprintln!("{label}: against the bilateral blur, max {worst:.2e}");
                if pattern == 1 {
                    assert!(worst <= 1e-6, "{label}: a one-pixel window changes the AO by {worst}");
                } else {
                    assert!(worst > 1e-4, "{label}: the same image as the bilateral blur");
                }
            }
        }
    }
}
