//! The first view of a mesh that comes with no camera: from inside a model that is closed around
//! its middle (a hall, a room), from outside an object. The geometry decides which, through rays
//! cast from points inside its bounds against a BVH of its triangles (`obvhs`, as the mesh truth):
//!
//! - A probe point is *in a room* when nearly every ray from it hits something
//!   ([`ENCLOSED`]) and most of what they hit faces it ([`FACING`]). Inside a closed object (a
//!   sphere) every ray hits too, but the surfaces face away: the mesh's normals — for an OBJ
//!   without normals, its winding — say which side of a surface is outside. A single shell wound
//!   outwards reads as an object whatever it stands for; `--eye/--target` then go inside.
//! - The model is an interior when at least a third of a lattice of probes ([`LATTICE`]) is in
//!   a room (the probes near an open side of a hall are not). The eye is then the room probe with clearance, and the heading (eight around +y, at
//!   two pitches) whose view scores best: covered fraction² × depth spread (1 − p10 / p90 of the
//!   depths its rays hit), so that it looks along the room rather than at a near wall.
//! - An object is seen from the distance at which every vertex fits a square frustum of the field
//!   of view (so any landscape frame holds it), from the front and a little above, or from
//!   another quarter or higher up where that view scores better by the same measure.
//!
//! Near and far follow from the eye ([`Camera::fit_clip_planes`]).

use super::{Camera, Mesh};
use glam::{Vec3, Vec3A};
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::cwbvh::CwBvh;
use obvhs::ray::{Ray, RayHit};
use obvhs::triangle::Triangle;
use obvhs::BvhBuildParams;
use rayon::prelude::*;
use serde::Serialize;
use std::time::Duration;

/// Which side of the model the framing looks at.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FramingKind {
    /// Closed around its middle: seen from inside.
    Interior,
    /// Seen from outside.
    Object,
}

/// A framing camera and the side it looks at.
#[derive(Clone, Copy, Debug)]
pub struct Framing {
    pub camera: Camera,
    pub kind: FramingKind,
    /// How many of the lattice's probes were in a room, of how many.
    pub rooms: usize,
    pub probes: usize,
}

/// Probes per axis (x, y, z) at the centres of a lattice over the bounds; y, the up axis, is
/// usually the shortest.
pub const LATTICE: [u32; 3] = [5, 3, 5];
/// Rays a probe casts, spread evenly over the sphere.
const PROBE_RAYS: u32 = 128;
/// The fraction of a probe's rays that must hit for it to be enclosed: an interior may have an
/// open side (the built-in hall's front, 12 × 6, lets 6 % of the rays from its middle out) or a
/// door, and rays slip through cracks where surfaces meet without sharing vertices.
pub const ENCLOSED: f32 = 0.9;
/// The fraction of the hits that must face the probe for it to be in a room.
pub const FACING: f32 = 0.5;
/// The least distance from an eye to the nearest geometry, as a fraction of the diagonal.
const CLEARANCE: f32 = 0.02;
/// Field of view of an interior's first view and of an object's, degrees.
pub const INTERIOR_FOV: f32 = 60.0;
pub const OBJECT_FOV: f32 = 45.0;
/// Rays across a candidate view (4:3), to score it.
const VIEW_RAYS: (u32, u32) = (16, 12);
/// The object view's first candidate direction from the target to the eye: the front, a
/// little above (24°).
const OBJECT_DIRECTION: Vec3 = Vec3::new(0.35, 0.45, 1.0);
/// The other candidates' elevation, degrees: a flat object (a terrain) shows more from above.
const OBJECT_HIGH_ELEVATION: f32 = 50.0;

/// The mesh's triangles in a BVH, with the side each one faces.
struct Tracer {
    triangles: Vec<Triangle>,
    /// Per triangle: the sum of its vertex normals, or its winding's normal where they cancel.
    facing: Vec<Vec3A>,
    bvh: CwBvh,
}

