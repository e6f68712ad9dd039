//! Long work split into bands (#15 §4): `Frame::run_tiled` runs the AO passes in bands of
//! workgroup rows, each its own submission, sized so that none runs much past a budget (what a
//! desktop GPU's watchdog requires). The images are bit-equal to one submission's, whatever the
//! bands, and the progress reaches every row of every pass.

mod common;

use common::*;
use sepao::gpu::Frame;
use sepao::ao::PassId;
use sepao::scene::Effect;
use sepao::{AoParams, Technique, Variant};
use std::time::Duration;

#[test]
fn banded_frames_equal_one_submission_and_report_every_row() {
    let device = Gpu::new();
    let scene = default_scene();
    let effects = [Effect::Ao, Effect::Blur, Effect::Shading, Effect::Direct, Effect::Shadows];
    for (technique, variant, depth_mip) in [(Technique::Crytek, Variant::Separable, false), (Technique::Hbao, Variant::Full, true), (Technique::Gtao, Variant::SeparableNaive, false)] {
        let params = AoParams { technique, variant, size: 7, radius: scene.suggested_radius, depth_mip, ..AoParams::default() };
        let mut frame = Frame::new(&device, &scene, 200, 150, &effects, &params).unwrap();
        frame.record().unwrap();
        let whole = frame.run().unwrap();
        let one = frame.outputs().unwrap();
        let ao_passes: Vec<PassId> = whole.passes.iter().map(|p| p.pass).filter(|&p| p.is_ao() || p.is_blur()).collect();
        // A budget no band can meet: one row of workgroups a band. A generous one: the first
        // band is one row, the rest of the pass one more (a whole pass at this size takes a few
        // ms on lavapipe, 4 ms for the longest here, so 30 s leaves a margin of thousands).
        for (budget, what) in [(Duration::from_nanos(1), "one row a band"), (Duration::from_secs(30), "two bands a pass")] {
            let mut seen: Vec<(PassId, u32, u32)> = Vec::new();
            let banded = frame.run_tiled(budget, &mut |pass, done, rows| seen.push((pass, done, rows))).unwrap();
            let ids = |t: &sepao::gpu::FrameTimings| t.passes.iter().map(|p| p.pass).collect::<Vec<_>>();
            assert_eq!(ids(&banded), ids(&whole), "{what}: the same passes");
            let tiled = frame.outputs().unwrap();
            let label = format!("{technique} {variant}{} ({what})", if depth_mip { " + MIP" } else { "" });
            assert_eq!(tiled.ao, one.ao, "{label}: the banded AO differs");
            assert_eq!(tiled.final_rgba, one.final_rgba, "{label}: the banded shading differs");
            for &pass in &ao_passes {
                let bands: Vec<&(PassId, u32, u32)> = seen.iter().filter(|s| s.0 == pass).collect();
                let rows = bands.last().unwrap_or_else(|| panic!("{label}: no progress for {pass}")).2;
                assert_eq!(bands.last().unwrap().1, rows, "{label}: {pass} ended before its last row");
                assert!(bands.windows(2).all(|w| w[0].1 < w[1].1), "{label}: {pass} went backwards");
                if pass != PassId::DepthMip && pass != PassId::TapDepth {
                    // 150 rows at the device's workgroup height
                    let expected = if budget < Duration::from_millis(1) { rows as usize } else { 2.min(rows as usize) };
                    assert_eq!(bands.len(), expected, "{label}: {pass} ran in {} bands of {rows} rows", bands.len());
                }
            }
        }
    }
}
