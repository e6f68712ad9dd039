//! The bent normal (issue #33): the cosine-weighted mean unoccluded direction beside the AO,
//! GTAO's in every variant (glsl/include/bent.glsl), the mesh truth's from its rays, and the
//! shading that looks the sky up along it with the multi-bounce fit.
//!
//! - GPU = CPU twin for every variant and blur, and for the shading's ambient term;
//! - an open plane's bent normal is its normal, every variant (the GPU's within the half-float
//!   image's rounding; the twin's maths within 1e-4 is `src/cpu/mod.rs`'s unit test);
//! - next to an infinite wall the bent normal tilts away from it by the angle integrated here in
//!   closed form: the mesh truth and GTAO's `full` at k = 41 reach it;
//! - a mirrored scene's bent normal is the mirror image of the bent normal, x negated;
//! - a frame whose effects do not ask for it allocates and runs nothing for it;
//! - bad input is a clear error.

mod common;

use common::*;
use glam::{Mat4, Vec3};
use sepao::ao::plan::{PassImage, Plan};
use sepao::cpu::truth::{ray_traced_ao, TruthParams};
use sepao::cpu::{run_plan, GBuffer};
use sepao::gpu::{AmbientLookup, Frame};
use sepao::scene::{self, grid, Camera, Effect, Scene};
use sepao::{AoParams, BlurKind, Technique, Variant};

/// A half float's spacing at [0.5, 1): a unit vector's largest components are stored to this.
const HALF_ULP: f32 = 1.0 / 2048.0;

/// The bent normal of `params` on the GPU (blurred where it blurs) and the CPU twin's.
fn gpu_and_cpu_bent(frame: &mut Frame, params: &AoParams) -> (Vec<Vec3>, Vec<Vec3>, GBuffer) {
    let (gpu, cpu, gbuffer, _) = gpu_and_cpu(frame, params);
    (gpu, cpu, gbuffer)
}

/// [`gpu_and_cpu_bent`], and the unblurred AO of both sides.
fn gpu_and_cpu(frame: &mut Frame, params: &AoParams) -> (Vec<Vec3>, Vec<Vec3>, GBuffer, (Vec<f32>, Vec<f32>)) {
    frame.record_ao(params).expect("record");
    frame.run().expect("run");
    let gbuffer = frame.read_gbuffer().expect("gbuffer");
    let gpu = frame.read_bent().expect("bent");
    let plan = Plan::new(params, frame.intrinsics, frame.width, frame.height);
    let reference = run_plan(&gbuffer, &plan);
    let cpu = reference.bent().expect("the twin's bent normal").to_vec();
    let ao = (frame.read_ao_raw().expect("ao raw"), reference.ao_raw.clone());
    (gpu, cpu, gbuffer, ao)
}

/// The largest component difference between two bent normal images, and where.
fn max_component_diff(a: &[Vec3], b: &[Vec3]) -> (f32, usize) {
    a.iter().zip(b).enumerate().map(|(i, (x, y))| ((*x - *y).abs().max_element(), i)).fold((0.0, 0), |m, d| if d.0 > m.0 { d } else { m })
}

/// The techniques with a bent normal, and each one's variants.
fn with_bent() -> impl Iterator<Item = (Technique, Variant)> {
    Technique::ALL.into_iter().filter(|t| t.kind().bent_normal).flat_map(|t| Variant::all_for(t).map(move |v| (t, v)))
}

