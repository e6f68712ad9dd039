//! Ray-traced references: cosine-weighted visibility within R, the quantity the AO integral of
//! the paper's §1 defines (with the falloff a hard cut at R), traced against two scenes.
//!
//! - The **mesh truth** ([`ray_traced_ao`]) traces the rays against the triangles themselves:
//!   what AO is.
//! - The **depth-buffer truth** ([`depth_traced_ao`]) marches the very same rays through the
//!   G-buffer's height field instead: a ray is blocked where it passes behind the visible
//!   surface, by at most the given thickness ([`Thickness`]). It sees what a screen-space method
//!   sees, so it is the best any of them can do: the depth truth against the mesh truth is the
//!   screen-space limit, and an estimate against the depth truth is the estimator's own error.
//!
//! For each G-buffer pixel, N cosine-weighted rays leave the surface point P into the hemisphere
//! around n:
//!     AO(P) = 1 - (1/N) Σ_i V_R(P, ω_i),   ω_i ~ cos θ / π.
//! Each pixel's standard error is sqrt(AO (1 - AO) / N). The same rays give the bent normal, the
//! cosine-weighted mean of the unoccluded directions: the rays are cosine-distributed already, so
//!     B(P) = normalize(Σ_i (1 - V_R(P, ω_i)) ω_i)
//! (the shading normal where every ray is blocked). Rays are generated per pixel from one
//! deterministic stream (PCG32 seeded by seed and pixel index), so a run is reproducible
//! whatever the thread count, and both truths trace the same rays. Work is spread over rows
//! with `rayon`; the mesh truth traces against a CWBVH (`obvhs`) in view space.

use crate::ao::is_covered;
use crate::ao::GBuffer;
use crate::scene::{Camera, Mesh};
use glam::{Vec3, Vec3A};
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::cwbvh::CwBvh;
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
    /// The bent normal per pixel, view space, unit (0 for background); empty for a reference
    /// that traces no rays (the dense reference; zeros once it has been cached).
    pub bent: Vec<Vec3>,
}

impl TruthImage {
    /// Root-mean-square standard error over the pixels with geometry: the noise floor this
    /// truth adds to an RMSE measured against it.
    pub fn rms_std_error(&self) -> f64 {
        let (sum, n) = self.std_error.iter().filter(|&&e| e > 0.0).fold((0.0f64, 0usize), |(s, n), &e| (s + (e as f64).powi(2), n + 1));
        if n == 0 { 0.0 } else { (sum / n as f64).sqrt() }
    }
}

/// How far behind the visible surface the depth buffer's height field counts as solid.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Thickness {
    /// Everything behind a visible surface is solid: what Crytek and VO assume.
    Infinite,
    /// A shell of this thickness (scene units) behind each visible surface; what lies further
    /// behind is empty. Thin objects in front of a distant background then let rays pass.
    Fixed(f32),
}

/// The mesh truth lifts its rays' origin along n by this fraction of |P|, a few hundred float
/// ulps, so that they do not hit the triangle P lies on. The depth truth needs no lift: its
/// guard against self-occlusion is its ε.
const MESH_LIFT: f32 = 1e-4;

/// An orthonormal basis around a unit normal (Duff et al. 2017, "Building an Orthonormal
/// Basis, Revisited").
fn basis(n: Vec3) -> (Vec3, Vec3) {
    let sign = 1.0f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x), Vec3::new(b, sign + n.y * n.y * a, -n.y))
}

/// One pixel of a truth: AO, its standard error and the bent normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TracedPixel {
    pub ao: f32,
    pub std_error: f32,
    pub bent: Vec3,
}

const BACKGROUND: TracedPixel = TracedPixel { ao: 1.0, std_error: 0.0, bent: Vec3::ZERO };

