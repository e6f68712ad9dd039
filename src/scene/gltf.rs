//! glTF 2.0 scenes (`.gltf` with external or embedded buffers, and `.glb`) through the `gltf`
//! crate's JSON schema and GLB container: every triangle primitive of every mesh in the default
//! scene, placed by the node hierarchy, with the material's base colour and the file's
//! perspective cameras.
//!
//! The document is read from the deserialised JSON directly, every index looked up with a
//! check, rather than through `gltf::Document`: its validation indexes the accessors a primitive
//! names before it has checked them (a file can make it panic), and its wrappers unwrap what
//! validation does not cover (a camera whose `type` names the projection it lacks). Every
//! accessor is bounds-checked against its buffer view and buffer before a byte is read, so a bad
//! file is an error that names the file and the accessor, primitive or node, never a panic.

use super::{Camera, Mesh, Smoothing, DEFAULT_ALBEDO};
use crate::error::{Error, Result};
use glam::{Mat3, Mat4, Quat, Vec3};
use ::gltf::json::accessor::{ComponentType, Type};
use ::gltf::json::mesh::{Mode, Semantic};
use ::gltf::json::validation::Checked;
use ::gltf::json::Root;
use std::borrow::Cow;
use std::path::Path;

fn gltf_error(path: &Path, message: impl Into<String>) -> Error {
    Error::Mesh { path: path.to_path_buf(), message: message.into() }
}

/// What a glTF file's default scene gives the renderer.
#[derive(Clone, Debug)]
pub struct GltfScene {
    /// Every triangle primitive, in world space.
    pub mesh: Mesh,
    /// The perspective cameras of the default scene, in the order the hierarchy is walked
    /// (depth first, children in order).
    pub cameras: Vec<Camera>,
    /// Primitives of points or lines: they have no surface to occlude or be occluded.
    pub skipped_primitives: usize,
    /// Orthographic cameras: a pinhole camera cannot stand for them.
    pub skipped_cameras: usize,
}

impl GltfScene {
    /// One line that says what the loader left out, if it left anything out.
    pub fn skipped_note(&self, path: &Path) -> Option<String> {
        let mut parts = Vec::new();
        if self.skipped_primitives > 0 {
            parts.push(format!("{} point or line primitive(s)", self.skipped_primitives));
        }
        if self.skipped_cameras > 0 {
            parts.push(format!("{} orthographic camera(s)", self.skipped_cameras));
        }
        (!parts.is_empty()).then(|| format!("{}: skipped {} (only triangles and perspective cameras are read)", path.display(), parts.join(" and ")))
    }
}

/// Loads a glTF 2.0 file (`.gltf` or `.glb`); buffers named by a relative URI are read from the
/// file's folder.
pub fn load_gltf(path: &Path) -> Result<GltfScene> {
    let bytes = std::fs::read(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
    let (json, blob) = split_container(path, &bytes)?;
    let json = json.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&json); // a BOM, which some writers emit
    let root: Root = ::gltf::json::deserialize::from_slice(json).map_err(|e| gltf_error(path, format!("not valid glTF JSON: {e}")))?;
    if let Some(ext) = root.extensions_required.first() {
        return Err(gltf_error(path, format!("the file requires the extension {ext}, which sepao does not support")));
    }
    let buffers = load_buffers(path, &root, blob.as_deref())?;
    let file = File { path, root: &root, buffers };
    file.walk_default_scene()
}

/// Splits a GLB into its JSON and BIN chunks (the `gltf` crate's reader, after the header
/// checks it lacks); any other file is all JSON.
fn split_container<'a>(path: &Path, bytes: &'a [u8]) -> Result<(Cow<'a, [u8]>, Option<Cow<'a, [u8]>>)> {
    if !bytes.starts_with(b"glTF") {
        return Ok((Cow::Borrowed(bytes), None));
    }
    let word = |at: usize| bytes.get(at..at + 4).map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]));
    let (Some(version), Some(length)) = (word(4), word(8)) else {
        return Err(gltf_error(path, format!("truncated GLB: {} bytes, shorter than its 12-byte header", bytes.len())));
    };
    if version != 2 {
        return Err(gltf_error(path, format!("GLB version {version}; only glTF 2.0 is read")));
    }
    // Checked here: the crate subtracts the header's size from this length unchecked.
    let length = length as usize;
    if length < 12 || length > bytes.len() {
        return Err(gltf_error(path, format!("truncated GLB: the header says {length} bytes, the file has {}", bytes.len())));
    }
    let glb = ::gltf::Glb::from_slice(&bytes[..length]).map_err(|e| gltf_error(path, format!("not a valid GLB: {e}")))?;
    Ok((glb.json, glb.bin))
}

