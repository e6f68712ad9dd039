//! OBJ meshes through `tobj`, with the checks that turn a bad file into an error naming the
//! file and line instead of a garbage image.

use super::normals::{Smoothing, SMOOTHING_ANGLE_DEG};
use super::Mesh;
use crate::error::{Error, Result};
use glam::Vec3;
use std::path::Path;

fn mesh_error(path: &Path, message: impl Into<String>) -> Error {
    Error::Mesh { path: path.to_path_buf(), message: message.into() }
}

/// The smoothing group of each triangle tobj makes, in its order, where the file has `s`
/// lines; `None` where it has none.
type TriangleGroups = Option<Vec<u32>>;

/// Checks the lines tobj would accept too leniently or report without a line number: vertex
/// coordinates that are not finite numbers, face indices that are zero or out of range, a
/// smoothing group that is neither a number nor `off`. Reads what tobj ignores: the smoothing
/// groups (`s`), one per triangle. tobj cuts a face of n corners into n − 2 triangles, in file
/// order, and so does an `l` line of 3 or more corners (it parses `l` as `f`); its objects,
/// concatenated, are the file's faces in order, since it starts a new one only at `o`, `g` and
/// `usemtl` lines.
fn read_lines(path: &Path, text: &str) -> Result<TriangleGroups> {
    // Counts of v, vt, vn so far: OBJ indices refer to what came before.
    let mut counts = [0i64; 3];
    // OBJ's default is `s off`.
    let (mut group, mut has_groups, mut triangle_groups) = (0u32, false, Vec::new());
    for (number, line) in text.lines().enumerate() {
        let line_no = number + 1;
        let mut words = line.split_whitespace();
        let keyword = words.next();
        if keyword == Some("s") {
            group = match words.next() {
                Some("off") => 0,
                Some(word) => word.parse().map_err(|_| mesh_error(path, format!("line {line_no}: smoothing group {word:?} is neither a whole number nor off")))?,
                None => return Err(mesh_error(path, format!("line {line_no}: `s` needs a smoothing group (a whole number, or off)"))),
            };
            has_groups = true;
            continue;
        }
        if keyword == Some("l") {
            let corners = words.count();
            if corners >= 3 {
                triangle_groups.extend(std::iter::repeat_n(group, corners - 2));
            }
            continue;
        }
        let kind = match keyword {
            Some("v") => Some((0, 3)),
            Some("vt") => Some((1, 1)),
            Some("vn") => Some((2, 3)),
            _ => None,
        };
        if let Some((slot, needed)) = kind {
            let coords: Vec<&str> = words.collect();
            let what = keyword.unwrap_or("v");
            if coords.len() < needed {
                return Err(mesh_error(path, format!("line {line_no}: {what} needs {needed} coordinates, found {}", coords.len())));
            }
            for c in &coords[..needed] {
                match c.parse::<f32>() {
                    Ok(v) if v.is_finite() => {}
                    Ok(_) => return Err(mesh_error(path, format!("line {line_no}: {what} coordinate {c:?} is not finite"))),
                    Err(_) => return Err(mesh_error(path, format!("line {line_no}: {what} coordinate {c:?} is not a number"))),
                }
            }
            counts[slot] += 1;
            continue;
        }
        if keyword == Some("f") {
            let corners: Vec<&str> = words.collect();
            if corners.len() < 3 {
                return Err(mesh_error(path, format!("line {line_no}: a face needs at least 3 vertices, found {}", corners.len())));
            }
            triangle_groups.extend(std::iter::repeat_n(group, corners.len() - 2));
            for corner in corners {
                for (slot, index) in corner.split('/').enumerate().take(3) {
                    if index.is_empty() && slot > 0 {
                        continue; // "1//2": no texture coordinate
                    }
                    let names = ["vertex", "texture coordinate", "normal"];
                    let i: i64 = index
                        .parse()
                        .map_err(|_| mesh_error(path, format!("line {line_no}: face index {index:?} is not an integer")))?;
                    let count = counts[slot];
                    let resolved = if i < 0 { count + 1 + i } else { i };
                    if i == 0 || resolved < 1 || resolved > count {
                        return Err(mesh_error(
                            path,
                            format!(
                                "line {line_no}: face {} index {i} is out of range ({} so far: {count}; OBJ indices start at 1)",
                                names[slot], names[slot]
                            ),
                        ));
                    }
                }
            }
        }
    }
    Ok(has_groups.then_some(triangle_groups))
}

