//! Hard cases stay numerically stable: each case runs every technique and variant from both tap
//! sources, on the GPU
//! and in the CPU reference (which must agree as `common::assert_matches_reference` says), with validation on, and checks
//! every output image for NaN and infinity.

mod common;

use sepao::ao::is_covered;
use common::*;
use sepao::gpu::Frame;
use sepao::scene::{self, Scene};
use sepao::AoParams;

/// Every technique × variant of `scene` at `w × h`, from both tap sources: GPU = CPU, all
/// finite, AO within [0, 1]. Returns the comparisons, in `Technique::ALL × Variant::all_for ×
/// TAP_SOURCES` order.
fn run_all(device: &std::sync::Arc<sepao::vk::Device>, scene: &Scene, w: u32, h: u32, base: AoParams) -> Vec<(AoParams, Compared)> {
    let mut frame = Frame::ao_only(device, scene, w, h).unwrap();
    let mut out = Vec::new();
    for ((technique, variant), tap_depth) in configs().flat_map(|c| TAP_SOURCES.map(|t| (c, t))) {
        let params = AoParams { technique, variant, tap_depth, ..base };
        let c = assert_matches_reference(&mut frame, &params);
        for image in [&c.gpu, &c.gpu_raw, &c.cpu, &c.cpu_raw] {
            assert_all_finite(&format!("{} {technique} {variant}", scene.name), image);
            assert!(image.iter().all(|v| (-1e-6..=1.0 + 1e-6).contains(v)), "{} {technique} {variant}: AO out of [0, 1]", scene.name);
        }
        out.push((params, c));
    }
    out
}

/// The scene's radius, and a thickness (vb's) that is a world size too: half of R, so that it
/// scales with the scene as R does.
fn base(scene: &Scene) -> AoParams {
    AoParams { size: 9, radius: scene.suggested_radius, thickness: 0.5 * scene.suggested_radius, ..AoParams::default() }
}

#[test]
fn a_thin_object_leaves_no_halo_on_a_far_wall() {
    let device = Gpu::new();
    let scene = scene::thin_object_scene();
    let (w, h) = (96, 72);
    for (params, c) in run_all(&device, &scene, w, h, base(&scene)) {
        // The wall (world z = -4) lies beyond linear depth 6.5 in this view, the bracket
        // (|z| <= 0.8) within 6; the gap is at least 3.2 units (4 R), so no wall pixel may be
        // darkened, near the silhouette or not, and the bracket's crease must not be
        // transported onto the wall.
        let mut wall_pixels = 0;
        for (i, t) in c.gbuffer.texels.iter().enumerate() {
            if t[3] > 6.5 {
                wall_pixels += 1;
                assert!(c.gpu[i] >= 0.99, "{} {}: wall pixel ({}, {}) darkened to {}", params.technique, params.variant, i as u32 % w, i as u32 / w, c.gpu[i]);
            }
        }
        assert!(wall_pixels > (w * h / 3) as usize, "the wall should fill much of the view ({wall_pixels} pixels)");
        // The bracket's inner crease is occluded: the case is not vacuous.
        let near_min = c.gbuffer.texels.iter().zip(&c.gpu).filter(|(t, _)| is_covered(t) && t[3] < 6.0).map(|(_, a)| *a).fold(1.0f32, f32::min);
        assert!(near_min < 0.95, "{} {}: the bracket shows no occlusion ({near_min})", params.technique, params.variant);
    }
}

#[test]
fn background_is_unoccluded_and_darkens_nothing() {
    let device = Gpu::new();
    let scene = scene::floating_sphere_scene();
    for (params, c) in run_all(&device, &scene, 64, 48, base(&scene)) {
        let mut background = 0;
        for (i, t) in c.gbuffer.texels.iter().enumerate() {
            if t[3] == 0.0 {
                background += 1;
                assert_eq!(c.gpu[i], 1.0, "{} {}: background pixel {i}", params.technique, params.variant);
            }
        }
        assert!(background > 64 * 48 / 4, "the sphere must leave background around it");
        // A convex object alone has nothing to be occluded by, at its silhouette too.
        let min = c.gpu.iter().copied().fold(1.0f32, f32::min);
        assert!(min >= 0.99, "{} {}: a lone sphere darkened to {min}", params.technique, params.variant);
    }
}

/// Per-pixel agreement of two AO images of the same view: the largest difference and the
/// fraction of pixels that differ by more than 1e-4.
fn agreement(a: &[f32], b: &[f32]) -> (f32, f64) {
    let max = a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0f32, f32::max);
    let off = a.iter().zip(b).filter(|(x, y)| (*x - *y).abs() > 1e-4).count() as f64 / a.len() as f64;
    (max, off)
}

