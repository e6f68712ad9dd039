//! Analytic checks of the references the trade-off judges against (issue #12): the mesh truth,
//! the depth-buffer truth under both thickness assumptions, and each technique's own quantity
//! integrated densely. Each is checked on a configuration whose answer is known in closed form
//! or by a one- or two-dimensional quadrature written here, independently of the code checked.
//!
//! The configurations: P on a floor next to a wall (a vertical plane at distance δR); P under a
//! sphere that the cut at R clips; P next to a floating slab. The G-buffers of the depth truth
//! and the own references are written directly (a near-orthographic view straight down onto the
//! floor: depth 1000 R, so that the perspective moves the wall by 0.2 % at most, and R spanning
//! 48 pixels), so that they hold exactly the height field described.

mod common;

use sepao::cpu::{dense_reference_at, GBuffer};
use sepao::scene::{self, grid, Camera, Intrinsics, Mesh};
use sepao::cpu::truth::{depth_traced_ao_at, ray_traced_ao, Thickness, TruthParams};
use sepao::{AoParams, Technique};
use std::f64::consts::PI;

const R: f32 = 1.0;

/// Cosine-weighted fraction of the hemisphere over a floor whose rays meet, within R, a vertical
/// wall at distance δR: with cos φ0 = δ, (φ0 − δ² tan φ0) / π.
fn wall_occlusion(delta: f64) -> f64 {
    let phi0 = delta.acos();
    (phi0 - delta * delta * phi0.tan()) / PI
}

/// A 1×1 G-buffer: the floor point at the origin seen from 5 units straight above.
fn floor_point() -> (Camera, GBuffer) {
    let camera = Camera { eye: [0.0, 5.0, 0.0], target: [0.0, 0.0, 0.0], up: [0.0, 0.0, -1.0], fov_y_deg: 40.0, near: 0.1, far: 100.0 };
    let gbuffer = GBuffer { width: 1, height: 1, intrinsics: Intrinsics { focal: 1.0, principal: [0.5, 0.5] }, texels: vec![[0.0, 0.0, 1.0, 5.0]] };
    (camera, gbuffer)
}

#[test]
fn the_mesh_truth_next_to_a_wall_is_the_closed_form() {
    let (camera, gbuffer) = floor_point();
    for delta in [0.5f32, 0.75] {
        // The floor, and a wall x = δR facing it, both far larger than R.
        let mut mesh = grid(glam::Vec3::new(-50.0, 0.0, 50.0), glam::Vec3::X * 100.0, glam::Vec3::NEG_Z * 100.0, 4, 4);
        mesh.append(&grid(glam::Vec3::new(delta * R, 0.0, 50.0), glam::Vec3::NEG_Z * 100.0, glam::Vec3::Y * 50.0, 4, 4));
        let truth = ray_traced_ao(&mesh, &camera, &gbuffer, &TruthParams { radius: R, rays: 200_000, seed: 3 });
        let expected = 1.0 - wall_occlusion(delta as f64);
        eprintln!("mesh truth, wall at {delta} R: {} against {expected:.5} (σ {})", truth.ao[0], truth.std_error[0]);
        // 200k rays: σ ≈ 0.001; the bound is four σ.
        assert!((truth.ao[0] as f64 - expected).abs() < 4.0 * truth.std_error[0] as f64 + 1e-4, "wall at {delta} R: {} against {expected}", truth.ao[0]);
    }
}