/// Every buffer's bytes: the GLB's BIN chunk, a base64 `data:` URI, or a file beside this one.
fn load_buffers<'a>(path: &Path, root: &Root, blob: Option<&'a [u8]>) -> Result<Vec<Cow<'a, [u8]>>> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut buffers = Vec::with_capacity(root.buffers.len());
    for (i, buffer) in root.buffers.iter().enumerate() {
        let what = format!("buffer {i}");
        let data = match buffer.uri.as_deref() {
            None => match (i, blob) {
                (0, Some(blob)) => Cow::Borrowed(blob),
                (0, None) => return Err(gltf_error(path, format!("{what} has no uri and the file has no GLB BIN chunk"))),
                _ => return Err(gltf_error(path, format!("{what} has no uri; only buffer 0 may be the GLB's BIN chunk"))),
            },
            Some(uri) if uri.starts_with("data:") => Cow::Owned(decode_data_uri(uri).map_err(|e| gltf_error(path, format!("{what}: its data URI is not read: {e}")))?),
            Some(uri) if uri.contains("://") => return Err(gltf_error(path, format!("{what}: cannot read {uri:?} (only files beside the glTF and data URIs are read)"))),
            Some(uri) => {
                let name = percent_decode(uri).map_err(|e| gltf_error(path, format!("{what}: URI {uri:?} is not a valid percent-encoded path: {e}")))?;
                let file = dir.join(&name);
                Cow::Owned(std::fs::read(&file).map_err(|e| gltf_error(path, format!("{what}: cannot read {} ({e})", file.display())))?)
            }
        };
        let length = buffer.byte_length.0;
        if (data.len() as u64) < length {
            return Err(gltf_error(path, format!("{what} holds {} bytes; its byteLength says {length}", data.len())));
        }
        buffers.push(data);
    }
    Ok(buffers)
}

/// The bytes of a `data:[<type>];base64,<data>` URI (RFC 2397), or what is wrong with it. The
/// standard alphabet (RFC 4648 §4) is what glTF writers use; the URL-safe one is read too, and
/// padding may be left out.
fn decode_data_uri(uri: &str) -> std::result::Result<Vec<u8>, String> {
    use base64::engine::general_purpose::{STANDARD_PAD_INDIFFERENT, URL_SAFE_PAD_INDIFFERENT};
    use base64::Engine;
    let (header, data) = uri.strip_prefix("data:").and_then(|rest| rest.split_once(',')).ok_or("not a data: URI with a comma before its data")?;
    if !header.ends_with(";base64") {
        return Err(format!("its header {header:?} does not end in \";base64\""));
    }
    STANDARD_PAD_INDIFFERENT
        .decode(data)
        .or_else(|standard| URL_SAFE_PAD_INDIFFERENT.decode(data).map_err(|_| standard))
        .map_err(|e| format!("not base64 data: {e}"))
}

/// A relative URI's path, `%XX` escapes decoded (RFC 3986 §2.1), or what is wrong with it. A
/// `%` that does not start an escape is an error rather than part of the name: the URI is
/// malformed, and the file it would name is not the one the writer meant.
fn percent_decode(uri: &str) -> std::result::Result<String, String> {
    let bytes = uri.as_bytes();
    if let Some(at) = (0..bytes.len()).find(|&i| bytes[i] == b'%' && !bytes.get(i + 1..i + 3).is_some_and(|h| h.iter().all(u8::is_ascii_hexdigit))) {
        return Err(format!("the % at byte {at} is not followed by two hex digits"));
    }
    percent_encoding::percent_decode_str(uri).decode_utf8().map(|name| name.into_owned()).map_err(|e| format!("its escapes decode to bytes that are not UTF-8 ({e})"))
}

/// The element layout an accessor is read as.
#[derive(Clone, Copy, PartialEq)]
enum Element {
    Vec3F32,
    Vec4F32,
    /// Normalised unsigned integers, 3 or 4 of them (colours).
    UnormU8(usize),
    UnormU16(usize),
    /// Indices.
    ScalarU8,
    ScalarU16,
    ScalarU32,
}