/// GPU = CPU for the bent normal of every GTAO and vb variant, unblurred and through each blur,
/// the cross in one pass and two, the star through the depth MIP, deinterleaved taps. Both sides
/// compute the same float maths (no inverse trigonometry in it: slice.glsl's closed form); the
/// GPU's rgba16f images hold it rounded by the device's own conversion (Vulkan lets it round to
/// nearest or towards zero; the twin keeps the float). Bound: one half-float step (4.9e-4 at
/// [0.5, 1)) unblurred, two through a blur (its inputs were rounded too), and nothing beyond for
/// GTAO; for vb beyond only where a sector of its mask ends on the other side of its rounding on
/// the two sides — then the AO differs too (`common::pixel_tolerance` says why and allows
/// [`STEP_FLIP_BUDGET`] of the pixels): unblurred such a pixel's AO must differ beyond its own
/// tolerance, blurred (the blur spreads a flip to its window) at most the budget's pixels,
/// within [`STEP_FLIP_MAX`]. Measured (default scene, 128 × 96, k = 9): at most 4.9e-4 unblurred
/// and 7.8e-4 blurred, beside the one flip, vb `full` unblurred, 3.3e-3 apart (its AO 2.7e-3).
#[test]
fn every_variants_bent_normal_matches_the_cpu_twin() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut frame = Frame::ao_only(&device, &scene, 128, 96).unwrap();
    let base = AoParams { size: 9, radius: scene.suggested_radius, bent_normals: true, ..AoParams::default() };
    let mut cases: Vec<(String, AoParams)> = Vec::new();
    for (technique, variant) in with_bent() {
        cases.push((format!("{technique} {variant} unblurred"), AoParams { technique, variant, blur: false, ..base }));
        for blur_kind in BlurKind::ALL {
            cases.push((format!("{technique} {variant} {blur_kind} blur"), AoParams { technique, variant, blur_kind, ..base }));
        }
    }
    for technique in [Technique::Gtao, Technique::Vb] {
        cases.push((format!("{technique} cross-naive in two passes"), AoParams { technique, variant: Variant::SeparableNaive, two_pass_cross: true, ..base }));
        cases.push((format!("{technique} full through the depth MIP"), AoParams { technique, variant: Variant::Full, depth_mip: true, radius: 4.0 * base.radius, ..base }));
        cases.push((format!("{technique} cross-naive deinterleaved"), AoParams { technique, variant: Variant::SeparableNaive, deinterleave: true, blur: false, ..base }));
    }
    let mut worst_of_all = [0.0f32; 2];
    for (what, params) in cases {
        let (gpu, cpu, gbuffer, (gpu_ao, cpu_ao)) = gpu_and_cpu(&mut frame, &params);
        let (worst, at) = max_component_diff(&gpu, &cpu);
        let steps = if params.blur { 2.0 } else { 1.0 };
        let bound = steps * HALF_ULP + 1e-6;
        let beyond: Vec<usize> = (0..gpu.len()).filter(|&i| (gpu[i] - cpu[i]).abs().max_element() > bound).collect();
        eprintln!("{what}: GPU - CPU max {worst:.2e} at pixel {at}, {} pixel(s) beyond {steps} half-float step(s)", beyond.len());
        if beyond.is_empty() {
            let slot = &mut worst_of_all[params.blur as usize];
            *slot = slot.max(worst);
        }
        let budget = if params.technique == Technique::Vb { STEP_FLIP_BUDGET * gpu.len() as f64 } else { 0.0 };
        assert!(beyond.len() as f64 <= budget && worst <= STEP_FLIP_MAX, "{what}: the bent normals differ by {worst} at pixel {at}: {} against {}", gpu[at], cpu[at]);
        if !params.blur {
            let tolerance = pixel_tolerance(params.technique);
            for &i in &beyond {
                assert!((gpu_ao[i] - cpu_ao[i]).abs() > tolerance, "{what}: pixel {i}'s bent normals differ by {:.2e} where its AO agrees ({} against {})", (gpu[i] - cpu[i]).abs().max_element(), gpu_ao[i], cpu_ao[i]);
            }
        }
        // unit vectors where there is geometry, zero on background
        for (i, (b, t)) in gpu.iter().zip(&gbuffer.texels).enumerate() {
            if is_covered(t) {
                assert!((b.length() - 1.0).abs() < 2e-3, "{what}: pixel {i}: |B| = {}", b.length());
            } else {
                assert_eq!(*b, Vec3::ZERO, "{what}: background pixel {i}");
            }
        }
    }
    eprintln!("largest GPU - CPU difference: {:.2e} unblurred, {:.2e} blurred (beside the flips)", worst_of_all[0], worst_of_all[1]);
}