impl Tracer {
    fn new(mesh: &Mesh) -> Option<Tracer> {
        let corner = |i: u32| Vec3A::from(mesh.positions[i as usize]);
        let triangles: Vec<Triangle> = mesh.indices.chunks_exact(3).map(|t| Triangle { v0: corner(t[0]), v1: corner(t[1]), v2: corner(t[2]) }).collect();
        if triangles.is_empty() {
            return None;
        }
        let facing = mesh
            .indices
            .chunks_exact(3)
            .zip(&triangles)
            .map(|(t, tri)| {
                let n: Vec3 = t.iter().map(|&i| mesh.normals.get(i as usize).copied().unwrap_or(Vec3::ZERO)).sum();
                if n.length_squared() > 1e-12 { Vec3A::from(n) } else { (tri.v1 - tri.v0).cross(tri.v2 - tri.v0) }
            })
            .collect();
        // Traversal quality matters little for the few thousand rays cast here; build time does.
        let bvh = build_cwbvh_from_tris(&triangles, BvhBuildParams::very_fast_build(), &mut Duration::default());
        Some(Tracer { triangles, facing, bvh })
    }

    /// The nearest hit along a unit direction: (distance, whether the surface faces the origin).
    fn hit(&self, origin: Vec3, direction: Vec3) -> Option<(f32, bool)> {
        let ray = Ray::new_inf(Vec3A::from(origin), Vec3A::from(direction));
        let mut hit = RayHit::none();
        let found = self.bvh.ray_traverse(ray, &mut hit, |ray, id| self.triangles[self.bvh.primitive_indices[id] as usize].intersect(ray));
        if !found {
            return None;
        }
        let triangle = self.bvh.primitive_indices[hit.primitive_id as usize] as usize;
        Some((hit.t, self.facing[triangle].dot(Vec3A::from(direction)) < 0.0))
    }
}

/// `count` unit vectors spread evenly over the sphere (a Fibonacci lattice).
fn sphere_directions(count: u32) -> impl Iterator<Item = Vec3> {
    let golden = std::f32::consts::PI * (3.0 - 5.0f32.sqrt());
    (0..count).map(move |i| {
        let z = 1.0 - (2 * i + 1) as f32 / count as f32;
        let r = (1.0 - z * z).max(0.0).sqrt();
        let phi = golden * i as f32;
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    })
}

/// What a probe's rays found.
struct Probe {
    at: Vec3,
    /// The fraction of its rays that hit, and of those hits the fraction that face it.
    enclosed: f32,
    facing: f32,
    /// Distance to the nearest hit.
    clearance: f32,
}

impl Probe {
    fn in_room(&self) -> bool {
        self.enclosed >= ENCLOSED && self.facing >= FACING
    }

    /// Whether an interior's eye may stand here: inside what it sees (facing), with surfaces on
    /// most sides, though nearer an open side than a room probe may be.
    fn may_see_from(&self, diagonal: f32) -> bool {
        self.enclosed >= 0.5 && self.facing >= FACING && self.clearance >= CLEARANCE * diagonal
    }
}

fn probe(tracer: &Tracer, at: Vec3) -> Probe {
    let (mut hits, mut facing, mut clearance) = (0u32, 0u32, f32::INFINITY);
    for d in sphere_directions(PROBE_RAYS) {
        if let Some((t, faces)) = tracer.hit(at, d) {
            hits += 1;
            facing += u32::from(faces);
            clearance = clearance.min(t);
        }
    }
    Probe { at, enclosed: hits as f32 / PROBE_RAYS as f32, facing: facing as f32 / hits.max(1) as f32, clearance }
}