impl Element {
    fn of(component: ComponentType, kind: Type) -> Option<Element> {
        Some(match (component, kind) {
            (ComponentType::F32, Type::Vec3) => Element::Vec3F32,
            (ComponentType::F32, Type::Vec4) => Element::Vec4F32,
            (ComponentType::U8, Type::Vec3) => Element::UnormU8(3),
            (ComponentType::U8, Type::Vec4) => Element::UnormU8(4),
            (ComponentType::U16, Type::Vec3) => Element::UnormU16(3),
            (ComponentType::U16, Type::Vec4) => Element::UnormU16(4),
            (ComponentType::U8, Type::Scalar) => Element::ScalarU8,
            (ComponentType::U16, Type::Scalar) => Element::ScalarU16,
            (ComponentType::U32, Type::Scalar) => Element::ScalarU32,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Element::Vec3F32 => 12,
            Element::Vec4F32 => 16,
            Element::UnormU8(n) => n,
            Element::UnormU16(n) => 2 * n,
            Element::ScalarU8 => 1,
            Element::ScalarU16 => 2,
            Element::ScalarU32 => 4,
        }
    }

    /// A vector element's components as f32 (normalised integers to [0, 1]).
    fn read(self, bytes: &[u8], out: &mut [f32; 4]) {
        let f32_at = |i: usize| f32::from_le_bytes([bytes[4 * i], bytes[4 * i + 1], bytes[4 * i + 2], bytes[4 * i + 3]]);
        let u16_at = |i: usize| u16::from_le_bytes([bytes[2 * i], bytes[2 * i + 1]]);
        match self {
            Element::Vec3F32 | Element::Vec4F32 => (0..self.size() / 4).for_each(|i| out[i] = f32_at(i)),
            Element::UnormU8(n) => (0..n).for_each(|i| out[i] = f32::from(bytes[i]) / 255.0),
            Element::UnormU16(n) => (0..n).for_each(|i| out[i] = f32::from(u16_at(i)) / 65535.0),
            // Indices are read exactly, as integers, by `File::indices`.
            Element::ScalarU8 | Element::ScalarU16 | Element::ScalarU32 => {}
        }
    }
}

/// Names for `Element` sets in errors.
fn type_name(component: &Checked<::gltf::json::accessor::GenericComponentType>, kind: &Checked<Type>) -> String {
    let component = match component {
        Checked::Valid(c) => match c.0 {
            ComponentType::I8 => "BYTE",
            ComponentType::U8 => "UNSIGNED_BYTE",
            ComponentType::I16 => "SHORT",
            ComponentType::U16 => "UNSIGNED_SHORT",
            ComponentType::U32 => "UNSIGNED_INT",
            ComponentType::F32 => "FLOAT",
        },
        Checked::Invalid => "an invalid component type",
    };
    let kind = match kind {
        Checked::Valid(t) => match t {
            Type::Scalar => "SCALAR",
            Type::Vec2 => "VEC2",
            Type::Vec3 => "VEC3",
            Type::Vec4 => "VEC4",
            Type::Mat2 => "MAT2",
            Type::Mat3 => "MAT3",
            Type::Mat4 => "MAT4",
        },
        Checked::Invalid => "an invalid type",
    };
    format!("{kind} of {component}")
}

/// The parsed file with its buffers.
struct File<'a> {
    path: &'a Path,
    root: &'a Root,
    buffers: Vec<Cow<'a, [u8]>>,
}

/// What is being read, for errors: "mesh 0 (\"Cube\") primitive 1".
struct At(String);