/// An open plane, face-on to grazing: nothing occludes, so every direction of the hemisphere is
/// open and the bent normal is the shading normal, in every variant and through the blur. The
/// GPU's image holds half floats: each component within one step of the normal's (4.9e-4, the
/// rounding, whichever way the device rounds); the twin's float within 1e-4.
#[test]
fn an_open_planes_bent_normal_is_its_normal() {
    let device = Gpu::new();
    for angle in [0.0f32, 30.0, 60.0, 85.0] {
        let scene = scene::plane_scene(angle);
        let mut frame = Frame::ao_only(&device, &scene, 64, 48).unwrap();
        for (technique, variant) in with_bent() {
            for blur in [false, true] {
                let params = AoParams { technique, variant, size: 9, radius: 0.5, blur, bent_normals: true, ..AoParams::default() };
                let (gpu, cpu, gbuffer) = gpu_and_cpu_bent(&mut frame, &params);
                let mut worst = (0.0f32, 0usize);
                for (i, t) in gbuffer.texels.iter().enumerate().filter(|(_, t)| is_covered(t)) {
                    let n = Vec3::new(t[0], t[1], t[2]);
                    let d = (gpu[i] - n).abs().max_element();
                    if d > worst.0 {
                        worst = (d, i);
                    }
                    assert!((cpu[i] - n).abs().max_element() < 1e-4, "{angle}° {technique} {variant}: the twin's bent normal {} against n {n}", cpu[i]);
                }
                eprintln!("{angle}° {technique} {variant} blur {blur}: |B - n| max {:.2e} (pixel {})", worst.0, worst.1);
                assert!(worst.0 <= HALF_ULP + 1e-6, "{angle}° {technique} {variant} blur {blur}: the bent normal is {:.2e} off the normal at pixel {}", worst.0, worst.1);
            }
        }
    }
}

/// The bent normal over a floor beside a wall at distance δR (the wall blocks every ray that
/// meets it within R), by symmetry in the plane of the floor's normal y and the wall's
/// direction x. With u = ω·x and ψ the angle around x (dω = du dψ), the blocked directions are
/// u ≥ δ and ω·y = sqrt(1 - u²) cos ψ ≥ 0, and the cosine-weighted sums over them are
///     ∫ (ω·x)(ω·y) dω = 2 ∫_δ^1 u sqrt(1 - u²) du = (2/3) (1 - δ²)^{3/2},
///     ∫ (ω·y)² dω = (π/2) ∫_δ^1 (1 - u²) du = (π/2) ((1 - δ) - (1 - δ³)/3),
/// against the open hemisphere's (0, 2π/3): the bent normal tilts away from the wall by
///     τ(δ) = atan( (2/3) (1 - δ²)^{3/2} / (2π/3 - (π/2)((1 - δ) - (1 - δ³)/3)) ).
/// (Its visibility is [`wall_occlusion`].) τ(0.5) = 13.77°, τ(0.75) = 5.50°.
fn wall_tilt_deg(delta: f64) -> f64 {
    use std::f64::consts::PI;
    let across = (2.0 / 3.0) * (1.0 - delta * delta).powf(1.5);
    let up = 2.0 * PI / 3.0 - (PI / 2.0) * ((1.0 - delta) - (1.0 - delta.powi(3)) / 3.0);
    (across / up).atan().to_degrees()
}

/// The angle between two directions, in degrees.
fn angle_deg(a: Vec3, b: Vec3) -> f64 {
    (a.normalize().dot(b.normalize()) as f64).clamp(-1.0, 1.0).acos().to_degrees()
}

