//! The floor twins (#15 §3): each AO kernel built with `ESTIMATOR_FLOOR` keeps its technique's
//! layout and fetches the same taps at the same positions, with only a sum per tap
//! (glsl/include/estimator_floor.glsl). Its GPU output equals the CPU twin's, whose floor
//! estimator walks the taps through the very code the real estimators use, so a floor that
//! fetched other taps — or fewer — would read other depths and fail; and the output varies over
//! the image, so it is not a constant that could match by accident.

mod common;

use common::*;
use sepao::cpu::run_plan;
use sepao::gpu::Frame;
use sepao::ao::plan::Plan;
use sepao::{AoParams, TapLayout, Technique};

fn compare_floor(frame: &mut Frame, params: &AoParams) -> (Vec<f32>, Vec<f32>) {
    let plan = Plan::new(params, frame.intrinsics, frame.width, frame.height).floor_twin();
    frame.record_plan(plan.clone()).expect("record the floor twin");
    frame.run().expect("run");
    let gbuffer = frame.read_gbuffer().expect("read gbuffer");
    let gpu = frame.read_ao_raw().expect("read ao raw");
    let cpu = run_plan(&gbuffer, &plan).ao_raw;
    (gpu, cpu)
}

#[test]
fn floor_twins_fetch_the_taps_of_their_passes() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 96, 72).unwrap();
    for (technique, variant) in configs() {
        for (layout, depth_mip) in [(TapLayout::World, false), (TapLayout::Pixel, false), (TapLayout::World, true)] {
            let radius = if depth_mip { 4.0 * scene.suggested_radius } else { scene.suggested_radius };
            let params = AoParams { technique, variant, size: 9, radius, layout, depth_mip, blur: false, ..AoParams::default() };
            let (gpu, cpu) = compare_floor(&mut frame, &params);
            assert_all_finite("gpu floor", &gpu);
            let (worst, at) = max_abs_diff(&gpu, &cpu, frame.width);
            let label = format!("{technique} {variant} {layout}{}", if depth_mip { " + MIP" } else { "" });
            let distinct: std::collections::BTreeSet<u32> = gpu.iter().map(|v| v.to_bits()).collect();
            eprintln!("{label}: floor GPU - CPU max {worst:.2e}, {} distinct values", distinct.len());
            // the suite's GPU = CPU bound for sums of taps (tests/common), whatever the
            // technique: a floor's arithmetic is a sum; the floors measured at most 6e-8
            assert!(worst <= pixel_tolerance(Technique::Crytek), "{label}: the floor twin's GPU and CPU differ by {worst} at {at:?}");
            // measured: at least 4 184 distinct values over the 6 912 pixels (the rest are
            // background, 1); the test asks for half that
            assert!(distinct.len() >= 2092, "{label}: the floor twin's output takes only {} values", distinct.len());
        }
    }
}
