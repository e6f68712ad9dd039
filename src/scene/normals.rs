//! Normals for a model whose file has none, as the format or the modelling tools say they are
//! meant: flat for a glTF primitive without `NORMAL` (glTF 2.0 §3.7.2.1: "client
//! implementations MUST calculate flat normals"), an OBJ's smoothing groups where it has them,
//! and otherwise smooth only across edges where the faces meet at under
//! [`SMOOTHING_ANGLE_DEG`], so that a box keeps its faces flat and a tessellated sphere is
//! round.
//!
//! Faces meet where their corners share a position (bit for bit), not only a vertex index: an
//! OBJ's `v` may be split into several vertices by its texture coordinates, and a seam there
//! is not an edge of the surface. Each corner's normal is the sum of the unit normals of the
//! faces at its position that it is smoothed with, weighted by the angle of their corner there
//! (Thürmer and Wüthrich 1998, what Blender does): unlike an area weight it does not change when
//! a polygon is cut into triangles differently, and the loaders' polygons are cut into fans.
//! Where two corners of one vertex get different normals the vertex is split.

use super::{Mesh, DEFAULT_ALBEDO};
use glam::Vec3;
use std::collections::HashMap;

/// The largest angle between two faces' normals across which an OBJ without smoothing groups
/// is smoothed, degrees: Blender's default ("Smooth by Angle", formerly Auto Smooth). A box's
/// 90° edges stay sharp; a circle of 12 or more segments (30° each) is smooth. A circle of
/// fewer segments is shaded faceted, as it is in Blender.
pub const SMOOTHING_ANGLE_DEG: f32 = 30.0;

/// Which faces a corner's normal is smoothed over.
#[derive(Clone, Copy, Debug)]
pub enum Smoothing<'a> {
    /// None: every face flat.
    Flat,
    /// A smoothing group per triangle (OBJ `s`): faces of one group are smoothed where they meet;
    /// group 0 (`s off`) is flat.
    Groups(&'a [u32]),
    /// Faces whose normals differ by at most this angle (radians) are smoothed where they meet.
    Angle(f32),
}

impl Mesh {
    /// Replaces the normals by ones generated as `smoothing` says, splitting a vertex where the
    /// corners that share it get different normals. The first `positions.len()` vertices stay
    /// where they were (each with the normal of its first corner); split-off copies are
    /// appended. A corner with no area around it gets a zero normal, which the G-buffer pass
    /// replaces by the face normal. `Groups` needs one group per triangle.
    pub fn generate_normals(&mut self, smoothing: Smoothing) {
        let triangles = self.triangle_count();
        if let Smoothing::Groups(groups) = smoothing {
            assert_eq!(groups.len(), triangles, "one smoothing group per triangle");
        }
        let corner_position = |c: usize| self.positions[self.indices[c] as usize];
        // Per triangle, its unit normal (zero where it has no area); per corner, its angle.
        let mut face_normals = Vec::with_capacity(triangles);
        let mut corner_angles = Vec::with_capacity(3 * triangles);
        for t in 0..triangles {
            let [a, b, c] = [0, 1, 2].map(|k| corner_position(3 * t + k));
            face_normals.push(unit((b - a).cross(c - a)));
            for (p, q, r) in [(a, b, c), (b, c, a), (c, a, b)] {
                let (u, v) = (q - p, r - p);
                let angle = u.cross(v).length().atan2(u.dot(v));
                corner_angles.push(if angle.is_finite() { angle } else { 0.0 });
            }
        }
        // The corners at each position, grouped (counting sort by position id).
        let mut ids: HashMap<[u32; 3], u32> = HashMap::new();
        let corner_ids: Vec<u32> = (0..3 * triangles)
            .map(|c| {
                // +0.0 turns −0 into +0: the same point either way.
                let key = (corner_position(c) + Vec3::ZERO).to_array().map(f32::to_bits);
                let next = ids.len() as u32;
                *ids.entry(key).or_insert(next)
            })
            .collect();
        let mut starts = vec![0usize; ids.len() + 1];
        for &id in &corner_ids {
            starts[id as usize + 1] += 1;
        }
        for i in 0..ids.len() {
            starts[i + 1] += starts[i];
        }
        let mut fill = starts.clone();
        let mut corners_at = vec![0usize; corner_ids.len()];
        for (c, &id) in corner_ids.iter().enumerate() {
            corners_at[fill[id as usize]] = c;
            fill[id as usize] += 1;
        }
        let cos_limit = match smoothing {
            Smoothing::Angle(angle) => angle.cos(),
            _ => 1.0,
        };
        let smoothed_with = |t: usize, other: usize| match smoothing {
            Smoothing::Flat => t == other,
            Smoothing::Groups(groups) => t == other || (groups[t] != 0 && groups[t] == groups[other]),
            Smoothing::Angle(_) => face_normals[t].dot(face_normals[other]) >= cos_limit,
        };
        let corner_normal = |c: usize| {
            let t = c / 3;
            if let Smoothing::Flat = smoothing {
                return face_normals[t];
            }
            let id = corner_ids[c] as usize;
            let mut sum = Vec3::ZERO;
            for &other in &corners_at[starts[id]..starts[id + 1]] {
                if smoothed_with(t, other / 3) {
                    sum += corner_angles[other] * face_normals[other / 3];
                }
            }
            unit(sum)
        };

        let original = self.positions.len();
        let mut normals: Vec<Option<Vec3>> = vec![None; original];
        // (vertex, normal's bits) → the copy of the vertex that carries that normal.
        let mut copies: HashMap<(u32, [u32; 3]), u32> = HashMap::new();
        let mut new_indices = Vec::with_capacity(self.indices.len());
        let mut appended: Vec<(u32, Vec3)> = Vec::new();
        for c in 0..3 * triangles {
            let vertex = self.indices[c];
            let n = corner_normal(c);
            let index = match normals[vertex as usize] {
                None => {
                    normals[vertex as usize] = Some(n);
                    vertex
                }
                Some(first) if first.to_array().map(f32::to_bits) == n.to_array().map(f32::to_bits) => vertex,
                Some(_) => *copies.entry((vertex, n.to_array().map(f32::to_bits))).or_insert_with(|| {
                    appended.push((vertex, n));
                    (original + appended.len() - 1) as u32
                }),
            };
            new_indices.push(index);
        }
        self.colors = (0..original).map(|v| self.colors.get(v).copied().unwrap_or(DEFAULT_ALBEDO)).collect();
        self.normals = normals.into_iter().map(|n| n.unwrap_or(Vec3::ZERO)).collect();
        for (vertex, n) in appended {
            let v = vertex as usize;
            self.positions.push(self.positions[v]);
            self.colors.push(self.colors[v]);
            self.normals.push(n);
        }
        self.indices = new_indices;
    }
}