/// The mesh truth: its rays' mean open direction tilts by τ(δ) away from the wall. 200k rays;
/// measured 0.147° and 0.125° from the closed form at δ = 0.5 and 0.75 (the rays' noise); bound
/// 0.3°.
#[test]
fn the_mesh_truths_bent_normal_beside_a_wall_is_the_closed_form() {
    // the floor point at the origin from 5 units straight above (tests/references.rs's): view x
    // is world x, view z world y
    let camera = Camera { eye: [0.0, 5.0, 0.0], target: [0.0, 0.0, 0.0], up: [0.0, 0.0, -1.0], fov_y_deg: 40.0, near: 0.1, far: 100.0 };
    let gbuffer = GBuffer { width: 1, height: 1, intrinsics: sepao::scene::Intrinsics { focal: 1.0, principal: [0.5, 0.5] }, texels: vec![[0.0, 0.0, 1.0, 5.0]] };
    for delta in [0.5f32, 0.75] {
        let mut mesh = grid(Vec3::new(-50.0, 0.0, 50.0), Vec3::X * 100.0, Vec3::NEG_Z * 100.0, 4, 4);
        mesh.append(&grid(Vec3::new(delta, 0.0, 50.0), Vec3::NEG_Z * 100.0, Vec3::Y * 50.0, 4, 4));
        let truth = ray_traced_ao(&mesh, &camera, &gbuffer, &TruthParams { radius: 1.0, rays: 200_000, seed: 3 });
        let tau = wall_tilt_deg(delta as f64).to_radians() as f32;
        let expected = Vec3::new(-tau.sin(), 0.0, tau.cos());
        let off = angle_deg(truth.bent[0], expected);
        eprintln!("mesh truth, wall at {delta} R: bent {} against the closed form {expected} (τ = {:.3}°): {off:.3}° apart", truth.bent[0], tau.to_degrees());
        assert!(off < 0.3, "wall at {delta} R: the truth's bent normal is {off}° from the closed form");
    }
}

/// A G-buffer of a floor y = 0 and a wall x = δ (solid beyond, facing -x) ray-cast in closed
/// form from `camera`, exactly as a rasteriser would draw them at pixel centres.
fn floor_and_wall_gbuffer(camera: &Camera, delta: f32, width: u32, height: u32) -> GBuffer {
    let intrinsics = camera.intrinsics(width, height);
    let view = camera.view();
    let to_world: Mat4 = view.inverse();
    let eye = Vec3::from(camera.eye);
    let texels = (0..width * height)
        .map(|i| {
            let (x, y) = ((i % width) as f32 + 0.5, (i / width) as f32 + 0.5);
            let ray_view = Vec3::new((x - intrinsics.principal[0]) / intrinsics.focal, -(y - intrinsics.principal[1]) / intrinsics.focal, -1.0);
            let d = to_world.transform_vector3(ray_view);
            let floor = Some(-eye.y / d.y).filter(|&t| t > 0.0 && (eye + d * t).x <= delta);
            let wall = Some((delta - eye.x) / d.x).filter(|&t| t > 0.0 && (eye + d * t).y >= 0.0);
            let hit = [(floor, Vec3::Y), (wall, Vec3::NEG_X)].into_iter().filter_map(|(t, n)| t.map(|t| (t, n))).min_by(|a, b| a.0.total_cmp(&b.0));
            match hit {
                // the view ray's z is -1, so the parameter along it is the linear depth
                Some((t, n)) => {
                    let n_view = view.transform_vector3(n);
                    let depth = -view.transform_point3(eye + d * t).z;
                    [n_view.x, n_view.y, n_view.z, depth]
                }
                None => [0.0; 4],
            }
        })
        .collect();
    GBuffer { width, height, intrinsics, texels }
}

/// The cosine-weighted occlusion of the wall at δ (tests/references.rs's `wall_occlusion`).
fn wall_occlusion(delta: f64) -> f64 {
    let phi0 = delta.acos();
    (phi0 - delta * delta * phi0.tan()) / std::f64::consts::PI
}

