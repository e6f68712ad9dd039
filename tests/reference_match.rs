//! The GPU kernels equal their CPU reference (same G-buffer, same plan): every pixel within
//! `common::pixel_tolerance` (1e-6; 3e-5 for GTAO), but for a budget of quarter-pixel step flips,
//! with the taps read from either source (`common::TAP_SOURCES`).

mod common;

use common::*;
use sepao::gpu::Frame;
use sepao::scene::Scene;
use sepao::{AoParams, Technique, Variant};

#[test]
fn every_technique_and_variant_matches_the_cpu_reference_on_the_default_scene() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 96, 72).unwrap();
    for ((technique, variant), tap_depth) in configs().flat_map(|c| TAP_SOURCES.map(|t| (c, t))) {
        let params = AoParams { technique, variant, size: 7, radius: scene.suggested_radius, tap_depth, ..AoParams::default() };
        let c = assert_matches_reference(&mut frame, &params);
        // The comparison means something only if there is occlusion to get right.
        let darkest = c.cpu.iter().copied().fold(1.0f32, f32::min);
        assert!(darkest < 0.9, "{technique} {variant}: no occlusion in the default scene (min AO {darkest})");
    }
}

#[test]
fn an_obj_written_by_the_test_matches_the_cpu_reference() {
    // A box standing on a floor, with no normals in the file (they are computed).
    let dir = Scratch::new("test-obj");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("box_on_floor.obj");
    let mut obj = String::from("# floor\nv -4 0 -4\nv 4 0 -4\nv 4 0 4\nv -4 0 4\nf 1 3 2\nf 1 4 3\n");
    let corners = [(-1., 0., -1.), (1., 0., -1.), (1., 0., 1.), (-1., 0., 1.), (-1., 1.5, -1.), (1., 1.5, -1.), (1., 1.5, 1.), (-1., 1.5, 1.)];
    for (x, y, z) in corners {
        obj += &format!("v {x} {y} {z}\n");
    }
    for f in ["5 6 7 8", "5 9 10 6", "6 10 11 7", "7 11 12 8", "8 12 9 5", "9 12 11 10"] {
        obj += "f";
        for i in f.split(' ') {
            obj += &format!(" {i}");
        }
        obj += "\n";
    }
    std::fs::write(&path, obj).unwrap();
    let scene = Scene::load(path.to_str().unwrap()).unwrap();
    assert_eq!(scene.mesh.triangle_count(), 2 + 6 * 2);

    let device = Gpu::new();
    let mut frame = Frame::ao_only(&device, &scene, 80, 60).unwrap();
    for (variant, tap_depth) in [Variant::Full, Variant::Separable].into_iter().flat_map(|v| TAP_SOURCES.map(|t| (v, t))) {
        let params = AoParams { technique: Technique::Crytek, variant, size: 9, radius: 0.8, tap_depth, ..AoParams::default() };
        let c = assert_matches_reference(&mut frame, &params);
        assert!(c.cpu.iter().any(|&a| a < 0.9), "{variant}: the box casts no contact occlusion");
    }

}

#[test]
fn odd_resolutions_and_extreme_sizes_match_the_cpu_reference() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 257, 131).unwrap();
    for technique in Technique::ALL {
        for (variant, size) in [(Variant::Full, 3), (Variant::Separable, 3), (Variant::Separable, 63), (Variant::SingleAxis2k, 63)] {
            for tap_depth in TAP_SOURCES {
                let params = AoParams { technique, variant, size, radius: scene.suggested_radius, tap_depth, ..AoParams::default() };
                assert_matches_reference(&mut frame, &params);
            }
        }
    }
    drop(frame);
    // The full form at k = 63 (3969 taps a pixel) on a smaller image, to keep the suite short.
    let mut frame = Frame::ao_only(&device, &scene, 67, 37).unwrap();
    for (technique, tap_depth) in Technique::ALL.into_iter().flat_map(|t| TAP_SOURCES.map(|s| (t, s))) {
        let params = AoParams { technique, variant: Variant::Full, size: 63, radius: scene.suggested_radius, tap_depth, ..AoParams::default() };
        assert_matches_reference(&mut frame, &params);
    }
}