impl File<'_> {
    fn error(&self, message: impl Into<String>) -> Error {
        gltf_error(self.path, message)
    }

    /// An accessor's bytes, its stride and count, after checking its type against `allowed` and
    /// its extent against its buffer view and buffer.
    fn accessor(&self, at: &At, role: &str, index: usize, allowed: &[Element]) -> Result<(Element, &[u8], usize, usize)> {
        let name = format!("{}: {role} accessor {index}", at.0);
        let accessor = self.root.accessors.get(index).ok_or_else(|| self.error(format!("{name} does not exist ({} accessors)", self.root.accessors.len())))?;
        if accessor.sparse.is_some() {
            return Err(self.error(format!("{name} is sparse, which sepao does not support")));
        }
        let element = match (&accessor.component_type, &accessor.type_) {
            (Checked::Valid(c), Checked::Valid(t)) => Element::of(c.0, *t).filter(|e| allowed.contains(e)),
            _ => None,
        };
        let Some(element) = element else {
            let wanted: Vec<String> = allowed.iter().map(|e| element_name(*e)).collect();
            return Err(self.error(format!(
                "{name} is {}; {role} must be {}",
                type_name(&accessor.component_type, &accessor.type_),
                wanted.join(" or ")
            )));
        };
        let Some(view_index) = accessor.buffer_view else {
            return Err(self.error(format!("{name} has no bufferView")));
        };
        let view = self.root.buffer_views.get(view_index.value()).ok_or_else(|| self.error(format!("{name}: buffer view {view_index} does not exist")))?;
        let buffer = self.buffers.get(view.buffer.value()).ok_or_else(|| self.error(format!("{name}: buffer view {view_index} names buffer {}, which does not exist", view.buffer)))?;
        let view_start = view.byte_offset.map_or(0, |o| o.0);
        let view_end = view_start.checked_add(view.byte_length.0).filter(|&end| end <= buffer.len() as u64).ok_or_else(|| {
            self.error(format!("{name}: buffer view {view_index} (bytes {view_start} + {}) lies outside buffer {} ({} bytes)", view.byte_length.0, view.buffer, buffer.len()))
        })?;
        let size = element.size() as u64;
        let stride = view.byte_stride.map_or(size, |s| s.0 as u64);
        if stride < size {
            return Err(self.error(format!("{name}: byteStride {stride} is shorter than its {size}-byte element")));
        }
        let count = accessor.count.0;
        let offset = accessor.byte_offset.map_or(0, |o| o.0);
        let needed = if count == 0 { Some(0) } else { (count - 1).checked_mul(stride).and_then(|n| n.checked_add(size)) };
        let fits = needed.and_then(|n| n.checked_add(offset)).is_some_and(|end| end <= view_end - view_start);
        if !fits {
            return Err(self.error(format!(
                "{name} reads {count} elements of {size} bytes (stride {stride}) from byte {offset} of buffer view {view_index}, which holds {} bytes",
                view_end - view_start
            )));
        }
        // In range: offset + needed ≤ view length ≤ buffer length, all below usize::MAX.
        let start = (view_start + offset) as usize;
        Ok((element, &buffer[start..(view_end as usize)], stride as usize, count as usize))
    }

    /// A VEC3 float attribute, every element finite.
    fn vec3s(&self, at: &At, role: &str, index: usize) -> Result<Vec<Vec3>> {
        let (element, data, stride, count) = self.accessor(at, role, index, &[Element::Vec3F32])?;
        let mut v = [0.0f32; 4];
        let mut out = Vec::with_capacity(count);
        for i in 0..count {
            element.read(&data[i * stride..], &mut v);
            let p = Vec3::new(v[0], v[1], v[2]);
            if !p.is_finite() {
                return Err(self.error(format!("{}: {role} accessor {index}: element {i} is not finite ({}, {}, {})", at.0, p.x, p.y, p.z)));
            }
            out.push(p);
        }
        Ok(out)
    }

    /// COLOR_0: RGB or RGBA, float or normalised unsigned integers (the alpha is not used).
    fn colors(&self, at: &At, index: usize) -> Result<Vec<Vec3>> {
        let allowed = [Element::Vec3F32, Element::Vec4F32, Element::UnormU8(3), Element::UnormU8(4), Element::UnormU16(3), Element::UnormU16(4)];
        let (element, data, stride, count) = self.accessor(at, "COLOR_0", index, &allowed)?;
        let mut v = [0.0f32; 4];
        let mut out = Vec::with_capacity(count);
        for i in 0..count {
            element.read(&data[i * stride..], &mut v);
            let c = Vec3::new(v[0], v[1], v[2]);
            if !(c.is_finite() && c.min_element() >= 0.0) {
                return Err(self.error(format!("{}: COLOR_0 accessor {index}: element {i} is not a finite, non-negative colour", at.0)));
            }
            out.push(c);
        }
        Ok(out)
    }

    /// Indices, each checked against the vertex count.
    fn indices(&self, at: &At, index: usize, vertices: usize) -> Result<Vec<u32>> {
        let allowed = [Element::ScalarU8, Element::ScalarU16, Element::ScalarU32];
        let (element, data, stride, count) = self.accessor(at, "indices", index, &allowed)?;
        let mut out = Vec::with_capacity(count);
        for i in 0..count {
            let b = &data[i * stride..];
            let value = match element {
                Element::ScalarU8 => u32::from(b[0]),
                Element::ScalarU16 => u32::from(u16::from_le_bytes([b[0], b[1]])),
                _ => u32::from_le_bytes([b[0], b[1], b[2], b[3]]),
            };
            if value as usize >= vertices {
                return Err(self.error(format!("{}: indices accessor {index}: index {value} (element {i}) is out of range (POSITION has {vertices} vertices)", at.0)));
            }
            out.push(value);
        }
        Ok(out)
    }

    fn walk_default_scene(&self) -> Result<GltfScene> {
        let root = self.root;
        let scene_index = root.scene.map_or(0, |s| s.value());
        let scene = root.scenes.get(scene_index).ok_or_else(|| match root.scene {
            Some(_) => self.error(format!("the default scene {scene_index} does not exist ({} scenes)", root.scenes.len())),
            None => self.error("the file has no scene"),
        })?;
        let mut out = GltfScene { mesh: Mesh::default(), cameras: Vec::new(), skipped_primitives: 0, skipped_cameras: 0 };
        // Cameras whose far plane the file leaves open, closed once the bounds are known.
        let mut open_far = Vec::new();
        let mut visited = vec![false; root.nodes.len()];
        // Depth first, children in order; a stack, so that a deep hierarchy cannot overflow ours.
        let mut stack: Vec<(usize, Mat4)> = scene.nodes.iter().rev().map(|n| (n.value(), Mat4::IDENTITY)).collect();
        while let Some((index, parent)) = stack.pop() {
            let node = root.nodes.get(index).ok_or_else(|| self.error(format!("node {index} does not exist ({} nodes)", root.nodes.len())))?;
            if std::mem::replace(&mut visited[index], true) {
                return Err(self.error(format!("node {index} is reached twice in scene {scene_index} (a glTF node hierarchy is a tree)")));
            }
            let local = match node.matrix {
                Some(m) => Mat4::from_cols_array(&m),
                None => Mat4::from_scale_rotation_translation(
                    Vec3::from(node.scale.unwrap_or([1.0; 3])),
                    Quat::from_array(node.rotation.unwrap_or_default().0).normalize(),
                    Vec3::from(node.translation.unwrap_or([0.0; 3])),
                ),
            };
            let world = parent * local;
            if !world.is_finite() {
                return Err(self.error(format!("node {index}: its transform is not finite (or its rotation is a zero quaternion)")));
            }
            if let Some(mesh) = node.mesh {
                self.add_mesh(&mut out, mesh.value(), index, &world)?;
            }
            if let Some(camera) = node.camera {
                if let Some(c) = self.camera(camera.value(), index, &world)? {
                    if c.far.is_nan() {
                        open_far.push(out.cameras.len());
                    }
                    out.cameras.push(c);
                } else {
                    out.skipped_cameras += 1;
                }
            }
            for child in node.children.iter().flatten().rev() {
                stack.push((child.value(), world));
            }
        }
        if out.mesh.triangle_count() == 0 {
            return Err(self.error(format!("scene {scene_index} has no triangles")));
        }
        let bounds = out.mesh.bounds();
        // An open far plane (an infinite projection) from the bounds, as every camera the
        // scene module fits; the file's near plane stays.
        for i in open_far {
            let c = &mut out.cameras[i];
            let mut fitted = *c;
            fitted.fit_clip_planes(bounds);
            c.far = fitted.far.max(c.near * 2.0);
        }
        Ok(out)
    }

    fn add_mesh(&self, out: &mut GltfScene, index: usize, node: usize, world: &Mat4) -> Result<()> {
        let mesh = self.root.meshes.get(index).ok_or_else(|| self.error(format!("node {node}: mesh {index} does not exist ({} meshes)", self.root.meshes.len())))?;
        let label = match &mesh.name {
            Some(name) => format!("mesh {index} ({name:?})"),
            None => format!("mesh {index}"),
        };
        // Normals by the inverse transpose: a non-uniform scale would tilt them otherwise. A
        // mirroring transform turns the triangles inside out; their order is flipped back so
        // that generated normals face the way the file's would.
        let linear = Mat3::from_mat4(*world);
        let normal_matrix = linear.inverse().transpose();
        let mirrored = linear.determinant() < 0.0;
        if !normal_matrix.is_finite() {
            return Ok(()); // a zero scale, how files hide a node: no area to render
        }
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let at = At(format!("{label} primitive {p}"));
            let mode = match primitive.mode {
                Checked::Valid(mode) => mode,
                Checked::Invalid => return Err(self.error(format!("{}: invalid mode", at.0))),
            };
            if matches!(mode, Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip) {
                out.skipped_primitives += 1;
                continue;
            }
            if primitive.targets.as_ref().is_some_and(|t| !t.is_empty()) {
                return Err(self.error(format!("{}: has morph targets, which sepao does not support", at.0)));
            }
            let attribute = |semantic: Semantic| primitive.attributes.get(&Checked::Valid(semantic)).map(|a| a.value());
            let position = attribute(Semantic::Positions).ok_or_else(|| self.error(format!("{}: has no POSITION attribute", at.0)))?;
            let mut part = Mesh { positions: self.vec3s(&at, "POSITION", position)?, ..Mesh::default() };
            let vertices = part.positions.len();
            let has_normals = match attribute(Semantic::Normals) {
                Some(normal) => {
                    part.normals = self.vec3s(&at, "NORMAL", normal)?;
                    if part.normals.len() != vertices {
                        return Err(self.error(format!("{}: NORMAL accessor {normal} has {} elements, POSITION {vertices}", at.0, part.normals.len())));
                    }
                    true
                }
                None => false,
            };
            part.colors = self.base_colors(&at, primitive, vertices)?;
            let corners = match primitive.indices {
                Some(i) => self.indices(&at, i.value(), vertices)?,
                None => (0..vertices as u32).collect(),
            };
            part.indices = triangles(mode, &corners).ok_or_else(|| self.error(format!("{}: {} indices are not a whole number of triangles", at.0, corners.len())))?;
            if mirrored {
                part.indices.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
            }
            // Under the identity the file's vertex data is kept bit for bit (x·1 + 0 would turn
            // −0 into +0, and renormalising moves a unit normal by an ulp).
            let identity = *world == Mat4::IDENTITY;
            if !identity {
                for v in &mut part.positions {
                    *v = world.transform_point3(*v);
                }
            }
            if let Some(bad) = part.positions.iter().position(|v| !v.is_finite()) {
                return Err(self.error(format!("{}: vertex {bad} leaves the float range under node {node}'s transform", at.0)));
            }
            if has_normals && !identity {
                for n in &mut part.normals {
                    let m = (normal_matrix * *n).normalize_or_zero();
                    // Zero or non-finite: the G-buffer pass uses the face normal.
                    *n = if m.is_finite() { m } else { Vec3::ZERO };
                }
            } else if !has_normals {
                // Flat, as glTF 2.0 §3.7.2.1 requires of a primitive without NORMAL; in world
                // space, after the transform, so a non-uniform scale needs no care.
                part.generate_normals(Smoothing::Flat);
            }
            if out.mesh.positions.len() + part.positions.len() > u32::MAX as usize {
                return Err(self.error(format!("{}: the scene has more than {} vertices", at.0, u32::MAX)));
            }
            out.mesh.append(&part);
        }
        Ok(())
    }

    /// The albedo of each vertex: the material's base colour factor (linear RGB) times COLOR_0
    /// where the primitive has one. A primitive without a material gets the glTF default
    /// material's factor of 1 when it has COLOR_0, else the project's [`DEFAULT_ALBEDO`].
    fn base_colors(&self, at: &At, primitive: &::gltf::json::mesh::Primitive, vertices: usize) -> Result<Vec<Vec3>> {
        let color = primitive.attributes.get(&Checked::Valid(Semantic::Colors(0))).map(|a| a.value());
        let factor = match primitive.material {
            Some(m) => {
                let material = self.root.materials.get(m.value()).ok_or_else(|| self.error(format!("{}: material {m} does not exist", at.0)))?;
                let f = material.pbr_metallic_roughness.base_color_factor.0;
                let rgb = Vec3::new(f[0], f[1], f[2]);
                if !(rgb.is_finite() && rgb.min_element() >= 0.0) {
                    return Err(self.error(format!("{}: material {m}'s baseColorFactor is not finite and non-negative", at.0)));
                }
                rgb
            }
            None if color.is_some() => Vec3::ONE,
            None => DEFAULT_ALBEDO,
        };
        match color {
            Some(index) => {
                let colors = self.colors(at, index)?;
                if colors.len() != vertices {
                    return Err(self.error(format!("{}: COLOR_0 accessor {index} has {} elements, POSITION {vertices}", at.0, colors.len())));
                }
                Ok(colors.into_iter().map(|c| factor * c).collect())
            }
            None => Ok(vec![factor; vertices]),
        }
    }

    /// A perspective camera at the node, looking down its -z with +y up; `None` for an
    /// orthographic one. A far plane the file leaves open is NaN here, closed by the caller.
    fn camera(&self, index: usize, node: usize, world: &Mat4) -> Result<Option<Camera>> {
        let camera = self.root.cameras.get(index).ok_or_else(|| self.error(format!("node {node}: camera {index} does not exist ({} cameras)", self.root.cameras.len())))?;
        let Some(p) = &camera.perspective else {
            return Ok(None);
        };
        let name = format!("camera {index} (node {node})");
        let eye = world.transform_point3(Vec3::ZERO);
        let forward = world.transform_vector3(Vec3::NEG_Z).normalize_or_zero();
        let up = world.transform_vector3(Vec3::Y).normalize_or_zero();
        if forward == Vec3::ZERO || up == Vec3::ZERO || !eye.is_finite() {
            return Err(self.error(format!("{name}: the node's transform leaves no view direction")));
        }
        if !(p.yfov.is_finite() && p.yfov > 0.0 && p.yfov < std::f32::consts::PI) {
            return Err(self.error(format!("{name}: yfov {} is not between 0 and π radians", p.yfov)));
        }
        if !(p.znear.is_finite() && p.znear > 0.0) {
            return Err(self.error(format!("{name}: znear {} is not a positive number", p.znear)));
        }
        if p.zfar.is_some_and(|f| !(f.is_finite() && f > p.znear)) {
            return Err(self.error(format!("{name}: zfar {:?} is not a number beyond znear {}", p.zfar, p.znear)));
        }
        Ok(Some(Camera {
            eye: eye.into(),
            target: (eye + forward).into(),
            up: up.into(),
            fov_y_deg: p.yfov.to_degrees(),
            near: p.znear,
            far: p.zfar.unwrap_or(f32::NAN),
        }))
    }
}