/// Loads an OBJ file as one mesh: all objects merged, faces triangulated. The objects that
/// have no normals get them generated ([`Mesh::generate_normals`]): smoothed within the file's
/// smoothing groups where it has `s` lines, else across the edges where faces meet at up to
/// [`SMOOTHING_ANGLE_DEG`], so that a box keeps its faces flat, as a modelling tool imports it.
pub fn load_obj(path: &Path) -> Result<Mesh> {
    let bytes = std::fs::read(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
    let text = std::str::from_utf8(&bytes).map_err(|e| mesh_error(path, format!("not a text (UTF-8) OBJ file: {e}")))?;
    let groups = read_lines(path, text)?;
    let options = tobj::LoadOptions { triangulate: true, single_index: true, ignore_points: true, ignore_lines: true };
    let mut reader = std::io::BufReader::new(text.as_bytes());
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let (models, materials) = tobj::load_obj_buf(&mut reader, &options, |mtl| tobj::load_mtl(dir.join(mtl)))
        .map_err(|e| mesh_error(path, format!("not a valid OBJ file: {e}")))?;
    // A missing or broken MTL file is not fatal: its objects get the default albedo.
    let materials = materials.unwrap_or_default();
    let triangles: usize = models.iter().map(|m| m.mesh.indices.len() / 3).sum();
    if let Some(groups) = &groups {
        if groups.len() != triangles {
            return Err(mesh_error(path, format!("its faces make {triangles} triangles, but {} were counted for the smoothing groups", groups.len())));
        }
    }

    // The objects with normals as they are; those without, together, to generate theirs.
    let (mut mesh, mut without_normals) = (Mesh::default(), Mesh::default());
    let mut groups_without = Vec::new();
    let mut first_triangle = 0;
    for model in &models {
        let m = &model.mesh;
        let has_normals = m.normals.len() == m.positions.len();
        let part = Mesh {
            positions: m.positions.chunks_exact(3).map(|p| Vec3::new(p[0], p[1], p[2])).collect(),
            normals: if has_normals { m.normals.chunks_exact(3).map(|n| Vec3::new(n[0], n[1], n[2])).collect() } else { vec![Vec3::ZERO; m.positions.len() / 3] },
            colors: {
                let diffuse = m.material_id.and_then(|id| materials.get(id)).and_then(|mat| mat.diffuse);
                let albedo = diffuse.map(|d| Vec3::new(d[0], d[1], d[2])).filter(|c| c.is_finite()).unwrap_or(super::DEFAULT_ALBEDO);
                vec![albedo; m.positions.len() / 3]
            },
            indices: m.indices.clone(),
        };
        if let Some(&bad) = part.indices.iter().find(|&&i| i as usize >= part.positions.len()) {
            return Err(mesh_error(path, format!("object {:?}: index {bad} is out of range", model.name)));
        }
        let model_triangles = part.triangle_count();
        if has_normals {
            mesh.append(&part);
        } else {
            without_normals.append(&part);
            if let Some(groups) = &groups {
                groups_without.extend_from_slice(&groups[first_triangle..first_triangle + model_triangles]);
            }
        }
        first_triangle += model_triangles;
    }
    if triangles == 0 {
        return Err(mesh_error(path, "the file has no faces"));
    }
    if without_normals.triangle_count() > 0 {
        let smoothing = match groups {
            Some(_) => Smoothing::Groups(&groups_without),
            None => Smoothing::Angle(SMOOTHING_ANGLE_DEG.to_radians()),
        };
        without_normals.generate_normals(smoothing);
        mesh.append(&without_normals);
    }
    for n in &mut mesh.normals {
        if !n.is_finite() {
            *n = Vec3::ZERO; // replaced by the face normal in the G-buffer pass
        }
    }
    Ok(mesh)
}
