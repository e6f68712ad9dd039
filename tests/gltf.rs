//! glTF 2.0 files the tests write by hand: a `.gltf` with an external `.bin`, one with an
//! embedded data URI, a `.glb`; a node hierarchy with a rotation, a non-uniform scale, a matrix
//! and a mirror; meshes without normals; cameras; points and lines; scene files that name a
//! glTF; and bad files, each an error naming the file and the accessor, primitive or node. The
//! built-in default scene written as a `.glb` renders equal to the built-in scene on the GPU.

mod common;

use common::{sepao_command, Scratch};

use serde_json::{json, Value};
use sepao::scene::{load_gltf, write_glb, Effect, Scene};
use sepao::gpu::Frame;
use sepao::{AoParams, Technique, Variant};
use glam::Vec3;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> Scratch {
    Scratch::new(&format!("gltf-{name}"))
}

/// A glTF document built by hand: one binary buffer, its views and accessors, meshes, nodes,
/// cameras and materials, written out as `.gltf` + `.bin`, embedded `.gltf`, or `.glb`.
#[derive(Default)]
struct Doc {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
    meshes: Vec<Value>,
    nodes: Vec<Value>,
    roots: Vec<usize>,
    cameras: Vec<Value>,
    materials: Vec<Value>,
}

impl Doc {
    fn view(&mut self, bytes: &[u8]) -> usize {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        self.views.push(json!({ "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len() }));
        self.bin.extend_from_slice(bytes);
        self.views.len() - 1
    }

    fn accessor(&mut self, accessor: Value) -> usize {
        self.accessors.push(accessor);
        self.accessors.len() - 1
    }

    /// A VEC3 float accessor, with the min and max glTF requires of POSITION.
    fn vec3(&mut self, data: &[[f32; 3]]) -> usize {
        let bytes: Vec<u8> = data.iter().flatten().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes);
        let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        for p in data {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        self.accessor(json!({ "bufferView": view, "componentType": 5126, "count": data.len(), "type": "VEC3", "min": lo, "max": hi }))
    }

    fn indices_u16(&mut self, data: &[u16]) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes);
        self.accessor(json!({ "bufferView": view, "componentType": 5123, "count": data.len(), "type": "SCALAR" }))
    }

    fn mesh(&mut self, primitives: Vec<Value>) -> usize {
        self.meshes.push(json!({ "primitives": primitives }));
        self.meshes.len() - 1
    }

    fn node(&mut self, node: Value) -> usize {
        self.nodes.push(node);
        self.nodes.len() - 1
    }

    fn json(&self, buffer: Value) -> Value {
        let mut doc = json!({
            "asset": { "version": "2.0" },
            "scene": 0,
            "scenes": [{ "nodes": self.roots }],
            "nodes": self.nodes,
            "meshes": self.meshes,
            "accessors": self.accessors,
            "bufferViews": self.views,
            "buffers": [buffer],
        });
        if !self.cameras.is_empty() {
            doc["cameras"] = json!(self.cameras);
        }
        if !self.materials.is_empty() {
            doc["materials"] = json!(self.materials);
        }
        doc
    }

    /// `NAME.gltf` beside `BIN` (a URI, percent-encoded as the file expects).
    fn write_gltf(&self, dir: &Path, name: &str, bin_uri: &str, bin_file: &str) -> PathBuf {
        std::fs::write(dir.join(bin_file), &self.bin).unwrap();
        let path = dir.join(name);
        std::fs::write(&path, serde_json::to_vec_pretty(&self.json(json!({ "uri": bin_uri, "byteLength": self.bin.len() }))).unwrap()).unwrap();
        path
    }

    fn write_embedded(&self, dir: &Path, name: &str) -> PathBuf {
        let uri = format!("data:application/octet-stream;base64,{}", base64(&self.bin));
        let path = dir.join(name);
        std::fs::write(&path, serde_json::to_vec(&self.json(json!({ "uri": uri, "byteLength": self.bin.len() }))).unwrap()).unwrap();
        path
    }

    fn glb_bytes(&self) -> Vec<u8> {
        let text = serde_json::to_vec(&self.json(json!({ "byteLength": self.bin.len() }))).unwrap();
        sepao::scene::glb_container(&text, &self.bin).unwrap()
    }

    fn write_glb(&self, dir: &Path, name: &str) -> PathBuf {
        let path = dir.join(name);
        std::fs::write(&path, self.glb_bytes()).unwrap();
        path
    }
}

fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for i in 0..=chunk.len() {
            out.push(ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char);
        }
        for _ in chunk.len()..3 {
            out.push('=');
        }
    }
    out
}