/// A sphere of radius r centred a distance d above P: a ray at angle α from the normal meets it
/// at distance d cos α − sqrt(r² − d² sin² α), which is within R for α up to α_R with
/// cos α_R = (d² + R² − r²) / (2 d R). The cosine-weighted fraction blocked is sin² α_R, so
/// AO = cos² α_R, where R cuts the sphere (d − r < R < sqrt(d² − r²)); 1 − (r/d)² beyond.
#[test]
fn the_mesh_truth_under_a_sphere_that_r_cuts_is_the_closed_form() {
    let (camera, gbuffer) = floor_point();
    let (r, d) = (1.0f32, 2.0f32);
    let mut mesh: Mesh = scene::builtin_mesh_plane_and_sphere(r, d);
    mesh.compute_normals();
    for radius in [1.5f32, 1.2] {
        let cos_alpha = ((d * d + radius * radius - r * r) / (2.0 * d * radius)) as f64;
        let expected = cos_alpha * cos_alpha;
        let truth = ray_traced_ao(&mesh, &camera, &gbuffer, &TruthParams { radius, rays: 200_000, seed: 5 });
        eprintln!("mesh truth, sphere cut at R = {radius}: {} against {expected:.5} (uncut: {})", truth.ao[0], 1.0 - (r / d).powi(2));
        // Four σ, and the tessellated sphere (256 × 128) sits inside the true one by < 1e-4 r.
        assert!((truth.ao[0] as f64 - expected).abs() < 4.0 * truth.std_error[0] as f64 + 1e-3, "R = {radius}: {} against {expected}", truth.ao[0]);
    }
}

/// A near-orthographic G-buffer straight down onto a floor at depth 1000 R, with P at the centre
/// pixel, and a raised region: the pixels whose left edge lies beyond `edge` (world x at the
/// plateau's depth) show a plateau whose top is `height` above the floor. Returns the G-buffer,
/// P's pixel, and where the plateau really begins: `edge` rounded up to the next pixel edge, as
/// a fraction of R at the floor's depth (the depth buffer cannot draw the edge finer).
fn plateau_gbuffer(edge: f32, height: f32) -> (GBuffer, (u32, u32), f64) {
    let (w, h) = (128u32, 128u32);
    let depth = 1000.0 * R;
    let focal = 48.0 * depth / R; // R spans 48 px at the floor
    let intrinsics = Intrinsics { focal, principal: [64.5, 64.5] };
    let top = depth - height;
    let plateau = |column: u32| top * (column as f32 - intrinsics.principal[0]) / focal >= edge;
    let texels = (0..w * h).map(|i| if plateau(i % w) { [0.0, 0.0, 1.0, top] } else { [0.0, 0.0, 1.0, depth] }).collect();
    let first = (0..w).find(|&c| plateau(c)).expect("the plateau is in the image");
    let real_edge = (first as f64 - intrinsics.principal[0] as f64) * depth as f64 / focal as f64 / R as f64;
    (GBuffer { width: w, height: h, intrinsics, texels }, (64, 64), real_edge)
}

#[test]
fn the_depth_truth_next_to_an_infinitely_thick_wall_is_the_closed_form() {
    for delta in [0.5f32, 0.75] {
        let (gbuffer, p, edge) = plateau_gbuffer(delta * R, 2.0 * R);
        let traced = depth_traced_ao_at(&gbuffer, p, &TruthParams { radius: R, rays: 100_000, seed: 9 }, Thickness::Infinite);
        let (ao, se) = (traced.ao, traced.std_error);
        let expected = 1.0 - wall_occlusion(edge);
        eprintln!("depth truth, wall at {edge:.4} R: {ao} against {expected:.5} (σ {se})");
        // Four σ, plus the perspective (the wall 0.2 % off at the rays' farthest) and the march
        // (48 steps over R): 0.003.
        assert!((ao as f64 - expected).abs() < 4.0 * se as f64 + 0.003, "wall at {edge} R: {ao} against {expected}");
    }
}

/// The cosine-weighted fraction of rays from the floor that pass, within R, through the region
/// x > e, y ∈ [lo, hi] (a midpoint quadrature over the hemisphere, 1500 × 1500).
fn slab_occlusion(e: f64, lo: f64, hi: f64) -> f64 {
    let n = 1500;
    let mut blocked = 0.0;
    for i in 0..n {
        // cosine-weighted: u = sin² θ uniform
        let u = (i as f64 + 0.5) / n as f64;
        let (sin_t, cos_t) = (u.sqrt(), (1.0 - u).sqrt());
        for j in 0..n {
            let phi = 2.0 * PI * (j as f64 + 0.5) / n as f64;
            let lateral = sin_t * phi.cos();
            if lateral <= 0.0 {
                continue;
            }
            let enter = (lo / cos_t).max(e / lateral);
            let exit = (hi / cos_t).min(R as f64);
            if enter < exit {
                blocked += 1.0;
            }
        }
    }
    blocked / (n * n) as f64
}