/// GTAO's `full` at k = 41 beside the wall, and vb's with a slab far thicker than R (every tap's
/// interval then reaches down to the tangent: GTAO's horizon, in 32 sectors), on a G-buffer that
/// draws the floor and the wall's face. Each slice's horizon is the wall's highest point within reach (the wall is a height
/// field), so the star's AO and bent normal are the closed forms' at the radius R' its taps
/// reach: a tap counts fully to 0.95 R and fades out by R, and the last one lies up to a tap's
/// spacing short. So the test takes R' from the AO (the closed form's visibility at δR/R' equal
/// to GTAO's) and asks the bent normal for τ(δR/R'): the bent normal and the AO of the same
/// slices agree, and both are the closed form's. Measured (129 × 129, P at the centre): GTAO R' =
/// 0.932 R and 0.939 R at δ = 0.5 and 0.75, the tilts 12.497° and 4.080° against τ(δR/R') =
/// 12.498° and 4.090° (τ at R: 13.768° and 5.498°), 0.028° and 0.017° off the plane of
/// symmetry; vb 12.565° against 12.554° and 4.043° against 4.056°, 0.010° and 0.003° off it.
/// Bounds: R' within 0.9 … 1 R, the tilt within 0.05° of τ(δR/R') (four times the largest
/// difference), 0.1° off the plane.
#[test]
fn gtaos_full_bent_normal_beside_a_wall_reaches_the_closed_form() {
    let (w, h) = (129, 129);
    for (technique, delta) in [Technique::Gtao, Technique::Vb].into_iter().flat_map(|t| [0.5f64, 0.75].map(|d| (t, d))) {
        // P at the origin, at the image's centre, seen from the open side at 40° elevation
        let camera = Camera { eye: [-2.3, 2.0, 0.6], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y_deg: 40.0, near: 0.05, far: 100.0 };
        let gbuffer = floor_and_wall_gbuffer(&camera, delta as f32, w, h);
        // vb with a slab far thicker than R: every tap's interval reaches the tangent, GTAO's horizon
        let params = AoParams { technique, variant: Variant::Full, size: 41, radius: 1.0, blur: false, bent_normals: true, tap_depth: sepao::TapDepth::Gbuffer, thickness: 1e3, ..AoParams::default() };
        let plan = Plan::new(&params, gbuffer.intrinsics, w, h);
        let out = run_plan(&gbuffer, &plan);
        let centre = ((h / 2) * w + w / 2) as usize;
        let ao = out.ao()[centre] as f64;
        // R': the closed form's occlusion grows with the reach (δ/R' falls), so bisect
        let (mut near, mut far) = (0.6f64, 1.5f64);
        for _ in 0..60 {
            let mid = 0.5 * (near + far);
            if wall_occlusion(delta / mid) > 1.0 - ao { far = mid } else { near = mid }
        }
        let reach = 0.5 * (near + far);
        let bent_world = camera.view().inverse().transform_vector3(out.bent().unwrap()[centre]).normalize();
        let tilt = bent_world.x.atan2(bent_world.y).to_degrees().abs() as f64;
        let off_plane = (bent_world.z as f64).asin().to_degrees().abs();
        let expected = wall_tilt_deg(delta / reach);
        eprintln!(
            "{technique} full k = 41, wall at {delta} R: AO {ao:.4} (closed form {:.4}), so R' = {reach:.3} R; tilt {tilt:.3}° against τ(δR/R') = {expected:.3}° (τ at R: {:.3}°), {off_plane:.3}° off the plane",
            1.0 - wall_occlusion(delta),
            wall_tilt_deg(delta)
        );
        assert!((0.9..=1.0).contains(&reach), "wall at {delta} R: GTAO's AO {ao} puts its reach at {reach} R");
        assert!(bent_world.x < 0.0, "wall at {delta} R: the bent normal tilts towards the wall: {bent_world}");
        assert!((tilt - expected).abs() < 0.05, "wall at {delta} R: tilt {tilt}° against the closed form's {expected}°");
        assert!(off_plane < 0.1, "wall at {delta} R: {off_plane}° off the plane of symmetry");
    }
}

/// The image mirrored left to right, x negated.
fn mirrored(bent: &[Vec3], w: u32) -> Vec<Vec3> {
    bent.chunks_exact(w as usize).flat_map(|row| row.iter().rev().map(|b| Vec3::new(-b.x, b.y, b.z))).collect()
}