#[test]
fn scaling_the_scene_with_the_radius_keeps_the_image() {
    // Justification of the tolerance: the kernels' math is scale-invariant, so scaled images
    // differ by float rounding (measured here: at most 1.73e-6 over all 18 configurations from
    // both tap sources, at both scales) except where the quantised tap step s4 = int(4 · R f / (h z)) lands within an
    // ulp of a quarter-pixel boundary and rounds the other way: the taps of that pixel then move
    // by one pixel, which changes its AO by a few hundredths at most. So: every pixel within
    // 1e-4, except at most 0.1 % of pixels, and none off by 0.05 or more.
    let device = Gpu::new();
    let reference = scene::sphere_on_plane_scene();
    let images = |scene: &Scene| run_all(&device, scene, 64, 48, base(scene)).into_iter().map(|(_, c)| c.gpu).collect::<Vec<_>>();
    let original = images(&reference);
    for factor in [1e-3f32, 1e4] {
        let scaled = images(&reference.scaled(factor));
        for (i, (a, b)) in original.iter().zip(&scaled).enumerate() {
            let (max, off) = agreement(a, b);
            eprintln!("scale ×{factor}, config {i}: max diff {max:.2e}, {:.3}% of pixels off by > 1e-4", off * 100.0);
            assert!(max < 0.05 && off <= 0.001, "×{factor}, config {i}: max diff {max}, {:.2}% of pixels off", off * 100.0);
        }
    }
    // Near and far planes do not enter the AO (the G-buffer holds linear depth), only the
    // rasteriser's depth test: near 1e-4 and far 1e6 must give the same image.
    let mut extreme = reference.clone();
    extreme.camera.near = 1e-4;
    extreme.camera.far = 1e6;
    for (i, (a, b)) in original.iter().zip(&images(&extreme)).enumerate() {
        let (max, off) = agreement(a, b);
        eprintln!("near 1e-4 / far 1e6, config {i}: max diff {max:.2e}, {:.3}% of pixels off by > 1e-4", off * 100.0);
        assert!(max < 0.05 && off <= 0.001, "near 1e-4 / far 1e6, config {i}: max diff {max}, {:.2}% off", off * 100.0);
    }
}

#[test]
fn a_sub_pixel_radius_is_unoccluded_and_a_huge_one_stays_in_range() {
    let device = Gpu::new();
    let scene = scene::box_corner_scene();
    // R = 1e-4: the projected radius is far below a pixel, every tap falls on the centre.
    for (params, c) in run_all(&device, &scene, 48, 36, AoParams { radius: 1e-4, ..base(&scene) }) {
        let min = c.gpu.iter().copied().fold(1.0f32, f32::min);
        assert!(min >= 0.99, "{} {}: sub-pixel radius darkened to {min}", params.technique, params.variant);
    }
    // R = 1e3: the window is far larger than the screen; taps are clamped to the image (run_all
    // checks the result is finite, in [0, 1] and equal to the reference).
    run_all(&device, &scene, 48, 36, AoParams { radius: 1e3, ..base(&scene) });
}

#[test]
fn degenerate_triangles_and_zero_normals_give_finite_output() {
    let dir = Scratch::new("degenerate");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("degenerate.obj");
    // A floor with zero normals, a zero-area triangle, a needle, and a wall.
    std::fs::write(
        &path,
        "v -2 0 -2\nv 2 0 -2\nv 2 0 2\nv -2 0 2\nv 0 0 0\nv 0 0 0\nv 0 1 0\nv -2 2 -2\nv 2 2 -2\n\
         vn 0 0 0\n\
         f 1//1 3//1 2//1\nf 1//1 4//1 3//1\nf 5//1 6//1 5//1\nf 5//1 6//1 7//1\nf 1//1 2//1 9//1\nf 1//1 9//1 8//1\n",
    )
    .unwrap();
    let scene = Scene::load(path.to_str().unwrap()).unwrap();
    let device = Gpu::new();
    run_all(&device, &scene, 48, 36, AoParams { size: 7, radius: 0.5, ..AoParams::default() });
}

#[test]
fn inside_a_closed_box_ao_is_finite_and_in_range() {
    let device = Gpu::new();
    let scene = scene::closed_box_scene();
    for (params, c) in run_all(&device, &scene, 64, 48, base(&scene)) {
        assert!(c.gbuffer.texels.iter().all(|t| is_covered(t)), "inside the box every pixel sees a wall");
        // Not vacuous: the box's edges are occluded, clearly below the open plane's 0.99 (measured
        // with the default separable blur: 0.435–0.905 over every technique and variant and both
        // tap sources; single-axis lines that run along an edge read least).
        let min = c.gpu.iter().copied().fold(1.0f32, f32::min);
        eprintln!("closed box {} {}: min AO {min}", params.technique, params.variant);
        assert!(min < 0.95, "{} {}: the box's edges show no occlusion ({min})", params.technique, params.variant);
    }
}

#[test]
fn tiny_images_run_and_match_the_reference() {
    let device = Gpu::new();
    let scene = default_scene();
    for (w, h) in [(1, 1), (1, 7), (7, 1), (3, 2)] {
        run_all(&device, &scene, w, h, base(&scene));
    }
}