fn element_name(e: Element) -> String {
    match e {
        Element::Vec3F32 => "VEC3 of FLOAT".into(),
        Element::Vec4F32 => "VEC4 of FLOAT".into(),
        Element::UnormU8(n) => format!("VEC{n} of UNSIGNED_BYTE"),
        Element::UnormU16(n) => format!("VEC{n} of UNSIGNED_SHORT"),
        Element::ScalarU8 => "SCALAR of UNSIGNED_BYTE".into(),
        Element::ScalarU16 => "SCALAR of UNSIGNED_SHORT".into(),
        Element::ScalarU32 => "SCALAR of UNSIGNED_INT".into(),
    }
}

/// A triangle list from a primitive's corners, in the glTF specification's order for strips
/// and fans; `None` if a list's length is not a multiple of 3.
fn triangles(mode: Mode, corners: &[u32]) -> Option<Vec<u32>> {
    let n = corners.len();
    match mode {
        Mode::Triangles => (n % 3 == 0).then(|| corners.to_vec()),
        // p_i = {v_i, v_{i+(1+i%2)}, v_{i+(2-i%2)}}
        Mode::TriangleStrip => Some((0..n.saturating_sub(2)).flat_map(|i| [corners[i], corners[i + 1 + i % 2], corners[i + 2 - i % 2]]).collect()),
        // p_i = {v_{i+1}, v_{i+2}, v_0}
        Mode::TriangleFan => Some((0..n.saturating_sub(2)).flat_map(|i| [corners[i + 1], corners[i + 2], corners[0]]).collect()),
        _ => Some(Vec::new()),
    }
}