/// A unit quad in the xz plane facing +y (two triangles, normals), with a red material.
fn quad_doc() -> Doc {
    let mut doc = Doc::default();
    let positions = doc.vec3(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, -1.0], [0.0, 0.0, -1.0]]);
    let normals = doc.vec3(&[[0.0, 1.0, 0.0]; 4]);
    let indices = doc.indices_u16(&[0, 1, 2, 0, 2, 3]);
    doc.materials.push(json!({ "pbrMetallicRoughness": { "baseColorFactor": [0.9, 0.2, 0.1, 1.0] } }));
    let mesh = doc.mesh(vec![json!({ "attributes": { "POSITION": positions, "NORMAL": normals }, "indices": indices, "material": 0 })]);
    let node = doc.node(json!({ "mesh": mesh }));
    doc.roots.push(node);
    doc
}

fn assert_close(what: &str, got: Vec3, want: Vec3) {
    assert!((got - want).abs().max_element() < 1e-6, "{what}: {got} != {want}");
}

#[test]
fn a_gltf_with_an_external_bin_an_embedded_one_and_a_glb_load_the_same_mesh() {
    let dir = scratch("formats");
    let doc = quad_doc();
    // A URI with an escaped space, as exporters write file names with spaces.
    let external = doc.write_gltf(&dir, "quad.gltf", "quad%20data.bin", "quad data.bin");
    let embedded = doc.write_embedded(&dir, "embedded.gltf");
    let glb = doc.write_glb(&dir, "quad.glb");
    let reference = load_gltf(&external).unwrap().mesh;
    assert_eq!(reference.indices, vec![0, 1, 2, 0, 2, 3]);
    assert_eq!(reference.positions, vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 0.0, -1.0), Vec3::NEG_Z]);
    assert_eq!(reference.normals, vec![Vec3::Y; 4]);
    assert_eq!(reference.colors, vec![Vec3::new(0.9, 0.2, 0.1); 4], "the base colour factor is the albedo");
    for path in [&embedded, &glb] {
        let mesh = load_gltf(path).unwrap().mesh;
        assert_eq!((&mesh.positions, &mesh.normals, &mesh.colors, &mesh.indices), (&reference.positions, &reference.normals, &reference.colors, &reference.indices), "{}", path.display());
    }
    // What the loader does not read is passed over: extras of any JSON type, extensions the
    // file uses but does not require, attributes it does not know.
    let mut doc = quad_doc();
    doc.nodes[0]["extras"] = json!("a string, which the specification allows");
    doc.meshes[0]["primitives"][0]["attributes"]["_CUSTOM"] = json!(0);
    doc.meshes[0]["primitives"][0]["extensions"] = json!({ "KHR_materials_variants": { "mappings": [] } });
    let mut root = doc.json(json!({ "byteLength": doc.bin.len() }));
    root["extensionsUsed"] = json!(["KHR_materials_variants"]);
    root["extras"] = json!([1, 2, 3]);
    let path = dir.join("extras.gltf");
    let mut root_embedded = root.clone();
    root_embedded["buffers"][0]["uri"] = json!(format!("data:application/gltf-buffer;base64,{}", base64(&doc.bin)));
    std::fs::write(&path, serde_json::to_vec(&root_embedded).unwrap()).unwrap();
    assert_eq!(load_gltf(&path).unwrap().mesh.positions, reference.positions);
    // `--scene` takes each of them by its extension.
    for path in [&external, &embedded, &glb] {
        let scene = Scene::load(path.to_str().unwrap()).unwrap();
        assert_eq!(scene.mesh.triangle_count(), 2, "{}", path.display());
    }
}

