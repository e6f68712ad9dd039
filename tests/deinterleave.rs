//! `--deinterleave` (#31): every pixel's taps on its own layer of the m × m pattern, read from the
//! compact depth image split into its m² layers. GPU = CPU for every technique × variant, from
//! both compact formats, at a size the pattern does not divide (the layers padded), for m = 2, 4
//! and 8; with m = 1 (one layer: the image itself) the AO equals the interleaved AO bit for bit;
//! the open plane stays open; the options it cannot serve are clear errors.

mod common;

use common::*;
use sepao::gpu::Frame;
use sepao::scene::plane_scene;
use sepao::{AoParams, AoScale, TapDepth, TapLayout};

/// Every technique × variant deinterleaved, r32f and r16f in the world layout and r32f in the
/// pixel layout, on the default scene at 97 × 71 (4 divides neither side: the layers' tiles are
/// 25 × 18 and the last ones partly past the image), then the default cross forms at m = 2 and 8,
/// and at half resolution.
#[test]
fn deinterleaved_taps_match_the_cpu_twin_for_every_technique_and_variant() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 97, 71).unwrap();
    for (technique, variant) in configs() {
        for (tap_depth, layout) in [(TapDepth::R32f, TapLayout::World), (TapDepth::R16f, TapLayout::World), (TapDepth::R32f, TapLayout::Pixel)] {
            let params = AoParams { technique, variant, size: 7, radius: scene.suggested_radius, deinterleave: true, tap_depth, layout, ..AoParams::default() };
            assert_matches_reference(&mut frame, &params);
        }
    }
    for technique in sepao::Technique::ALL {
        let variant = if technique.weighted_sums() { sepao::Variant::SeparablePolar } else { sepao::Variant::SeparableNaive };
        for pattern in [2, 8] {
            assert_matches_reference(&mut frame, &AoParams { technique, variant, size: 9, radius: scene.suggested_radius, deinterleave: true, pattern, ..AoParams::default() });
        }
        assert_matches_reference(&mut frame, &AoParams { technique, variant, size: 9, radius: scene.suggested_radius, deinterleave: true, ao_scale: AoScale::Half, ..AoParams::default() });
    }
}

/// With a 1 × 1 pattern there is one layer, the image itself: the deinterleaved AO is the
/// interleaved AO bit for bit (raw and blurred), every technique × variant.
#[test]
fn one_layer_is_the_interleaved_image_bit_for_bit() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 64, 48).unwrap();
    let run = |frame: &mut Frame, params: &AoParams| {
        frame.record_ao(params).unwrap();
        frame.run().unwrap();
        (frame.read_ao_raw().unwrap(), frame.read_ao().unwrap())
    };
    for (technique, variant) in configs() {
        let interleaved = AoParams { technique, variant, size: 7, radius: scene.suggested_radius, pattern: 1, ..AoParams::default() };
        let (raw, ao) = run(&mut frame, &interleaved);
        let (raw_d, ao_d) = run(&mut frame, &AoParams { deinterleave: true, ..interleaved });
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&raw), bits(&raw_d), "{technique} {variant}: the unblurred AO differs");
        assert_eq!(bits(&ao), bits(&ao_d), "{technique} {variant}: the blurred AO differs");
    }
}

/// The open plane stays unoccluded with deinterleaved taps (AO ≥ 0.99, GPU and CPU, raw and
/// blurred), face-on to grazing, every technique × variant.
#[test]
fn an_open_plane_stays_open_with_deinterleaved_taps() {
    let device = Gpu::new();
    for angle in [0.0, 60.0, 85.0] {
        let scene = plane_scene(angle);
        let mut frame = Frame::ao_only(&device, &scene, 64, 48).unwrap();
        for (technique, variant) in configs() {
            let params = AoParams { technique, variant, size: 9, radius: 0.5, deinterleave: true, ..AoParams::default() };
            let c = compare(&mut frame, &params);
            for (image, values) in [("gpu", &c.gpu), ("cpu", &c.cpu), ("gpu raw", &c.gpu_raw), ("cpu raw", &c.cpu_raw)] {
                assert_all_finite(image, values);
                let min = values.iter().copied().fold(f32::INFINITY, f32::min);
                assert!(min >= 0.99, "{angle}° {technique} {variant} {image}: AO {min}");
            }
        }
    }
}

/// What deinterleaving cannot serve is a clear error naming the flags: the G-buffer's taps (the
/// layers are a compact image's) and the depth MIP (none per layer); a scene file's too.
#[test]
fn deinterleave_refuses_what_it_cannot_serve() {
    let scratch = Scratch::new("deinterleave-cli");
    let out = scratch.join("out");
    let out = out.to_str().unwrap();
    for (args, says) in [
        (vec!["render", "--deinterleave", "--tap-depth", "gbuffer", "--out", out], ["--deinterleave", "--tap-depth gbuffer"]),
        (vec!["render", "--deinterleave", "--depth-mip", "--out", out], ["--deinterleave", "--depth-mip"]),
    ] {
        let output = sepao(&args);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success() && !stderr.contains("panicked"), "{args:?}: {stderr}");
        for s in says {
            assert!(stderr.contains(s), "{args:?}: stderr does not say {s:?}:\n{stderr}");
        }
    }
    assert!(!std::path::Path::new(out).join("ao.png").exists(), "a refused render wrote an image");
}