/// A floating slab over x > δR: its top at height a + t0, as the depth buffer sees it. With a
/// fixed thickness t0 the height field is solid for heights in [a, a + t0] only; with infinite
/// thickness, everywhere below the top. The two answers differ, and each matches its quadrature
/// (the solid begins ε = R/64 below a visible surface, the depth truth's guard against
/// self-occlusion).
#[test]
fn the_depth_truth_under_a_floating_slab_shows_the_thickness_assumption() {
    let (delta, a, t0) = (0.3f64, 0.3f64, 0.25f64);
    let epsilon = R as f64 / 64.0;
    let (gbuffer, p, delta) = plateau_gbuffer((delta * R as f64) as f32, ((a + t0) * R as f64) as f32);
    let params = TruthParams { radius: R, rays: 100_000, seed: 11 };
    let thin_traced = depth_traced_ao_at(&gbuffer, p, &params, Thickness::Fixed((t0 * R as f64) as f32));
    let solid_traced = depth_traced_ao_at(&gbuffer, p, &params, Thickness::Infinite);
    let (thin, se_thin, solid, se_solid) = (thin_traced.ao, thin_traced.std_error, solid_traced.ao, solid_traced.std_error);
    let expected_thin = 1.0 - slab_occlusion(delta, a, a + t0 - epsilon);
    let expected_solid = 1.0 - slab_occlusion(delta, 0.0, a + t0 - epsilon);
    eprintln!("depth truth under a slab: fixed {thin} against {expected_thin:.5}, infinite {solid} against {expected_solid:.5}");
    assert!((thin as f64 - expected_thin).abs() < 4.0 * se_thin as f64 + 0.003, "fixed thickness: {thin} against {expected_thin}");
    assert!((solid as f64 - expected_solid).abs() < 4.0 * se_solid as f64 + 0.003, "infinite thickness: {solid} against {expected_solid}");
    // The assumptions differ by 0.036 here: more than ten times the bound above.
    assert!(expected_solid < expected_thin - 0.03, "the configuration separates the two assumptions");
}

/// The own quantities next to a plateau of height H = 0.6 R over x > δR (δ = 0.3), against quadratures of
/// their definitions over the floor's disc (columns vertical, |Q − P|² = ρ² + H² for a plateau
/// column, the range weight w(d) = clamp(5 − 5 d / R, 0, 1)):
/// - VO: OCC = ∫_{x>δR} min(H, c) w dA / ∫ c dA, c = sqrt(R² − ρ²) the hemisphere's chord;
/// - Crytek: OCC = ∫_{x>δR} c · clamp((H − c/2) / (0.1 R), 0, 1) · w dA / ∫ c dA (the column's
///   sample at mid-chord, compared linearly);
/// - HBAO: each direction φ first meets the plateau at d0 = δR / cos φ, at elevation
///   sin h = H / sqrt(d0² + H²); the horizon only falls after it, so
///   OCC = (1/2π) ∫ (1 − r0²/R²) max(0, sin h − 0.1) dφ / 0.9, r0² = d0² + H² < R².
/// The dense integration samples the disc on the pixel grid (R = 48 px), so it may differ from
/// the quadrature by its discretisation: the bound is 3 % of the occlusion plus 0.002.
#[test]
fn the_own_references_next_to_a_plateau_are_their_quadratures() {
    let (delta, height) = (0.3f64, 0.6f64);
    let (gbuffer, p, delta) = plateau_gbuffer((delta * R as f64) as f32, (height * R as f64) as f32);
    let range = |d: f64| (5.0 - 5.0 * d).clamp(0.0, 1.0);
    let n = 2000;
    let (mut vo, mut crytek, mut den) = (0.0, 0.0, 0.0);
    for i in 0..n {
        for j in 0..n {
            let (x, z) = (-1.0 + 2.0 * (i as f64 + 0.5) / n as f64, -1.0 + 2.0 * (j as f64 + 0.5) / n as f64);
            let rho2 = x * x + z * z;
            if rho2 >= 1.0 {
                continue;
            }
            let c = (1.0 - rho2).sqrt();
            den += c;
            if x > delta {
                let w = range((rho2 + height * height).sqrt());
                vo += c.min(height) * w;
                crytek += c * ((height - 0.5 * c) / 0.1).clamp(0.0, 1.0) * w;
            }
        }
    }
    let m = 100_000;
    let hbao: f64 = (0..m)
        .map(|i| {
            let phi = 2.0 * PI * (i as f64 + 0.5) / m as f64;
            if phi.cos() <= 0.0 {
                return 0.0;
            }
            let d0 = delta / phi.cos();
            let r2 = d0 * d0 + height * height;
            if r2 >= 1.0 {
                return 0.0;
            }
            (1.0 - r2) * (height / r2.sqrt() - 0.1).max(0.0)
        })
        .sum::<f64>()
        / m as f64
        / 0.9;
    for (technique, occlusion) in [(Technique::Vo, vo / den), (Technique::Crytek, crytek / den), (Technique::Hbao, hbao)] {
        let ao = dense_reference_at(&gbuffer, technique, R, AoParams::default().thickness, p) as f64;
        eprintln!("{technique} own reference next to a plateau: OCC {:.5} against the quadrature's {occlusion:.5}", 1.0 - ao);
        assert!(occlusion > 0.01, "{technique}: the configuration occludes");
        assert!(((1.0 - ao) - occlusion).abs() < 0.03 * occlusion + 0.002, "{technique}: OCC {} against {occlusion}", 1.0 - ao);
    }
}