/// The test's triangle: (0,0,0), (1,0,0), (0,1,1), face normal (0,-1,1)/√2.
fn triangle(doc: &mut Doc, with_normals: bool, offset_x: f32) -> usize {
    let positions = doc.vec3(&[[offset_x, 0.0, 0.0], [offset_x + 1.0, 0.0, 0.0], [offset_x, 1.0, 1.0]]);
    let mut attributes = json!({ "POSITION": positions });
    if with_normals {
        let n = std::f32::consts::FRAC_1_SQRT_2;
        attributes["NORMAL"] = json!(doc.vec3(&[[0.0, -n, n]; 3]));
    }
    doc.mesh(vec![json!({ "attributes": attributes })])
}

/// The hierarchy: a root rotated 90° about +y and moved to x = 10, over a child scaled
/// (2, 1, 0.5) and moved by +1 z, which holds the triangle. World position of p:
/// R(S p + (0,0,1)) + (10,0,0) with R(x,y,z) = (z, y, −x); the normal of the scaled triangle
/// is S⁻¹(0,−1,1) ∝ (0,−1,2), rotated (2,−1,0)/√5 (S n would give a wrong (0,−1,0.5)).
fn hierarchy(with_normals: bool) -> Doc {
    let mut doc = Doc::default();
    let mesh = triangle(&mut doc, with_normals, 0.0);
    let child = doc.node(json!({ "mesh": mesh, "scale": [2.0, 1.0, 0.5], "translation": [0.0, 0.0, 1.0] }));
    let s = std::f32::consts::FRAC_1_SQRT_2;
    let root = doc.node(json!({ "children": [child], "rotation": [0.0, s, 0.0, s], "translation": [10.0, 0.0, 0.0] }));
    doc.roots.push(root);
    doc
}

const HIERARCHY_POSITIONS: [Vec3; 3] = [Vec3::new(11.0, 0.0, 0.0), Vec3::new(11.0, 0.0, -2.0), Vec3::new(11.5, 1.0, 0.0)];

#[test]
fn the_node_hierarchy_places_meshes_by_rotation_non_uniform_scale_and_matrix() {
    let dir = scratch("hierarchy");
    let mut doc = hierarchy(true);
    // A second root given as a column-major matrix: scale 3 on y, then translate (0, 5, 0).
    let mesh = triangle(&mut doc, true, 0.0);
    let matrix = doc.node(json!({ "mesh": mesh, "matrix": [1, 0, 0, 0, 0, 3, 0, 0, 0, 0, 1, 0, 0, 5, 0, 1] }));
    doc.roots.push(matrix);
    // A third, scaled to nothing (how files hide a node): it has no area and adds nothing.
    let hidden = doc.node(json!({ "mesh": mesh, "scale": [1.0, 0.0, 1.0] }));
    doc.roots.push(hidden);
    let mesh = load_gltf(&doc.write_glb(&dir, "hierarchy.glb")).unwrap().mesh;
    assert_eq!(mesh.triangle_count(), 2);
    let expected_normal = Vec3::new(2.0, -1.0, 0.0) / 5f32.sqrt();
    for i in 0..3 {
        assert_close(&format!("rotated, scaled vertex {i}"), mesh.positions[i], HIERARCHY_POSITIONS[i]);
        assert_close(&format!("rotated, scaled normal {i}"), mesh.normals[i], expected_normal);
    }
    // Matrix: (x, 3y + 5, z); the normal S⁻¹(0,−1,1) = (0,−1/3,1), normalised.
    for (i, p) in [Vec3::new(0.0, 5.0, 0.0), Vec3::new(1.0, 5.0, 0.0), Vec3::new(0.0, 8.0, 1.0)].into_iter().enumerate() {
        assert_close(&format!("matrix vertex {i}"), mesh.positions[3 + i], p);
        assert_close(&format!("matrix normal {i}"), mesh.normals[3 + i], Vec3::new(0.0, -1.0, 3.0).normalize());
    }
}

