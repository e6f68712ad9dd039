//! The ray-traced ground truth: the AO integral of the mesh itself, not of its depth buffer.
//!
//! For each G-buffer pixel, N cosine-weighted rays leave the surface point P (lifted along n by
//! 1e-4 |P|, a few hundred float ulps, against self-hits) into the hemisphere around n; a ray
//! is blocked when it hits a
//! triangle within the AO radius R:
//!     AO(P) = 1 - (1/N) Σ_i V_R(P, ω_i),   ω_i ~ cos θ / π          (the paper's Eq. in §1,
//! with the falloff a hard cut at R). Each pixel's standard error is sqrt(AO (1 - AO) / N).
//! Rays are traced against a CWBVH (`obvhs`) in view space, in parallel over rows (`rayon`),
//! with one deterministic random stream per pixel (PCG32 seeded by seed and pixel index), so a
//! run is reproducible whatever the thread count.

use crate::reference::GBuffer;
use crate::scene::{Camera, Mesh};
use glam::{Vec3, Vec3A};
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::ray::Ray;
use obvhs::triangle::Triangle;
use obvhs::BvhBuildParams;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg32;
use rayon::prelude::*;
use serde::Serialize;
use std::time::Duration;

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TruthParams {
    /// R, the same radius as the SSAO it is compared with.
    pub radius: f32,
    /// Rays per pixel.
    pub rays: u32,
    pub seed: u64,
}

#[derive(Clone, Debug)]
pub struct TruthImage {
    pub width: u32,
    pub height: u32,
    /// AO per pixel, 1 = unoccluded; background pixels are 1.
    pub ao: Vec<f32>,
    /// Monte Carlo standard error per pixel (0 for background).
    pub std_error: Vec<f32>,
}

impl TruthImage {
    /// Root-mean-square standard error over the pixels with geometry: the noise floor this
    /// truth adds to an RMSE measured against it.
    pub fn rms_std_error(&self) -> f64 {
        let (sum, n) = self.std_error.iter().filter(|&&e| e > 0.0).fold((0.0f64, 0usize), |(s, n), &e| (s + (e as f64).powi(2), n + 1));
        if n == 0 { 0.0 } else { (sum / n as f64).sqrt() }
    }
}

/// An orthonormal basis around a unit normal (Duff et al. 2017, "Building an Orthonormal
/// Basis, Revisited").
fn basis(n: Vec3) -> (Vec3, Vec3) {
    let sign = 1.0f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x), Vec3::new(b, sign + n.y * n.y * a, -n.y))
}

/// Traces the truth for the pixels of `gbuffer`, which `camera` rendered from `mesh`.
pub fn ray_traced_ao(mesh: &Mesh, camera: &Camera, gbuffer: &GBuffer, params: &TruthParams) -> TruthImage {
    ray_traced_ao_with_progress(mesh, camera, gbuffer, params, &indicatif::ProgressBar::hidden())
}

/// As [`ray_traced_ao`], advancing `progress` by one per image row.
pub fn ray_traced_ao_with_progress(mesh: &Mesh, camera: &Camera, gbuffer: &GBuffer, params: &TruthParams, progress: &indicatif::ProgressBar) -> TruthImage {
    let view = camera.view();
    let to_view = |i: u32| Vec3A::from(view.transform_point3(mesh.positions[i as usize]));
    let tris: Vec<Triangle> =
        mesh.indices.chunks_exact(3).map(|t| Triangle { v0: to_view(t[0]), v1: to_view(t[1]), v2: to_view(t[2]) }).collect();
    let bvh = build_cwbvh_from_tris(&tris, BvhBuildParams::medium_build(), &mut Duration::default());
    let (w, h) = (gbuffer.width, gbuffer.height);
    let intr = gbuffer.intrinsics;
    let radius = params.radius;
    let rays = params.rays.max(1);   // `tradeoff` rejects 0 rays; a library caller passing 0 gets 1
    progress.set_length(h as u64);
    let per_pixel: Vec<(f32, f32)> = (0..h)
        .into_par_iter()
        .flat_map_iter(|y| {
            progress.inc(1);
            (0..w).map(move |x| (x, y))
        })
        .map(|(x, y)| {
            let index = (y * w + x) as usize;
            let t = gbuffer.texels[index];
            if !(t[3] > 0.0) {
                return (1.0, 0.0);
            }
            let ray_dir = Vec3::new(((x as f32 + 0.5) - intr.principal[0]) / intr.focal, -((y as f32 + 0.5) - intr.principal[1]) / intr.focal, -1.0);
            let n = Vec3::new(t[0], t[1], t[2]).normalize_or_zero();
            if n == Vec3::ZERO {
                return (1.0, 0.0);
            }
            let p = t[3] * ray_dir;
            let origin = Vec3A::from(p + n * (1e-4 * p.length()));
            let (tx, ty) = basis(n);
            let mut rng = Pcg32::seed_from_u64(params.seed ^ (index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
            let mut blocked = 0u32;
            for _ in 0..rays {
                // Malley's method: a uniform point on the disc, lifted to the hemisphere.
                let (u1, u2): (f32, f32) = (rng.random(), rng.random());
                let r = u1.sqrt();
                let phi = std::f32::consts::TAU * u2;
                let d = tx * (r * phi.cos()) + ty * (r * phi.sin()) + n * (1.0 - u1).max(0.0).sqrt();
                let ray = Ray::new(origin, Vec3A::from(d), 0.0, radius);
                if !bvh.ray_traverse_miss(ray, |ray, id| tris[bvh.primitive_indices[id] as usize].intersect(ray)) {
                    blocked += 1;
                }
            }
            let ao = 1.0 - blocked as f32 / rays as f32;
            (ao, (ao * (1.0 - ao) / rays as f32).sqrt())
        })
        .collect();
    TruthImage { width: w, height: h, ao: per_pixel.iter().map(|p| p.0).collect(), std_error: per_pixel.iter().map(|p| p.1).collect() }
}
