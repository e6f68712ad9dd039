//! The ray-traced ground truth: an analytic check, and the box corner compared with SSAO.

mod common;

use sepao::ao::is_covered;
use common::*;
use sepao::cpu::GBuffer;
use sepao::gpu::Frame;
use sepao::scene::{self, Camera, Intrinsics};
use sepao::cpu::truth::{ray_traced_ao, TruthParams};
use sepao::{AoParams, Technique, Variant};

/// A point on a plane under a sphere of radius r centred at height d: the sphere covers a cap
/// of half-angle α, sin α = r/d, and the cosine-weighted fraction of the hemisphere it blocks
/// is sin²α. So AO = 1 - (r/d)².
#[test]
fn the_truth_matches_a_sphere_over_a_plane_within_one_percent() {
    let (r, d) = (1.0f32, 2.0f32);
    let mut mesh = scene::builtin_mesh_plane_and_sphere(r, d);
    mesh.compute_normals();
    let camera = Camera { eye: [0.0, 5.0, 0.0], target: [0.0, 0.0, 0.0], up: [0.0, 0.0, -1.0], fov_y_deg: 40.0, near: 0.1, far: 100.0 };
    // One pixel whose view ray is the camera axis: P is the plane point under the sphere.
    let gbuffer = GBuffer { width: 1, height: 1, intrinsics: Intrinsics { focal: 1.0, principal: [0.5, 0.5] }, texels: vec![[0.0, 0.0, 1.0, 5.0]] };
    let truth = ray_traced_ao(&mesh, &camera, &gbuffer, &TruthParams { radius: 100.0, rays: 200_000, seed: 7 });
    let expected = 1.0 - (r / d).powi(2);
    let got = truth.ao[0];
    assert!(truth.std_error[0] < 0.002, "standard error {}", truth.std_error[0]);
    assert!(((got - expected) / expected).abs() < 0.01, "AO {got}, analytic {expected}");
    // Deterministic: the same seed gives the same answer.
    let again = ray_traced_ao(&mesh, &camera, &gbuffer, &TruthParams { radius: 100.0, rays: 200_000, seed: 7 });
    assert_eq!(again.ao, truth.ao);
}

/// Screen-space AO is not the ray-traced integral: it sees only the depth buffer, its
/// estimators measure the occupied volume of the hemisphere (Crytek, VO) or horizon angles
/// (HBAO) with a falloff towards R rather than cosine-weighted rays cut hard at R, and it is
/// blind past the screen's edge. So "matches" means, and the tolerances are (measured with the
/// default blur, the separable one, on lavapipe; docs/results/lavapipe/test_log/ has the run):
/// - the occlusion is in the same places: Pearson correlation with the truth ≥ 0.9 over the
///   pixels with geometry (measured: 0.959–0.981; the bound 0.06 below the least);
/// - the level is close: mean |SSAO - truth| ≤ 0.045 (measured: 0.0148–0.0378; 20 % over the
///   worst);
/// - the crease is darker than the rest in SSAO too: its mean where the truth is below 0.85 is
///   below its mean elsewhere (measured: 0.75–0.90 in the crease; a direction, no margin);
/// - no pixel is off by more than 0.6 (measured max 0.30–0.51, at the crease's pixels where
///   the depth buffer hides the occluder; the margin ≈ 20 % over the worst);
/// - the truth's own noise is well below that: its rms standard error ≤ 0.02 (measured 0.0168
///   with 512 rays), so what is measured is SSAO's error, not the truth's.
#[test]
fn the_box_corner_matches_the_ray_traced_truth() {
    let device = Gpu::new();
    let scene = scene::box_corner_scene();
    let (w, h) = (64, 48);
    let mut frame = Frame::ao_only(&device, &scene, w, h).unwrap();
    let mut first = true;
    for technique in Technique::ALL {
        for variant in [Variant::Full, Variant::Separable] {
            let params = AoParams { technique, variant, size: 15, radius: scene.suggested_radius, ..AoParams::default() };
            let c = compare(&mut frame, &params);
            assert_all_finite("ao", &c.gpu);
            let truth = ray_traced_ao(&scene.mesh, &scene.camera, &c.gbuffer, &TruthParams { radius: params.radius, rays: 512, seed: 1 });
            if first {
                eprintln!("truth: rms standard error {:.4}", truth.rms_std_error());
                assert!(truth.rms_std_error() <= 0.02, "the truth is too noisy: {}", truth.rms_std_error());
                first = false;
            }
            let (mut sum, mut n, mut worst) = (0.0f64, 0usize, 0.0f32);
            for (i, t) in c.gbuffer.texels.iter().enumerate() {
                if is_covered(t) {
                    let e = (c.gpu[i] - truth.ao[i]).abs();
                    sum += e as f64;
                    n += 1;
                    worst = worst.max(e);
                }
            }
            let mean = sum / n as f64;
            let pairs: Vec<(f64, f64)> =
                c.gbuffer.texels.iter().enumerate().filter(|(_, t)| is_covered(t)).map(|(i, _)| (c.gpu[i] as f64, truth.ao[i] as f64)).collect();
            let corr = pearson(&pairs);
            let dark: Vec<&(f64, f64)> = pairs.iter().filter(|p| p.1 < 0.85).collect();
            let dark_ssao = dark.iter().map(|p| p.0).sum::<f64>() / dark.len() as f64;
            let dark_truth = dark.iter().map(|p| p.1).sum::<f64>() / dark.len() as f64;
            eprintln!("{technique} {variant}: mean |SSAO - truth| {mean:.4}, max {worst:.4}, correlation {corr:.3}, where truth < 0.85 ({} px): SSAO {dark_ssao:.3} truth {dark_truth:.3}", dark.len());
            assert!(corr >= 0.9, "{technique} {variant}: correlation with the truth {corr}");
            // Where the truth is dark (the crease), SSAO is darker than where it is not.
            let lit: Vec<&(f64, f64)> = pairs.iter().filter(|p| p.1 >= 0.85).collect();
            let lit_ssao = lit.iter().map(|p| p.0).sum::<f64>() / lit.len() as f64;
            assert!(!dark.is_empty() && dark_ssao < lit_ssao, "{technique} {variant}: SSAO {dark_ssao} where the truth is dark, {lit_ssao} elsewhere");
            assert!(worst <= 0.6, "{technique} {variant}: max |SSAO - truth| {worst}");
            assert!(mean <= 0.045, "{technique} {variant}: mean |SSAO - truth| {mean}");
        }
    }
}

fn pearson(pairs: &[(f64, f64)]) -> f64 {
    let n = pairs.len() as f64;
    let (ma, mb) = (pairs.iter().map(|p| p.0).sum::<f64>() / n, pairs.iter().map(|p| p.1).sum::<f64>() / n);
    let cov = pairs.iter().map(|p| (p.0 - ma) * (p.1 - mb)).sum::<f64>();
    let va = pairs.iter().map(|p| (p.0 - ma).powi(2)).sum::<f64>();
    let vb = pairs.iter().map(|p| (p.1 - mb).powi(2)).sum::<f64>();
    cov / (va * vb).sqrt()
}
