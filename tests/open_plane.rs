//! An open flat plane is unoccluded (AO ≥ 0.99 at every pixel), face-on to grazing, for every
//! technique and variant, in both tap layouts, on the GPU and in the CPU reference.

mod common;

use common::*;
use sepao::gpu::Frame;
use sepao::scene::plane_scene;
use sepao::{AoParams, TapLayout, Technique, Variant};

#[test]
fn an_open_plane_reads_unoccluded_from_face_on_to_grazing() {
    let (device, log) = validated_device();
    for angle in [0.0, 30.0, 60.0, 75.0, 85.0] {
        let scene = plane_scene(angle);
        let mut frame = Frame::ao_only(&device, &scene, 64, 48).unwrap();
        for technique in Technique::ALL {
            for (variant, layout) in Variant::all_for(technique).flat_map(|v| TapLayout::ALL.map(|l| (v, l))) {
                let params = AoParams { technique, variant, size: 9, radius: 0.5, layout, ..AoParams::default() };
                let c = compare(&mut frame, &params);
                let covered = c.gbuffer.texels.iter().filter(|t| t[3] > 0.0).count();
                assert!(covered > 64 * 48 / 2, "{angle}°: the plane covers only {covered} pixels");
                for (what, image) in [("gpu", &c.gpu), ("cpu", &c.cpu), ("gpu raw", &c.gpu_raw), ("cpu raw", &c.cpu_raw)] {
                    assert_all_finite(what, image);
                    let (i, min) = image.iter().copied().enumerate().fold((0, f32::INFINITY), |a, (i, v)| if v < a.1 { (i, v) } else { a });
                    assert!(min >= 0.99, "{angle}° {technique} {variant} {layout} {what}: AO {min} at pixel {i}");
                }
            }
        }
    }
    finish(device, log);
}