#[test]
fn a_mesh_without_normals_gets_them_generated_in_world_space() {
    let dir = scratch("normals");
    let mesh = load_gltf(&hierarchy(false).write_glb(&dir, "no_normals.glb")).unwrap().mesh;
    for i in 0..3 {
        assert_close(&format!("vertex {i}"), mesh.positions[i], HIERARCHY_POSITIONS[i]);
        assert_close(&format!("generated normal {i}"), mesh.normals[i], Vec3::new(2.0, -1.0, 0.0) / 5f32.sqrt());
    }
    // A mirroring node (scale −1 on x) turns the triangle inside out; the loader flips its
    // order back, so the generated normal is the mirror image of the file's (0,−1,1)/√2 ...
    let mut doc = Doc::default();
    let m = triangle(&mut doc, false, 1.0);
    let node = doc.node(json!({ "mesh": m, "scale": [-1.0, 1.0, 1.0] }));
    doc.roots.push(node);
    let mirrored = load_gltf(&doc.write_glb(&dir, "mirrored.glb")).unwrap().mesh;
    let n = std::f32::consts::FRAC_1_SQRT_2;
    assert_close("mirrored vertex", mirrored.positions[1], Vec3::new(-2.0, 0.0, 0.0));
    assert_close("mirrored normal", mirrored.normals[0], Vec3::new(0.0, -n, n));
    // ... whose x component it would flip if it had one: a triangle facing +x mirrors to −x.
    let mut doc = Doc::default();
    let positions = doc.vec3(&[[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [1.0, 0.0, 1.0]]);
    let m = doc.mesh(vec![json!({ "attributes": { "POSITION": positions } })]);
    let node = doc.node(json!({ "mesh": m, "scale": [-1.0, 1.0, 1.0] }));
    doc.roots.push(node);
    let mirrored = load_gltf(&doc.write_glb(&dir, "mirrored_x.glb")).unwrap().mesh;
    assert_close("mirrored +x normal", mirrored.normals[0], Vec3::NEG_X);
}

/// glTF 2.0 §3.7.2.1: a primitive without NORMAL is shaded flat. Two triangles on four
/// indexed vertices, folded 20° about the edge they share: smoothing over the shared vertices
/// would give that edge's corners the bisector; flat, every corner has its own triangle's
/// normal, +y and +y turned 20° about z, and the two shared vertices are split.
#[test]
fn a_primitive_without_normals_is_shaded_flat() {
    let dir = scratch("flat");
    let (s, c) = 20f32.to_radians().sin_cos();
    let mut doc = Doc::default();
    let positions = doc.vec3(&[[-1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, -1.0], [c, s, 0.0]]);
    let indices = doc.indices_u16(&[0, 1, 2, 1, 3, 2]);
    let mesh = doc.mesh(vec![json!({ "attributes": { "POSITION": positions }, "indices": indices })]);
    let node = doc.node(json!({ "mesh": mesh }));
    doc.roots.push(node);
    let mesh = load_gltf(&doc.write_glb(&dir, "folded.glb")).unwrap().mesh;
    assert_eq!(mesh.triangle_count(), 2);
    assert_eq!(mesh.positions.len(), 6, "the two shared vertices split");
    for (t, face) in [Vec3::Y, Vec3::new(-s, c, 0.0)].into_iter().enumerate() {
        for k in 0..3 {
            let vertex = mesh.indices[3 * t + k] as usize;
            assert_close(&format!("triangle {t} corner {k}"), mesh.normals[vertex], face);
        }
    }
}

#[test]
fn the_file_s_perspective_cameras_become_the_scene_s_cameras() {
    let dir = scratch("cameras");
    let mut doc = quad_doc();
    // Camera 0 under a parent turned 90° about +y: at (10, 1, 0) + R(0, 0, 4) = (14, 1, 0),
    // looking down R(−z) = −x.
    doc.cameras.push(json!({ "type": "perspective", "perspective": { "yfov": 0.8, "znear": 0.1, "zfar": 50.0, "aspectRatio": 1.5 } }));
    // Camera 1 leaves zfar open (an infinite projection).
    doc.cameras.push(json!({ "type": "perspective", "perspective": { "yfov": 1.0, "znear": 0.05 } }));
    doc.cameras.push(json!({ "type": "orthographic", "orthographic": { "xmag": 1.0, "ymag": 1.0, "znear": 0.1, "zfar": 10.0 } }));
    let cam0 = doc.node(json!({ "camera": 0, "translation": [0.0, 0.0, 4.0] }));
    let s = std::f32::consts::FRAC_1_SQRT_2;
    let parent = doc.node(json!({ "children": [cam0], "rotation": [0.0, s, 0.0, s], "translation": [10.0, 1.0, 0.0] }));
    let cam1 = doc.node(json!({ "camera": 1, "translation": [0.5, 3.0, 2.0] }));
    let ortho = doc.node(json!({ "camera": 2 }));
    doc.roots.extend([parent, cam1, ortho]);
    let path = doc.write_glb(&dir, "cameras.glb");
    let gltf = load_gltf(&path).unwrap();
    assert_eq!(gltf.cameras.len(), 2, "two perspective cameras");
    assert_eq!(gltf.skipped_cameras, 1, "the orthographic one is skipped");
    let c = gltf.cameras[0];
    assert_close("eye", c.eye.into(), Vec3::new(14.0, 1.0, 0.0));
    assert_close("view direction", (Vec3::from(c.target) - Vec3::from(c.eye)).normalize(), Vec3::NEG_X);
    assert_close("up", c.up.into(), Vec3::Y);
    assert!((c.fov_y_deg - 0.8f32.to_degrees()).abs() < 1e-4, "yfov 0.8 rad → {}°", c.fov_y_deg);
    assert_eq!((c.near, c.far), (0.1, 50.0));
    // The open far plane encloses the bounds: the quad's farthest corner (1, 0, −1) from
    // (0.5, 3, 2) is √(0.25 + 9 + 9) = 4.27.
    let c1 = gltf.cameras[1];
    assert_eq!(c1.near, 0.05);
    assert!(c1.far >= 4.272 && c1.far < 4.272 * 1.02, "far {} should just enclose the scene", c1.far);
    let scene = Scene::load(path.to_str().unwrap()).unwrap();
    assert_eq!(scene.camera.eye, c.eye, "the first camera is the scene's");
    assert_eq!(scene.extra_cameras.len(), 1);
    assert_eq!(scene.extra_cameras[0].eye, c1.eye);
}

#[test]
fn points_and_lines_are_skipped_with_one_line_that_says_how_many() {
    let dir = scratch("points");
    let mut doc = quad_doc();
    let points = doc.vec3(&[[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    let extra = doc.mesh(vec![json!({ "attributes": { "POSITION": points }, "mode": 0 }), json!({ "attributes": { "POSITION": points }, "mode": 1 }), json!({ "attributes": { "POSITION": points }, "mode": 3 })]);
    let node = doc.node(json!({ "mesh": extra }));
    doc.roots.push(node);
    let path = doc.write_glb(&dir, "points.glb");
    let gltf = load_gltf(&path).unwrap();
    assert_eq!((gltf.mesh.triangle_count(), gltf.skipped_primitives), (2, 3));
    let note = gltf.skipped_note(&path).unwrap();
    assert!(note.contains("3 point or line primitive(s)") && note.contains(path.to_str().unwrap()), "{note}");
    assert!(load_gltf(&quad_doc().write_glb(&dir, "quad.glb")).unwrap().skipped_note(&path).is_none(), "nothing skipped, no note");

    // `sepao render --scene file.glb` renders it and says so in one line on stderr.
    let out_dir = dir.join("render");
    let out = sepao_command()
        .args(["render", "--validation", "--scene", path.to_str().unwrap(), "--width", "32", "--height", "24", "--size", "5", "--out", out_dir.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "render --scene points.glb failed:\n{stderr}");
    assert_eq!(stderr.matches("point or line primitive").count(), 1, "one line says what was skipped:\n{stderr}");
    assert!(out_dir.join("ao.png").is_file());
}

#[test]
fn scene_files_name_a_gltf_with_the_same_scale_and_offset_as_an_obj() {
    let dir = scratch("scenefile");
    quad_doc().write_glb(&dir, "quad.glb");
    quad_doc().write_gltf(&dir, "quad.gltf", "quad.bin", "quad.bin");
    for key in ["gltf = \"quad.glb\"", "obj = \"quad.gltf\""] {
        let file = dir.join("scene.toml");
        std::fs::write(&file, format!("[[mesh]]\n{key}\nscale = [2, 1, 3]\ntranslate = [0, 5, 0]\n\n[[camera]]\neye = [0, 8, 4]\ntarget = [0, 5, 0]\n")).unwrap();
        let scene = sepao::scene::load_scene_file(&file).unwrap();
        assert_eq!(scene.mesh.positions[2], Vec3::new(2.0, 5.0, -3.0), "{key}: scaled, then moved");
        assert_eq!(scene.mesh.colors[0], Vec3::new(0.9, 0.2, 0.1), "{key}: the base colour");
        assert_eq!(scene.camera.eye, [0.0, 8.0, 4.0], "{key}: the scene file's camera");
    }
    let file = dir.join("both.toml");
    std::fs::write(&file, "[[mesh]]\nobj = \"quad.glb\"\ngltf = \"quad.glb\"\n").unwrap();
    let error = sepao::scene::load_scene_file(&file).unwrap_err().to_string();
    assert!(error.contains("both.toml") && error.contains("either obj or gltf"), "{error}");
    let file = dir.join("missing.toml");
    std::fs::write(&file, "[[mesh]]\n\ngltf = \"gone.glb\"\n").unwrap();
    let error = sepao::scene::load_scene_file(&file).unwrap_err().to_string();
    assert!(error.contains("missing.toml:3") && error.contains("gone.glb"), "{error}");
}

/// Loads `path`, expecting an error that names the file and every one of `expected`.
fn assert_error(path: &Path, expected: &[&str]) {
    let error = match load_gltf(path) {
        Ok(_) => panic!("{}: loaded, expected an error mentioning {expected:?}", path.display()),
        Err(e) => e.to_string(),
    };
    assert!(error.contains(path.to_str().unwrap()), "the error must name the file: {error}");
    for e in expected {
        assert!(error.contains(e), "the error must mention {e:?}: {error}");
    }
}

#[test]
fn bad_gltf_files_are_errors_naming_the_file_and_the_accessor_or_primitive() {
    let dir = scratch("bad");

    // A missing .bin: the buffer and the file looked for.
    let doc = quad_doc();
    let path = doc.write_gltf(&dir, "missing_bin.gltf", "missing_bin.bin", "missing_bin.bin");
    std::fs::remove_file(dir.join("missing_bin.bin")).unwrap();
    assert_error(&path, &["buffer 0", "missing_bin.bin", "No such file"]);

    // An index out of range.
    let mut doc = Doc::default();
    let positions = doc.vec3(&[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    let indices = doc.indices_u16(&[0, 1, 7]);
    let m = doc.mesh(vec![json!({ "attributes": { "POSITION": positions }, "indices": indices })]);
    let n = doc.node(json!({ "mesh": m }));
    doc.roots.push(n);
    assert_error(&doc.write_glb(&dir, "index_range.glb"), &["mesh 0 primitive 0", "indices accessor 1", "index 7", "out of range", "3 vertices"]);

    // A NaN position.
    let mut doc = Doc::default();
    let positions = doc.vec3(&[[0.0; 3], [f32::NAN, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    let m = doc.mesh(vec![json!({ "attributes": { "POSITION": positions } })]);
    let n = doc.node(json!({ "mesh": m }));
    doc.roots.push(n);
    assert_error(&doc.write_glb(&dir, "nan.glb"), &["mesh 0 primitive 0", "POSITION accessor 0", "element 1", "not finite"]);

    // A truncated .glb, cut in its header, in its JSON and in its BIN chunk.
    let bytes = quad_doc().glb_bytes();
    for (name, len) in [("truncated_header.glb", 8), ("truncated_json.glb", 40), ("truncated_bin.glb", bytes.len() - 5)] {
        let path = dir.join(name);
        std::fs::write(&path, &bytes[..len]).unwrap();
        assert_error(&path, &["truncated GLB"]);
    }
    // The header's length intact but the BIN chunk shorter than the buffer it holds.
    let mut short = bytes.clone();
    let bin_len_at = bytes.len() - quad_doc().bin.len().next_multiple_of(4) - 8;
    short[bin_len_at..bin_len_at + 4].copy_from_slice(&8u32.to_le_bytes());
    let path = dir.join("short_bin.glb");
    std::fs::write(&path, &short).unwrap();
    assert_error(&path, &["buffer 0 holds 8 bytes", "byteLength"]);

    // An accessor of the wrong type: POSITION as VEC2, indices as FLOAT.
    let mut doc = quad_doc();
    doc.accessors[0]["type"] = json!("VEC2");
    assert_error(&doc.write_glb(&dir, "vec2.glb"), &["mesh 0 primitive 0", "POSITION accessor 0 is VEC2 of FLOAT", "must be VEC3 of FLOAT"]);
    let mut doc = quad_doc();
    doc.accessors[2]["componentType"] = json!(5126);
    assert_error(&doc.write_glb(&dir, "float_indices.glb"), &["indices accessor 2 is SCALAR of FLOAT"]);

    // An accessor that reads past its buffer view.
    let mut doc = quad_doc();
    doc.accessors[0]["count"] = json!(40);
    assert_error(&doc.write_glb(&dir, "overrun.glb"), &["POSITION accessor 0 reads 40 elements", "buffer view 0"]);

    // Sparse accessors and morph targets are not supported.
    let mut doc = quad_doc();
    doc.accessors[0]["sparse"] = json!({ "count": 1, "indices": { "bufferView": 2, "componentType": 5123 }, "values": { "bufferView": 0 } });
    assert_error(&doc.write_glb(&dir, "sparse.glb"), &["mesh 0 primitive 0", "POSITION accessor 0 is sparse", "not support"]);
    let mut doc = quad_doc();
    doc.meshes[0]["primitives"][0]["targets"] = json!([{ "POSITION": 1 }]);
    assert_error(&doc.write_glb(&dir, "morph.glb"), &["mesh 0 primitive 0", "morph targets", "not support"]);

    // A node that is its own grandchild, a missing mesh, a required extension.
    let mut doc = quad_doc();
    doc.nodes[0]["children"] = json!([1]);
    doc.nodes.push(json!({ "children": [0] }));
    assert_error(&doc.write_glb(&dir, "cycle.glb"), &["node 0 is reached twice"]);
    let mut doc = quad_doc();
    doc.nodes[0]["mesh"] = json!(5);
    assert_error(&doc.write_glb(&dir, "no_mesh.glb"), &["node 0", "mesh 5 does not exist"]);
    let mut doc = quad_doc().json(json!({ "uri": "x.bin", "byteLength": 1 }));
    doc["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
    let path = dir.join("draco.gltf");
    std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
    assert_error(&path, &["KHR_draco_mesh_compression", "not support"]);

    // Not JSON at all, and JSON that is not glTF.
    let path = dir.join("garbage.gltf");
    std::fs::write(&path, b"{ \"asset\": ").unwrap();
    assert_error(&path, &["not valid glTF JSON"]);
    let path = dir.join("no_scene.gltf");
    std::fs::write(&path, br#"{ "asset": { "version": "2.0" } }"#).unwrap();
    assert_error(&path, &["no scene"]);
}

/// The built-in default scene written by `write_glb` and read back through `Scene::load`
/// renders as the built-in scene does: its vertex data round-trips bit for bit (f32 in, f32
/// out), so with the same camera, lights and settings the AO and the final shading are
/// bit-equal, which the test asserts. From the file's own camera (its view direction stored as
/// a quaternion, its field of view in radians) the image differs by rounding, within bounds.
#[test]
fn the_default_scene_written_as_glb_renders_equal_to_the_built_in_scene() {
    use common::*;
    let dir = scratch("default");
    let builtin = default_scene();
    let path = dir.join("default.glb");
    write_glb(&path, &builtin.mesh, &[builtin.camera]).unwrap();
    let mut loaded = Scene::load(path.to_str().unwrap()).unwrap();
    assert_eq!(loaded.mesh.positions, builtin.mesh.positions);
    assert_eq!(loaded.mesh.normals, builtin.mesh.normals);
    assert_eq!(loaded.mesh.indices, builtin.mesh.indices);
    let own_camera = loaded.camera;
    // Lights and the rest of the scene are the renderer's, not the file's: take the built-in's.
    loaded.lights = builtin.lights.clone();
    loaded.ambient = builtin.ambient;
    loaded.sky = builtin.sky;
    loaded.settings = builtin.settings.clone();
    loaded.camera = builtin.camera;

    let device = Gpu::new();
    let effects = [Effect::Ao, Effect::Blur, Effect::Shading, Effect::Direct, Effect::Shadows];
    let render = |scene: &Scene, params: &AoParams| {
        let mut frame = Frame::new(&device, scene, 96, 72, &effects, params).unwrap();
        frame.record().unwrap();
        frame.run().unwrap();
        let outputs = (frame.read_ao_raw().unwrap(), frame.read_final().unwrap());
        outputs
    };
    for technique in Technique::ALL {
        for variant in [Variant::Full, Variant::SeparableNaive] {
            let params = AoParams { technique, variant, size: 7, radius: builtin.suggested_radius, ..AoParams::default() };
            let (ao, rgba) = render(&builtin, &params);
            let (ao_glb, rgba_glb) = render(&loaded, &params);
            assert!(ao.iter().any(|&a| a < 0.9), "{technique} {variant}: no occlusion to compare");
            let (worst, at) = max_abs_diff(&ao, &ao_glb, 96);
            assert!(ao == ao_glb, "{technique} {variant}: AO differs by up to {worst} at {at:?}");
            let differing = rgba.iter().zip(&rgba_glb).filter(|(a, b)| a != b).count();
            assert!(rgba == rgba_glb, "{technique} {variant}: the final shading differs in {differing} bytes");
        }
    }
    // The file's own camera: the same view and projection but for rounding (its direction went
    // through a quaternion, its fov through radians). Measured: the view matrix within 1.9e-6
    // (entries up to ~10: an ulp or two), the projection equal.
    let (view, view_glb) = (builtin.camera.view(), own_camera.view());
    let (proj, proj_glb) = (builtin.camera.projection(96.0 / 72.0), own_camera.projection(96.0 / 72.0));
    let largest = |m: glam::Mat4| m.to_cols_array().iter().fold(0.0f32, |acc, d| acc.max(d.abs()));
    let (view_diff, proj_diff) = (largest(view - view_glb), largest(proj - proj_glb));
    assert!(view_diff <= 1e-5 && proj_diff <= 1e-6, "the file's camera: view differs by {view_diff:e}, projection by {proj_diff:e}");
    // Rendered from it, the AO moves by rounding, and a few pixels by more where a tap lands
    // on the other side of an edge. Measured (GTAO full, k = 7, 96×72): mean |Δ| 2.2e-6, 3 of
    // 6912 pixels beyond 1e-4, the largest 0.0128. Bounds about 4× those.
    let params = AoParams { technique: Technique::Gtao, variant: Variant::Full, size: 7, radius: builtin.suggested_radius, ..AoParams::default() };
    let (ao, _) = render(&builtin, &params);
    loaded.camera = own_camera;
    let (ao_glb, _) = render(&loaded, &params);
    let (worst, at) = max_abs_diff(&ao, &ao_glb, 96);
    let mean = ao.iter().zip(&ao_glb).map(|(a, b)| f64::from((a - b).abs())).sum::<f64>() / ao.len() as f64;
    let beyond = ao.iter().zip(&ao_glb).filter(|(a, b)| (*a - *b).abs() > 1e-4).count();
    eprintln!("the file's own camera: AO mean |Δ| {mean:e}, {beyond} of {} pixels beyond 1e-4, the largest {worst:e} at {at:?}", ao.len());
    assert!(mean <= 1e-5 && beyond <= 12 && worst <= 0.05, "from the file's own camera the AO differs: mean {mean:e}, {beyond} pixels beyond 1e-4, up to {worst} at {at:?}");
}