/// A view's score, covered fraction² × depth range (p90 − p10 of the depths its rays hit, over
/// the diagonal), and the median depth it sees.
fn score_view(tracer: &Tracer, eye: Vec3, forward: Vec3, fov_y_deg: f32, diagonal: f32) -> (f32, f32) {
    let side = forward.cross(Vec3::Y).try_normalize().unwrap_or(Vec3::X);
    let up = side.cross(forward);
    let tan_v = (fov_y_deg.to_radians() * 0.5).tan();
    let tan_h = tan_v * VIEW_RAYS.0 as f32 / VIEW_RAYS.1 as f32;
    let mut depths = Vec::new();
    for j in 0..VIEW_RAYS.1 {
        for i in 0..VIEW_RAYS.0 {
            let u = ((i as f32 + 0.5) / VIEW_RAYS.0 as f32 * 2.0 - 1.0) * tan_h;
            let v = ((j as f32 + 0.5) / VIEW_RAYS.1 as f32 * 2.0 - 1.0) * tan_v;
            let ray = forward + side * u + up * v;
            let length = ray.length();
            if let Some((t, _)) = tracer.hit(eye, ray / length) {
                depths.push(t / length); // the view depth of the hit
            }
        }
    }
    if depths.len() < 2 {
        return (0.0, 0.0);
    }
    depths.sort_by(f32::total_cmp);
    let at = |q: f32| depths[((depths.len() - 1) as f32 * q).round() as usize];
    let coverage = depths.len() as f32 / (VIEW_RAYS.0 * VIEW_RAYS.1) as f32;
    (coverage * coverage * (at(0.9) - at(0.1)) / diagonal, at(0.5))
}

/// Frames `mesh`: from inside when it is an interior, else from outside (module doc).
pub fn frame(mesh: &Mesh) -> Framing {
    let bounds = mesh.bounds();
    let (lo, hi) = bounds;
    let diagonal = (hi - lo).length();
    // A flat point, or bounds too large for f32 to measure, have no inside to look for.
    let tracer = if diagonal.is_finite() && diagonal > 0.0 { Tracer::new(mesh) } else { None };
    let Some(tracer) = tracer else {
        return Framing { camera: outside(mesh, bounds, OBJECT_DIRECTION.normalize()), kind: FramingKind::Object, rooms: 0, probes: 0 };
    };
    let lattice: Vec<Vec3> = (0..LATTICE[0])
        .flat_map(|i| (0..LATTICE[1]).flat_map(move |j| (0..LATTICE[2]).map(move |k| (i, j, k))))
        .map(|(i, j, k)| {
            let f = |n: u32, of: u32| (n as f32 + 0.5) / of as f32;
            lo + (hi - lo) * Vec3::new(f(i, LATTICE[0]), f(j, LATTICE[1]), f(k, LATTICE[2]))
        })
        .collect();
    let probes: Vec<Probe> = lattice.par_iter().map(|&at| probe(&tracer, at)).collect();
    let rooms = probes.iter().filter(|p| p.in_room()).count();
    if rooms * 3 < probes.len() {
        return Framing { camera: best_outside(&tracer, mesh, bounds), kind: FramingKind::Object, rooms, probes: probes.len() };
    }
    let seeing: Vec<&Probe> = probes.iter().filter(|p| p.may_see_from(diagonal)).collect();
    let eyes = if seeing.is_empty() { probes.iter().filter(|p| p.in_room()).collect() } else { seeing };
    let headings: Vec<Vec3> = [0.0f32, -15.0]
        .iter()
        .flat_map(|pitch| {
            (0..8).map(move |a| {
                let (azimuth, pitch) = ((a as f32 * 45.0).to_radians(), pitch.to_radians());
                Vec3::new(pitch.cos() * azimuth.sin(), pitch.sin(), pitch.cos() * azimuth.cos())
            })
        })
        .collect();
    let views: Vec<(f32, Vec3, Vec3, f32)> = eyes
        .par_iter()
        .flat_map_iter(|p| headings.iter().map(|&h| (p.at, h)))
        .map(|(eye, heading)| {
            let (score, depth) = score_view(&tracer, eye, heading, INTERIOR_FOV, diagonal);
            (score, eye, heading, depth)
        })
        .collect();
    // The first best view, in lattice order: the choice does not depend on the thread count.
    let best = views.iter().fold(views[0], |best, v| if v.0 > best.0 { *v } else { best });
    let (_, eye, heading, depth) = best;
    let target = eye + heading * if depth > 0.0 { depth } else { diagonal * 0.5 };
    Framing { camera: Camera::looking(eye, target, INTERIOR_FOV, bounds), kind: FramingKind::Interior, rooms, probes: probes.len() }
}

