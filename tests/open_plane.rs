//! An open flat plane is unoccluded (AO ≥ 0.99 at every pixel, GPU and CPU reference, raw and
//! blurred), face-on to grazing, for every technique and variant: in both tap layouts, through
//! the depth MIP with taps that reach it, and at frames of the per-frame rotation of the
//! interleaved frames. The one open-plane test of the suite.

mod common;

use sepao::ao::is_covered;
use common::*;
use sepao::gpu::Frame;
use sepao::scene::plane_scene;
use sepao::{AoParams, TapLayout, Technique, Variant};

/// One family of open-plane cases: the angles it tilts the plane to, and the parameters it
/// varies from the base.
struct Case {
    angles: &'static [f32],
    layouts: &'static [TapLayout],
    radius: f32,
    depth_mip: bool,
    /// Frames of the per-frame rotation of the interleaved frames.
    frame_indices: &'static [u32],
}

const CASES: [Case; 3] = [
    // R = 0.5 keeps every tap in the plane's view at 64×48; 89° is the steepest the plane still
    // covers half the image at.
    Case { angles: &[0.0, 30.0, 60.0, 75.0, 85.0, 89.0], layouts: &TapLayout::ALL, radius: 0.5, depth_mip: false, frame_indices: &[0] },
    // R = 4 takes the far taps past 16 px into the MIP's coarse levels, which hold real points of
    // the plane (point samples, not averages), so the plane stays open through them.
    Case { angles: &[0.0, 60.0, 85.0], layouts: &[TapLayout::World], radius: 4.0, depth_mip: true, frame_indices: &[0] },
    // Every frame of a sequence turns the frame table; the plane stays open whichever way the
    // taps point: the first frames, later ones and the sequence's last.
    Case { angles: &[0.0, 60.0, 85.0], layouts: &[TapLayout::World], radius: 0.5, depth_mip: false, frame_indices: &[1, 2, 3, 5, 8, 13, 64, 4180] },
];

#[test]
fn an_open_plane_reads_unoccluded_from_face_on_to_grazing() {
    let device = Gpu::new();
    let (w, h) = (64, 48);
    for case in &CASES {
        for &angle in case.angles {
            let scene = plane_scene(angle);
            let mut frame = Frame::ao_only(&device, &scene, w, h).unwrap();
            for technique in Technique::ALL {
                for ((variant, &layout), &frame_index) in Variant::all_for(technique).flat_map(|v| case.layouts.iter().map(move |l| (v, l))).flat_map(|c| case.frame_indices.iter().map(move |i| (c, i))) {
                    let params = AoParams { technique, variant, size: 9, radius: case.radius, layout, depth_mip: case.depth_mip, frame_index, ..AoParams::default() };
                    let what = format!("{angle}° {technique} {variant} {layout}{} frame {frame_index}", if case.depth_mip { " MIP" } else { "" });
                    let c = compare(&mut frame, &params);
                    let covered = c.gbuffer.texels.iter().filter(|t| is_covered(t)).count();
                    assert!(covered > (w * h / 2) as usize, "{what}: the plane covers only {covered} pixels");
                    if case.depth_mip {
                        assert!(pixels_reaching_level(&c, &params, &frame, 1) > 0, "{what}: no tap reaches the MIP");
                    }
                    for (image_name, image) in [("gpu", &c.gpu), ("cpu", &c.cpu), ("gpu raw", &c.gpu_raw), ("cpu raw", &c.cpu_raw)] {
                        assert_all_finite(image_name, image);
                        let (i, min) = image.iter().copied().enumerate().fold((0, f32::INFINITY), |a, (i, v)| if v < a.1 { (i, v) } else { a });
                        assert!(min >= 0.99, "{what} {image_name}: AO {min} at pixel {i}");
                    }
                }
            }
        }
    }
}