/// Writes a mesh (positions, normals, per-vertex albedo as COLOR_0, one primitive) and cameras
/// as a `.glb` that [`load_gltf`] reads back to the same vertex data bit for bit: for tests,
/// and to hand sepao's generated scenes to other tools.
pub fn write_glb(path: &Path, mesh: &Mesh, cameras: &[Camera]) -> Result<()> {
    let n = mesh.positions.len();
    if mesh.normals.len() != n || mesh.indices.iter().any(|&i| i as usize >= n) || mesh.indices.len() % 3 != 0 {
        return Err(Error::InvalidParameter("write_glb: the mesh needs a normal per vertex and whole triangles of indices in range".into()));
    }
    let mut bin: Vec<u8> = Vec::with_capacity(n * 36 + mesh.indices.len() * 4);
    let colors: Vec<Vec3> = (0..n).map(|i| mesh.colors.get(i).copied().unwrap_or(DEFAULT_ALBEDO)).collect();
    let mut views = Vec::new();
    for data in [&mesh.positions, &mesh.normals, &colors] {
        views.push(serde_json::json!({ "buffer": 0, "byteOffset": bin.len(), "byteLength": n * 12, "target": 34962 }));
        bin.extend(data.iter().flat_map(|v| v.to_array()).flat_map(f32::to_le_bytes));
    }
    views.push(serde_json::json!({ "buffer": 0, "byteOffset": bin.len(), "byteLength": mesh.indices.len() * 4, "target": 34963 }));
    bin.extend(mesh.indices.iter().flat_map(|i| i.to_le_bytes()));
    let (lo, hi) = mesh.bounds();
    let vec3 = |view: usize| serde_json::json!({ "bufferView": view, "componentType": 5126, "count": n, "type": "VEC3" });
    let mut position = vec3(0);
    if n > 0 {
        position["min"] = serde_json::json!(lo.to_array());
        position["max"] = serde_json::json!(hi.to_array());
    }
    let accessors = [position, vec3(1), vec3(2), serde_json::json!({ "bufferView": 3, "componentType": 5125, "count": mesh.indices.len(), "type": "SCALAR" })];
    let mut nodes = vec![serde_json::json!({ "mesh": 0 })];
    let mut json_cameras = Vec::new();
    for (i, c) in cameras.iter().enumerate() {
        // The camera's frame as the node's rotation: its -z is the view direction, +y up.
        let view = c.view();
        let rotation = Quat::from_mat3(&Mat3::from_mat4(view).transpose());
        json_cameras.push(serde_json::json!({ "type": "perspective", "perspective": { "yfov": c.fov_y_deg.to_radians(), "znear": c.near, "zfar": c.far } }));
        nodes.push(serde_json::json!({ "camera": i, "translation": c.eye, "rotation": rotation.to_array() }));
    }
    let mut json = serde_json::json!({
        "asset": { "version": "2.0", "generator": "sepao write_glb" },
        "scene": 0,
        "scenes": [{ "nodes": (0..nodes.len()).collect::<Vec<_>>() }],
        "nodes": nodes,
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0, "NORMAL": 1, "COLOR_0": 2 }, "indices": 3 }] }],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{ "byteLength": bin.len() }],
    });
    if !json_cameras.is_empty() {
        json["cameras"] = serde_json::Value::Array(json_cameras);
    }
    let text = serde_json::to_vec(&json).map_err(|e| Error::Other(format!("write_glb: {e}")))?;
    let out = glb_container(&text, &bin)?;
    std::fs::write(path, out).map_err(|source| Error::Io { path: path.to_path_buf(), source })
}