/// The mean over each 8 × 8 block of the covered pixels' bent normals (zero where none).
fn block_means(bent: &[Vec3], mask: &[bool], w: u32, h: u32) -> Vec<Vec3> {
    let mut out = Vec::new();
    for by in 0..h / 8 {
        for bx in 0..w / 8 {
            let pixels = (by * 8..by * 8 + 8).flat_map(|y| (bx * 8..bx * 8 + 8).map(move |x| (y * w + x) as usize));
            let sum: Vec3 = pixels.filter(|&i| mask[i]).map(|i| bent[i]).sum();
            out.push(sum.normalize_or_zero());
        }
    }
    out
}

/// The bent normal of a mirrored scene is the mirror image of the bent normal with x negated.
/// The interleaved pattern is not mirrored with the scene (tests/method.rs says why), so the two
/// differ pixel by pixel by pattern noise; averaged over 8 × 8 blocks, the mean angle between
/// them measured 0.020–0.376° over GTAO's and vb's variants (default scene, 256 × 192, k = 9,
/// blurred), against 34.6–35.5° when x is not negated. A handed error, the slices' t turned by
/// 17° about V in slice.glsl, raised GTAO's to 0.89–1.43°. Bound: 0.75° (twice the largest
/// measured).
#[test]
fn the_bent_normal_of_a_mirrored_scene_is_the_mirrored_bent_normal() {
    let device = Gpu::new();
    let scene = default_scene();
    let (w, h) = (256, 192);
    let mut original = Frame::ao_only(&device, &scene, w, h).unwrap();
    let mut mirror = Frame::ao_only(&device, &scene.mirrored_x(), w, h).unwrap();
    for (technique, variant) in with_bent() {
        let params = AoParams { technique, variant, size: 9, radius: scene.suggested_radius, bent_normals: true, ..AoParams::default() };
        let (a, _, gbuffer) = gpu_and_cpu_bent(&mut original, &params);
        let (b, _, _) = gpu_and_cpu_bent(&mut mirror, &params);
        let mask = gbuffer.coverage_mask();
        let blocks_a = block_means(&a, &mask, w, h);
        let mean_angle = |other: &[Vec3]| {
            let blocks_b = block_means(other, &mask, w, h);
            let pairs: Vec<f64> = blocks_a.iter().zip(&blocks_b).filter(|(x, y)| **x != Vec3::ZERO && **y != Vec3::ZERO).map(|(x, y)| angle_deg(*x, *y)).collect();
            pairs.iter().sum::<f64>() / pairs.len() as f64
        };
        let mirrored_back = mirrored(&b, w);
        let flipped_only: Vec<Vec3> = b.chunks_exact(w as usize).flat_map(|row| row.iter().rev().copied()).collect();
        let (right, wrong) = (mean_angle(&mirrored_back), mean_angle(&flipped_only));
        eprintln!("{technique} {variant}: blocks {right:.3}° apart mirrored with x negated, {wrong:.3}° without negating x");
        assert!(right < 0.75, "{technique} {variant}: the mirrored scene's bent normal is {right}° from the mirror image");
        assert!(wrong > 3.0 * right, "{technique} {variant}: negating x should matter: {wrong}° against {right}°");
    }
}