/// `v` scaled to unit length, or zero where it has none. A division rather than
/// `normalize_or_zero`'s multiplication by the reciprocal: an axis-aligned sum comes out as the
/// axis exactly.
fn unit(v: Vec3) -> Vec3 {
    let length = v.length();
    if length > 0.0 && length.is_finite() {
        v / length
    } else {
        Vec3::ZERO
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles sharing the edge A = (0,0,0) to B = (0,0,−1): the first in the xz plane
    /// facing +y, the second folded up about the edge by `fold_deg`, so that its normal is +y
    /// turned by that angle about z, (−sin, cos, 0). Both have the same corner angles at A (90°)
    /// and at B (45°), so smoothed the shared corners' normal is the bisector.
    fn folded(fold_deg: f32) -> Mesh {
        let (s, c) = fold_deg.to_radians().sin_cos();
        Mesh {
            positions: vec![Vec3::new(-1.0, 0.0, 0.0), Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0), Vec3::new(c, s, 0.0)],
            indices: vec![0, 1, 2, 1, 3, 2],
            ..Mesh::default()
        }
    }

    fn corner_normals(mesh: &Mesh) -> Vec<Vec3> {
        mesh.indices.iter().map(|&i| mesh.normals[i as usize]).collect()
    }

    #[test]
    fn flat_normals_split_every_shared_vertex() {
        let mut mesh = folded(40.0);
        mesh.generate_normals(Smoothing::Flat);
        let normals = corner_normals(&mesh);
        assert_eq!(mesh.positions.len(), 6, "the two shared vertices are split");
        assert!(normals[..3].iter().all(|&n| n == Vec3::Y), "{normals:?}");
        let (s, c) = 40f32.to_radians().sin_cos();
        assert!(normals[3..].iter().all(|n| (*n - Vec3::new(-s, c, 0.0)).length() < 1e-6), "{normals:?}");
    }

    /// Across an edge under the threshold the two faces share one normal at its ends: the
    /// angle-weighted mean, which for two faces with the same corner angle is the bisector.
    #[test]
    fn faces_under_the_threshold_are_smoothed_and_over_it_stay_flat() {
        let threshold = SMOOTHING_ANGLE_DEG.to_radians();
        let mut gentle = folded(20.0);
        gentle.generate_normals(Smoothing::Angle(threshold));
        assert_eq!(gentle.positions.len(), 4, "nothing split");
        let bisector = Vec3::new(-10f32.to_radians().sin(), 10f32.to_radians().cos(), 0.0);
        for shared in [1, 2] {
            assert!((gentle.normals[shared] - bisector).length() < 1e-6, "vertex {shared}: {}", gentle.normals[shared]);
        }
        assert_eq!(gentle.normals[0], Vec3::Y, "a corner of the first face alone");
        let mut sharp = folded(40.0);
        sharp.generate_normals(Smoothing::Angle(threshold));
        assert_eq!(corner_normals(&sharp)[..3], [Vec3::Y; 3], "a 40° fold stays flat");
    }

    #[test]
    fn smoothing_groups_smooth_within_a_group_only() {
        for (groups, smooth) in [([1, 1], true), ([1, 2], false), ([0, 0], false)] {
            let mut mesh = folded(60.0);
            mesh.generate_normals(Smoothing::Groups(&groups));
            let first_face = &corner_normals(&mesh)[..3];
            assert_eq!(first_face != [Vec3::Y; 3], smooth, "groups {groups:?}: {first_face:?}");
        }
    }
}