/// An open plane occludes nothing, seen from face-on to grazing: every ray the depth truth
/// marches over it must pass, under both thickness assumptions (the tangent planes of its
/// pixels reconstruct it exactly, so no ray is lost to the depth buffer's sampling). Measured
/// when this was written: every pixel exactly 1 at 0°, 60° and 85°.
#[test]
fn the_depth_truth_of_an_open_plane_is_unoccluded_to_grazing() {
    let device = common::Gpu::new();
    for angle in [0.0f32, 60.0, 85.0] {
        let scene = scene::plane_scene(angle);
        let mut frame = sepao::gpu::Frame::ao_only(&device, &scene, 64, 48).unwrap();
        frame.run_gbuffer().unwrap();
        let gbuffer = frame.read_gbuffer().unwrap();
        let params = TruthParams { radius: 0.5, rays: 256, seed: 1 };
        for thickness in [Thickness::Infinite, Thickness::Fixed(0.25)] {
            let truth = sepao::cpu::truth::depth_traced_ao(&gbuffer, &params, thickness, &|| {});
            let min = truth.ao.iter().copied().fold(1.0f32, f32::min);
            eprintln!("depth truth, open plane at {angle}°, {thickness:?}: min AO {min}");
            assert_eq!(min, 1.0, "{angle}° {thickness:?}: the open plane occludes itself ({min})");
        }
    }
}

/// The cosine-weighted fraction of the hemisphere over a floor point P, δR from the crease of a
/// wedge whose second face rises from the crease at angle β, whose rays do not meet that face
/// within R (a midpoint quadrature over the hemisphere, 1500 × 1500). The crease is the z axis,
/// the floor y = 0 for x ≥ 0, the face the half-plane at polar angle β about z, P = (δR, 0, 0).
fn wedge_visibility(beta: f64, delta: f64) -> f64 {
    let n = 1500;
    let (cb, sb) = (beta.cos(), beta.sin());
    let mut visible = 0.0;
    for i in 0..n {
        let u = (i as f64 + 0.5) / n as f64; // cosine-weighted: u = sin² θ from the normal +y
        let (sin_t, cos_t) = (u.sqrt(), (1.0 - u).sqrt());
        for j in 0..n {
            let phi = 2.0 * PI * (j as f64 + 0.5) / n as f64;
            let (dx, dy) = (sin_t * phi.cos(), cos_t);
            // the ray (δ + s dx, s dy) meets the face's line r (cos β, sin β) where
            // s (dy cos β - dx sin β) = δ sin β, with r ≥ 0 on the face's side
            let denominator = dy * cb - dx * sb;
            let blocked = if delta == 0.0 {
                // on the crease: blocked when the direction lies beyond the face
                dy.atan2(dx).rem_euclid(2.0 * PI) > beta
            } else if denominator > 0.0 {
                let s = delta * sb / denominator;
                let r = if cb.abs() > 1e-9 { (delta + s * dx) / cb } else { s * dy / sb };
                s <= 1.0 && r >= 0.0
            } else {
                false
            };
            if !blocked {
                visible += 1.0;
            }
        }
    }
    visible / (n * n) as f64
}