/// AO, its standard error and the bent normal at one G-buffer pixel: `params.rays`
/// cosine-weighted rays from its surface point, lifted along n by `lift` × |P|;
/// `blocked(origin, direction)` says whether a ray hits within R.
fn trace_pixel(gbuffer: &GBuffer, index: usize, params: &TruthParams, lift: f32, blocked: &impl Fn(Vec3, Vec3) -> bool) -> TracedPixel {
    let (x, y) = (index as u32 % gbuffer.width, index as u32 / gbuffer.width);
    let intr = gbuffer.intrinsics;
    let rays = params.rays.max(1); // `tradeoff` rejects 0 rays; a library caller passing 0 gets 1
    let t = gbuffer.texels[index];
    if !is_covered(&t) {
        return BACKGROUND;
    }
    let ray_dir = Vec3::new(((x as f32 + 0.5) - intr.principal[0]) / intr.focal, -((y as f32 + 0.5) - intr.principal[1]) / intr.focal, -1.0);
    let n = Vec3::new(t[0], t[1], t[2]).normalize_or_zero();
    if n == Vec3::ZERO {
        return BACKGROUND;
    }
    let p = t[3] * ray_dir;
    let origin = p + n * (lift * p.length());
    let (tx, ty) = basis(n);
    let mut rng = Pcg32::seed_from_u64(params.seed ^ (index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let mut hits = 0u32;
    let mut open = Vec3::ZERO;
    for _ in 0..rays {
        // Malley's method: a uniform point on the disc, lifted to the hemisphere.
        let (u1, u2): (f32, f32) = (rng.random(), rng.random());
        let r = u1.sqrt();
        let phi = std::f32::consts::TAU * u2;
        let d = tx * (r * phi.cos()) + ty * (r * phi.sin()) + n * (1.0 - u1).max(0.0).sqrt();
        if blocked(origin, d) {
            hits += 1;
        } else {
            open += d;
        }
    }
    let ao = 1.0 - hits as f32 / rays as f32;
    let bent = open.try_normalize().unwrap_or(n);
    TracedPixel { ao, std_error: (ao * (1.0 - ao) / rays as f32).sqrt(), bent }
}

/// [`trace_pixel`] at every pixel, in parallel over rows; `progress` is called once per row.
fn trace_cosine_rays(gbuffer: &GBuffer, params: &TruthParams, lift: f32, progress: &(dyn Fn() + Sync), blocked: impl Fn(Vec3, Vec3) -> bool + Sync) -> TruthImage {
    let (w, h) = (gbuffer.width, gbuffer.height);
    let per_pixel: Vec<TracedPixel> = (0..h)
        .into_par_iter()
        .flat_map_iter(|y| {
            progress();
            (0..w).map(move |x| (y * w + x) as usize)
        })
        .map(|index| trace_pixel(gbuffer, index, params, lift, &blocked))
        .collect();
    TruthImage {
        width: w,
        height: h,
        ao: per_pixel.iter().map(|p| p.ao).collect(),
        std_error: per_pixel.iter().map(|p| p.std_error).collect(),
        bent: per_pixel.iter().map(|p| p.bent).collect(),
    }
}

/// The mesh's triangles in `camera`'s view space and the BVH the mesh truth traces them through.
pub fn view_space_bvh(mesh: &Mesh, camera: &Camera) -> (Vec<Triangle>, CwBvh) {
    let view = camera.view();
    let to_view = |i: u32| Vec3A::from(view.transform_point3(mesh.positions[i as usize]));
    let tris: Vec<Triangle> =
        mesh.indices.chunks_exact(3).map(|t| Triangle { v0: to_view(t[0]), v1: to_view(t[1]), v2: to_view(t[2]) }).collect();
    let bvh = build_cwbvh_from_tris(&tris, BvhBuildParams::medium_build(), &mut Duration::default());
    (tris, bvh)
}

/// The mesh truth for the pixels of `gbuffer`, which `camera` rendered from `mesh`.
pub fn ray_traced_ao(mesh: &Mesh, camera: &Camera, gbuffer: &GBuffer, params: &TruthParams) -> TruthImage {
    ray_traced_ao_with_progress(mesh, camera, gbuffer, params, &|| {})
}

/// As [`ray_traced_ao`], calling `progress` once per image row.
pub fn ray_traced_ao_with_progress(mesh: &Mesh, camera: &Camera, gbuffer: &GBuffer, params: &TruthParams, progress: &(dyn Fn() + Sync)) -> TruthImage {
    let (tris, bvh) = view_space_bvh(mesh, camera);
    let radius = params.radius;
    trace_cosine_rays(gbuffer, params, MESH_LIFT, progress, |origin, d| {
        let ray = Ray::new(Vec3A::from(origin), Vec3A::from(d), 0.0, radius);
        !bvh.ray_traverse_miss(ray, |ray, id| tris[bvh.primitive_indices[id] as usize].intersect(ray))
    })
}

/// The depth-buffer truth: the same rays as [`ray_traced_ao`] (same seed, same count), marched
/// through the G-buffer's height field. The height field over pixel q is q's tangent plane (its
/// point Q and normal n_q), so that a surface seen at a grazing angle, whose depth changes by
/// much across one pixel, does not occlude the rays that leave it. A ray point X at linear depth
/// λ = -X.z, on the view ray D = X / λ, is inside the height field when q has geometry and
///     λ > λ_q + ε   and   (λ < λ_q + thickness, for a fixed thickness),
///     λ_q = (n_q · Q) / (n_q · D)   (∞ where D meets the plane edge-on or not at all),
/// with ε = R / 64. The ray is marched from P to R in steps of at most one pixel (at P's depth),
/// at least 8 and at most 64; points off screen or behind the camera are empty (a screen-space
/// method cannot see there).
pub fn depth_traced_ao(gbuffer: &GBuffer, params: &TruthParams, thickness: Thickness, progress: &(dyn Fn() + Sync)) -> TruthImage {
    trace_cosine_rays(gbuffer, params, 0.0, progress, height_field_blocks(gbuffer, params.radius, thickness))
}

/// [`depth_traced_ao`] at one pixel.
pub fn depth_traced_ao_at(gbuffer: &GBuffer, pixel: (u32, u32), params: &TruthParams, thickness: Thickness) -> TracedPixel {
    let index = (pixel.1 * gbuffer.width + pixel.0) as usize;
    trace_pixel(gbuffer, index, params, 0.0, &height_field_blocks(gbuffer, params.radius, thickness))
}

/// Whether a ray from `origin` along `d` passes inside the G-buffer's height field within R.
fn height_field_blocks(gbuffer: &GBuffer, radius: f32, thickness: Thickness) -> impl Fn(Vec3, Vec3) -> bool + Sync + '_ {
    let (w, h) = (gbuffer.width as i64, gbuffer.height as i64);
    let intr = gbuffer.intrinsics;
    let epsilon = radius / 64.0;
    move |origin: Vec3, d: Vec3| {
        let depth_p = (-origin.z).max(1e-12);
        let steps = ((radius * intr.focal / depth_p).ceil() as i64).clamp(8, 64);
        (1..=steps).any(|i| {
            let x = origin + d * (radius * i as f32 / steps as f32);
            let lambda = -x.z;
            if !(lambda > 0.0) {
                return false;
            }
            let px = (intr.principal[0] + intr.focal * x.x / lambda).floor() as i64;
            let py = (intr.principal[1] - intr.focal * x.y / lambda).floor() as i64;
            if px < 0 || py < 0 || px >= w || py >= h {
                return false;
            }
            let t = gbuffer.texels[(py * w + px) as usize];
            let z = t[3];
            if !(z > 0.0) {
                return false;
            }
            // q's tangent plane, met along X's view ray; a ray that meets it edge-on or not at all
            // (beyond the plane's horizon) meets it at infinity: X is in front
            let n = Vec3::new(t[0], t[1], t[2]);
            let centre = Vec3::new((px as f32 + 0.5 - intr.principal[0]) / intr.focal, -((py as f32 + 0.5 - intr.principal[1]) / intr.focal), -1.0);
            let facing = n.dot(x / lambda);
            let plane = if facing < 0.0 { n.dot(centre * z) / facing } else { f32::INFINITY };
            let behind = lambda > plane + epsilon;
            match thickness {
                Thickness::Infinite => behind,
                Thickness::Fixed(shell) => behind && lambda < plane + shell,
            }
        })
    }
}