/// The best-scoring object view over the candidates: [`OBJECT_DIRECTION`] and its mirror images
/// in the other three quarters around +y, each also at [`OBJECT_HIGH_ELEVATION`]; the first
/// wins a tie.
fn best_outside(tracer: &Tracer, mesh: &Mesh, bounds: (Vec3, Vec3)) -> Camera {
    let diagonal = (bounds.1 - bounds.0).length();
    let first = OBJECT_DIRECTION.normalize();
    let azimuth = first.x.atan2(first.z);
    let candidates = [first.y.asin(), OBJECT_HIGH_ELEVATION.to_radians()].into_iter().flat_map(|elevation| {
        (0..4).map(move |quarter| {
            let a = azimuth + quarter as f32 * std::f32::consts::FRAC_PI_2;
            Vec3::new(elevation.cos() * a.sin(), elevation.sin(), elevation.cos() * a.cos())
        })
    });
    let views: Vec<(f32, Camera)> = candidates
        .map(|back| {
            let camera = outside(mesh, bounds, back);
            let forward = (Vec3::from(camera.target) - Vec3::from(camera.eye)).normalize();
            (score_view(tracer, camera.eye.into(), forward, OBJECT_FOV, diagonal).0, camera)
        })
        .collect();
    views.iter().fold(views[0], |best, v| if v.0 > best.0 { *v } else { best }).1
}

/// The object view along `back` (from the target to the eye): from the nearest distance at which
/// every vertex fits a square frustum of [`OBJECT_FOV`], the eye shifted sideways so that the
/// vertices' extent is centred in the image, with a margin of 5 % of the bounds' radius.
fn outside(mesh: &Mesh, bounds: (Vec3, Vec3), back: Vec3) -> Camera {
    let (lo, hi) = bounds;
    let centre = (lo + hi) * 0.5;
    let radius = ((hi - lo).length() * 0.5).max(1e-6);
    let side = Vec3::Y.cross(back).normalize();
    let up = back.cross(side);
    let tan = (OBJECT_FOV.to_radians() * 0.5).tan();
    // Each vertex q (from the centre) as (across, up, towards the eye).
    let local: Vec<Vec3> = mesh.positions.iter().map(|&p| p - centre).map(|q| Vec3::new(q.dot(side), q.dot(up), q.dot(back))).collect();
    // An eye at (s, u, t) looking along −back holds q when |q.x − s| and |q.y − u| ≤ tan (t − q.z).
    let distance = |s: f32, u: f32| local.iter().map(|q| q.z + (q.x - s).abs().max((q.y - u).abs()) / tan).fold(0.0f32, f32::max);
    let (mut s, mut u) = (0.0f32, 0.0f32);
    let mut t = distance(s, u);
    // Centre the image extents: shift by the middle of the projected range, scaled back to
    // the distance of the centre; three rounds bring it within a few per cent.
    for _ in 0..3 {
        if !(t.is_finite() && t > 0.0) {
            break;
        }
        let (mut x_range, mut y_range) = ((f32::INFINITY, f32::NEG_INFINITY), (f32::INFINITY, f32::NEG_INFINITY));
        for q in &local {
            let depth = (t - q.z).max(1e-6 * radius);
            let (x, y) = ((q.x - s) / depth, (q.y - u) / depth);
            x_range = (x_range.0.min(x), x_range.1.max(x));
            y_range = (y_range.0.min(y), y_range.1.max(y));
        }
        s += (x_range.0 + x_range.1) * 0.5 * t;
        u += (y_range.0 + y_range.1) * 0.5 * t;
        t = distance(s, u);
    }
    let t = if t.is_finite() && t > 0.0 { t + 0.05 * radius } else { radius / (OBJECT_FOV.to_radians() * 0.5).sin() };
    let target = centre + side * s + up * u;
    Camera::looking(target + back * t, target, OBJECT_FOV, bounds)
}