/// A near-orthographic G-buffer looking into the wedge of `wedge_visibility` along its bisector
/// (the camera 1000 R away, R spanning 48 pixels at P, the crease vertical in the image). Each
/// pixel holds the nearer of the floor and the face, its normal turned towards the camera.
fn wedge_gbuffer(beta: f32, delta: f32) -> (GBuffer, (u32, u32)) {
    use glam::Vec3;
    let (w, h) = (128u32, 128u32);
    let distance = 1000.0 * R;
    let focal = 48.0 * distance / R;
    let intrinsics = Intrinsics { focal, principal: [64.5, 64.5] };
    let p = Vec3::new(delta * R, 0.0, 0.0);
    let bisector = Vec3::new((0.5 * beta).cos(), (0.5 * beta).sin(), 0.0);
    let eye = p + bisector * distance;
    let camera = Camera { eye: eye.into(), target: p.into(), up: [0.0, 0.0, 1.0], fov_y_deg: 10.0, near: 1.0, far: 10.0 * distance };
    let view = camera.view();
    let to_world = view.inverse();
    let planes = [(Vec3::Y, 0.0f32), (Vec3::new(-beta.sin(), beta.cos(), 0.0), beta)];
    let texels = (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as f32 + 0.5, (i / w) as f32 + 0.5);
            let ray_view = Vec3::new((x - intrinsics.principal[0]) / focal, -(y - intrinsics.principal[1]) / focal, -1.0);
            let dir = to_world.transform_vector3(ray_view);
            let mut best: Option<(f32, Vec3)> = None;
            for (normal, angle) in planes {
                let t = -(normal.dot(eye)) / normal.dot(dir);
                if !(t > 0.0) {
                    continue;
                }
                let hit = eye + dir * t;
                // the half-plane's own side of the crease: its in-plane direction (cos a, sin a)
                let along = Vec3::new(angle.cos(), angle.sin(), 0.0);
                if hit.dot(along) < 0.0 || best.is_some_and(|(b, _)| b <= t) {
                    continue;
                }
                best = Some((t, normal));
            }
            match best {
                Some((t, normal)) => {
                    let n = view.transform_vector3(normal).normalize();
                    let n = if n.dot(ray_view) > 0.0 { -n } else { n };
                    [n.x, n.y, n.z, t]
                }
                None => [0.0; 4],
            }
        })
        .collect();
    (GBuffer { width: w, height: h, intrinsics, texels }, (64, 64))
}