/// A GLB container of a JSON chunk and a BIN chunk, each padded to 4 bytes (the JSON with
/// spaces, the binary with zeros) and the lengths in the header and chunk headers set.
pub fn glb_container(json: &[u8], bin: &[u8]) -> Result<Vec<u8>> {
    let (json_len, bin_len) = (json.len().next_multiple_of(4), bin.len().next_multiple_of(4));
    let total = 12 + 8 + json_len + 8 + bin_len;
    let length = u32::try_from(total).map_err(|_| Error::InvalidParameter(format!("GLB: {total} bytes is beyond the format's 4 GiB")))?;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend(length.to_le_bytes());
    out.extend((json_len as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(json);
    out.resize(20 + json_len, b' ');
    out.extend((bin_len as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(bin);
    out.resize(total, 0);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_data_uris_decode() {
        assert_eq!(decode_data_uri("data:application/octet-stream;base64,AAECAw==").unwrap(), vec![0, 1, 2, 3]);
        assert_eq!(decode_data_uri("data:application/gltf-buffer;base64,/w").unwrap(), vec![255]);
        assert_eq!(decode_data_uri("data:application/gltf-buffer;base64,_w").unwrap(), vec![255], "the URL-safe alphabet");
        assert!(decode_data_uri("data:text/plain,hello").unwrap_err().contains(";base64"));
        assert!(decode_data_uri("data:;base64,@@").unwrap_err().contains("not base64"));
    }

    #[test]
    fn percent_escapes_decode() {
        assert_eq!(percent_decode("my%20mesh.bin").unwrap(), "my mesh.bin");
        assert_eq!(percent_decode("caf%C3%A9.bin").unwrap(), "café.bin");
        assert!(percent_decode("bad%2").unwrap_err().contains("byte 3"));
        assert!(percent_decode("bad%zz").unwrap_err().contains("byte 3"));
        assert!(percent_decode("bad%FF.bin").unwrap_err().contains("UTF-8"));
    }

    #[test]
    fn strips_and_fans_follow_the_specification() {
        assert_eq!(triangles(Mode::TriangleStrip, &[0, 1, 2, 3]).unwrap(), vec![0, 1, 2, 1, 3, 2]);
        assert_eq!(triangles(Mode::TriangleFan, &[0, 1, 2, 3]).unwrap(), vec![1, 2, 0, 2, 3, 0]);
        assert!(triangles(Mode::Triangles, &[0, 1]).is_none());
    }
}