/// The shading's ambient term on the GPU against its CPU twin (src/cpu/shading.rs), from the
/// frame's own AO, bent normal and albedo: the constant ambient, the sky gradient along n and
/// along the bent normal, each with and without the multi-bounce fit; no direct light, so the
/// final image is the ambient term alone. Measured: at most one 8-bit level apart (the last
/// rounding; five of the six lookups 0 levels); bound: one level (the 8-bit rounding itself), and the gradient along the bent
/// normal differs from the one along n somewhere (by more than one level).
#[test]
fn the_shadings_ambient_term_matches_its_cpu_twin() {
    let device = Gpu::new();
    let scene = default_scene();
    let (w, h) = (128, 96);
    let effects = [Effect::Ao, Effect::Blur, Effect::Shading, Effect::Bent];
    let params = AoParams { technique: Technique::Gtao, variant: Variant::Separable, size: 9, radius: scene.suggested_radius, ..AoParams::default() };
    let mut frame = Frame::new(&device, &scene, w, h, &effects, &params).unwrap();
    let up_view = scene.camera.view().transform_vector3(Vec3::Y).normalize();
    let power = scene.settings.ao_power();
    let mut finals = Vec::new();
    for (sky_gradient, along_bent) in [(false, false), (true, false), (true, true)] {
        for multibounce in [false, true] {
            let lookup = AmbientLookup { sky_gradient, along_bent, multibounce };
            frame.set_ambient(lookup).unwrap();
            frame.record().unwrap();
            frame.run().unwrap();
            let outputs = frame.outputs().unwrap();
            let (ao, bent, gpu) = (outputs.ao.unwrap(), outputs.bent.unwrap(), outputs.final_rgba.unwrap());
            let albedo = frame.read_albedo().unwrap();
            let mut worst = 0i32;
            for (i, t) in outputs.gbuffer.texels.iter().enumerate().filter(|(_, t)| is_covered(t)) {
                let a = Vec3::from(albedo[i].map(|c| c as f32 / 255.0)[..3].try_into().map(|c: [f32; 3]| c).unwrap());
                let n = Vec3::new(t[0], t[1], t[2]);
                let direction = if along_bent { bent[i] } else { n };
                let visibility = ao[i].max(0.0).powf(power);
                let radiance = sepao::cpu::shading::ambient_radiance(a, Vec3::from(scene.ambient), up_view, sky_gradient.then_some(direction), visibility, multibounce);
                let cpu = sepao::cpu::shading::tone_map_srgb(radiance).to_array().map(|c| (c * 255.0).round() as i32);
                for c in 0..3 {
                    worst = worst.max((gpu[4 * i + c] as i32 - cpu[c]).abs());
                }
            }
            eprintln!("{lookup:?}: GPU - CPU at most {worst} level(s)");
            assert!(worst <= 1, "{lookup:?}: the final image is {worst} levels off its twin");
            finals.push(gpu);
        }
    }
    // the gradient along the bent normal (index 4) against along n (index 2)
    let apart = finals[2].iter().zip(&finals[4]).filter(|(a, b)| (**a as i32 - **b as i32).abs() > 1).count();
    eprintln!("the bent normal changes {apart} channel values by more than one level");
    assert!(apart > 0, "looking the sky up along the bent normal changed nothing");
}

/// A frame whose effects do not ask for the bent normal plans, allocates and runs nothing for it:
/// no pass is specialised for it and no bent image exists; asking adds exactly the bent images
/// to the AO's memory.
#[test]
fn a_frame_without_the_bent_effect_has_nothing_of_it() {
    let device = Gpu::new();
    let scene: Scene = default_scene();
    let (w, h) = (64, 48);
    let params = AoParams { technique: Technique::Gtao, variant: Variant::Separable, size: 9, radius: scene.suggested_radius, ..AoParams::default() };
    let without = Frame::new(&device, &scene, w, h, &[Effect::Ao, Effect::Blur, Effect::Shading], &params).unwrap();
    let with = Frame::new(&device, &scene, w, h, &[Effect::Ao, Effect::Blur, Effect::Shading, Effect::Bent], &params).unwrap();
    let plan_of = |frame: &Frame| Plan::new(&frame.ao_params().unwrap(), frame.intrinsics, w, h);
    let (plain, bent) = (plan_of(&without), plan_of(&with));
    let bent_images = [PassImage::BentLine, PassImage::BentRaw, PassImage::Bent, PassImage::BentBlurX];
    assert!(plain.passes.iter().all(|p| !p.spec.bent), "a pass specialised for the bent normal");
    assert!(bent_images.iter().all(|&i| !plain.images().contains(i)), "{:?}", plain.images());
    assert!(plain.bent_output().is_none());
    assert!(bent.passes.iter().filter(|p| p.kernel().has_floor_twin()).all(|p| p.spec.bent));
    // separable: pass 1's vector (rgba32f), the raw, the blur's x pass and the blurred (rgba16f)
    let extra = with.ao_memory_bytes(&bent).unwrap() - without.ao_memory_bytes(&plain).unwrap();
    let pixels = (w * h) as u64;
    eprintln!("the bent normal's images: {extra} bytes at {w}×{h}");
    assert!(extra >= pixels * (16 + 3 * 8), "{extra} bytes");
    assert!(extra < pixels * (16 + 3 * 8) * 2, "{extra} bytes: more than the bent images (allocation rounds up)");
    assert!(without.read_bent().is_err(), "a bent normal read from a frame without one");
}