/// GTAO estimates the cosine-weighted visibility itself, so its full form must reach it where
/// the depth buffer holds the whole occluder: a floor point 0.1 R from the crease of a wall
/// (β = 90°) and of a 45° ramp (the face rising at 45° away from P: β = 135°), where the
/// visibility is (1 − cos β)/2 on the crease and the quadrature above at 0.1 R. Its CPU twin (the
/// GPU's equal, reference_match.rs) runs the full form at k = 63 (63 slices of 62 taps) over a
/// G-buffer written here, unblurred, so that nothing but the estimator is measured. Measured
/// when this was written: 0.0010 and 0.0016 from the quadrature; the bound is 0.005. (Closer to
/// the crease the G-buffer's pixels cannot resolve it: at 0.02 R the wall's case is off by
/// 0.017. And a face that overhangs P — a wedge of 45° — is no height field from P's view: its
/// far side shows the floor under it, so no horizon method sees the overhang, and GTAO read
/// 0.457 where the truth is 0.180; docs/metrics.md.)
#[test]
fn gtao_full_reaches_the_cosine_weighted_visibility_of_a_corner_and_a_wedge() {
    use sepao::cpu::run_plan;
    use sepao::ao::plan::Plan;
    use sepao::{AoParams, Variant};
    for beta_deg in [90.0f32, 135.0] {
        let beta = beta_deg.to_radians();
        let delta = 0.1f32;
        let expected = wedge_visibility(beta as f64, delta as f64);
        let (gbuffer, p) = wedge_gbuffer(beta, delta);
        let params = AoParams { technique: Technique::Gtao, variant: Variant::Full, size: 63, radius: R, pattern: 1, blur: false, ..AoParams::default() };
        let plan = Plan::new(&params, gbuffer.intrinsics, gbuffer.width, gbuffer.height);
        let ao = run_plan(&gbuffer, &plan).ao_raw[(p.1 * gbuffer.width + p.0) as usize] as f64;
        eprintln!("GTAO full k = 63, wedge {beta_deg}°: AO {ao:.5} against {expected:.5} (on the crease: {:.5})", (1.0 - (beta as f64).cos()) / 2.0);
        assert!((ao - expected).abs() < 0.005, "wedge {beta_deg}°: AO {ao} against {expected}");
    }
}

/// The bitmask technique's thickness is the depth truth's shell: next to the floating slab of
/// `the_depth_truth_under_a_floating_slab_shows_the_thickness_assumption` (seen from straight
/// above, so P's view ray is the floor's normal and a tap's back face lies t0 below its front),
/// `vb` full at k = 63 with T = t0 reaches the quadrature of the slab [a, a + t0], and with
/// T = 10⁶ the solid one [0, a + t0], GTAO's. Its error has two parts: the sectors' rounding
/// (each end of an interval within half a sector, 1/64 of a slice's weight) and the star's taps
/// on the pixel grid, which meet the plateau's edge at steps of 1.5 px: GTAO full on the same
/// G-buffer is as far from the solid quadrature. Measured when this was written: vb 0.0030 from
/// the slab's quadrature and 0.0137 from the solid one, GTAO 0.0137 from the solid one too. The
/// bound, 0.02, is the larger plus half; vb at T = 10⁶ is also GTAO within one sector (1/32).
#[test]
fn vb_full_reaches_the_slab_quadrature_with_its_thickness_and_the_solid_one_without() {
    use sepao::ao::plan::Plan;
    use sepao::cpu::run_plan;
    use sepao::Variant;
    let (delta, a, t0) = (0.3f64, 0.3f64, 0.25f64);
    let (gbuffer, p, delta) = plateau_gbuffer((delta * R as f64) as f32, ((a + t0) * R as f64) as f32);
    let thin = 1.0 - slab_occlusion(delta, a, a + t0);
    let solid = 1.0 - slab_occlusion(delta, 0.0, a + t0);
    let ao_of = |technique: Technique, thickness: f32| {
        let params = AoParams { technique, variant: Variant::Full, size: 63, radius: R, pattern: 1, blur: false, thickness, ..AoParams::default() };
        let plan = Plan::new(&params, gbuffer.intrinsics, gbuffer.width, gbuffer.height);
        run_plan(&gbuffer, &plan).ao_raw[(p.1 * gbuffer.width + p.0) as usize] as f64
    };
    let gtao = ao_of(Technique::Gtao, 1.0);
    eprintln!("GTAO full k = 63 next to a floating slab: AO {gtao:.5} against the solid quadrature's {solid:.5}");
    for (thickness, expected, what) in [((t0 * R as f64) as f32, thin, "T = t0"), (1e6, solid, "T = 10^6")] {
        let ao = ao_of(Technique::Vb, thickness);
        eprintln!("vb full k = 63 next to a floating slab, {what}: AO {ao:.5} against the quadrature's {expected:.5}");
        assert!((ao - expected).abs() < 0.02, "{what}: AO {ao} against {expected}");
    }
    assert!((ao_of(Technique::Vb, 1e6) - gtao).abs() <= 1.0 / 32.0, "vb at T = 10^6 is GTAO within a sector");
    assert!(solid < thin - 0.03, "the slab separates the two thicknesses");
}