/// The bent normal asked for where it cannot be: a technique without one, half resolution, no
/// AO, the multi-bounce fit without the shading.
#[test]
fn bent_normal_bad_input_is_a_clear_error() {
    let dir = Scratch::new("bent-bad-input");
    let out = dir.arg();
    assert_clear_errors(&[
        (&["render", "--technique", "crytek", "--effects", "ao,bent", "--width", "32", "--height", "24", "--out", out], "the techniques with a bent normal: gtao, vb"),
        (&["render", "--technique", "hbao", "--effects", "ao,bent", "--width", "32", "--height", "24", "--out", out], "keeps no directions"),
        (&["render", "--technique", "gtao", "--effects", "ao,bent", "--ao-scale", "1/2", "--width", "32", "--height", "24", "--out", out], "not upsampled"),
        (&["render", "--technique", "gtao", "--effects", "shading,bent", "--width", "32", "--height", "24", "--out", out], "needs"),
        (&["render", "--technique", "gtao", "--multibounce", "--width", "32", "--height", "24", "--out", out], "--multibounce"),
    ]);
}

/// `tradeoff --bent-normals` measures the bent normal of the techniques that have one and no
/// other: their rows carry its angle and the four final images' errors, the report the shading
/// normal's error and the truth's noise, and tradeoff.md the table. A tiny run: the numbers are
/// `docs/results/lavapipe/bent/`'s to give, this says they are there and sane.
#[test]
fn the_tradeoff_measures_the_bent_normal_where_there_is_one() {
    let dir = Scratch::new("tradeoff-bent");
    let cache = dir.join("cache");
    let args = [
        "tradeoff", "--techniques", "hbao,gtao", "--sizes", "5", "--bent-normals", "--width", "32", "--height", "24", "--rounds", "1", "--frames", "1", "--warmup", "0",
        "--rays", "64", "--error-frames", "1", "--quiet", "--validation", "--cache", cache.to_str().unwrap(), "--out", dir.to_str().unwrap(),
    ];
    let o = sepao(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("tradeoff.json")).unwrap()).unwrap();
    let context = &json["bent"];
    assert!(context["pixels"].as_u64().is_some_and(|n| n > 0), "{context}");
    assert!(context["shading_normal"]["mean_deg"].as_f64().is_some_and(|a| a > 0.0 && a < 90.0), "{context}");
    assert!(context["truth_noise"]["mean_deg"].as_f64().is_some_and(|a| a > 0.0), "{context}");
    for row in json["rows"].as_array().unwrap() {
        let bent = &row["bent"];
        if row["technique"] == "gtao" {
            let angle = bent["angular"]["mean_deg"].as_f64().unwrap();
            assert!(angle > 0.0 && angle < 90.0, "{row}");
            for image in ["constant", "along_normal", "along_bent", "multibounce", "direction_along_normal", "direction_along_bent"] {
                let e = bent[image]["rmse"].as_f64().unwrap();
                assert!(e > 0.0 && e < 1.0, "{image}: {row}");
            }
        } else {
            assert!(bent.is_null(), "hbao has no bent normal: {row}");
        }
    }
    let md = std::fs::read_to_string(dir.join("tradeoff.md")).unwrap();
    let section = &md[md.find("### The bent normal").expect("the bent normal's table")..];
    let section = &section[..section[3..].find("\n### ").map_or(section.len(), |end| end + 3)];
    assert_eq!(section.lines().filter(|l| l.starts_with("| gtao |")).count(), Variant::all_for(Technique::Gtao).count(), "{section}");
}
