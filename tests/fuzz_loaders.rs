//! Property tests over the OBJ, glTF and scene-file loaders: whatever the bytes, they return a mesh
//! (or scene) or an error naming the file, never panic, and what they return is usable (finite,
//! indices in range, at least one triangle).
//! Bounded: a few hundred cases, a few seconds in CI.

use proptest::prelude::*;
use sepao::scene::load_obj;
use std::path::PathBuf;

const VALID: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n";

fn check(bytes: &[u8], dir: &std::path::Path, case: usize) {
    let path: PathBuf = dir.join(format!("case{case}.obj"));
    std::fs::write(&path, bytes).unwrap();
    match load_obj(&path) {
        Ok(mesh) => {
            assert!(mesh.triangle_count() > 0);
            assert!(mesh.positions.iter().all(|p| p.is_finite()));
            assert!(mesh.normals.iter().all(|n| n.is_finite()));
            assert!(mesh.indices.iter().all(|&i| (i as usize) < mesh.positions.len()));
        }
        Err(e) => {
            let text = e.to_string();
            assert!(text.contains(path.to_str().unwrap()), "the error must name the file: {text}");
        }
    }
}

fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sepao-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400), case in 0usize..1_000_000) {
        check(&bytes, &scratch(), case);
    }

    #[test]
    fn mutated_valid_files_never_panic(
        edits in proptest::collection::vec((0usize..VALID.len(), prop::sample::select(vec!["", "-", "0", "9", "nan", "inf", " ", "\n", "/", "f ", "v ", "1e39", "-1", "x"])), 1..6),
        case in 0usize..1_000_000,
    ) {
        let mut text = VALID.to_string();
        for (at, insert) in edits {
            let at = at.min(text.len());
            if text.is_char_boundary(at) {
                text.insert_str(at, insert);
            }
        }
        check(text.as_bytes(), &scratch(), case);
    }

    #[test]
    fn generated_line_soup_never_panics(
        lines in proptest::collection::vec(
            prop_oneof![
                (any::<f32>(), any::<f32>(), any::<f32>()).prop_map(|(x, y, z)| format!("v {x} {y} {z}")),
                (-5i64..10, -5i64..10, -5i64..10).prop_map(|(a, b, c)| format!("f {a} {b} {c}")),
                (-5i64..10, -5i64..10).prop_map(|(a, b)| format!("f {a} {b}")),
                Just("vn 0 0 0".to_string()),
                Just("o part".to_string()),
                Just("mtllib missing.mtl".to_string()),
            ],
            0..30,
        ),
        case in 0usize..1_000_000,
    ) {
        check(lines.join("\n").as_bytes(), &scratch(), case);
    }
}

const VALID_SCENE: &str = "effects = [\"ao\", \"blur\"]\nresolution = [64, 48]\n\n[ao]\ntechnique = \"vo\"\nsize = 7\n\n[[mesh]]\nbuiltin = \"sphere\"\nradius = 1.0\nsegments = 8\nrings = 6\ntranslate = [0, 1, 0]\n\n[[camera]]\neye = [0, 2, 5]\ntarget = [0, 0, 0]\n\n[[light]]\ntype = \"point\"\nposition = [1, 2, 3]\nshadows = true\n";

fn check_scene(bytes: &[u8], dir: &std::path::Path, case: usize) {
    let path = dir.join(format!("scene{case}.toml"));
    std::fs::write(&path, bytes).unwrap();
    match sepao::scene::load_scene_file(&path) {
        Ok(scene) => {
            assert!(scene.mesh.triangle_count() > 0);
            assert!(scene.mesh.positions.iter().all(|p| p.is_finite()));
        }
        Err(e) => assert!(e.to_string().contains(path.to_str().unwrap()), "the error must name the file: {e}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn scene_files_with_arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..300), case in 0usize..1_000_000) {
        check_scene(&bytes, &scratch(), case);
    }

    #[test]
    fn mutated_scene_files_never_panic(
        edits in proptest::collection::vec((0usize..VALID_SCENE.len(), prop::sample::select(vec![
            "", "0", "-1", "1e30", "nan", "inf", "\"", "[", "]", "=", "\n", "#", "[[mesh]]\n", "obj = \"x.obj\"\n", "scale = 0\n",
            "size = 64\n", "effects = [\"shadows\"]\n", "segments = 100000\n", "type = \"spot\"\n",
        ])), 1..5),
        case in 0usize..1_000_000,
    ) {
        let mut text = VALID_SCENE.to_string();
        for (at, insert) in edits {
            let at = at.min(text.len());
            if text.is_char_boundary(at) {
                text.insert_str(at, insert);
            }
        }
        check_scene(text.as_bytes(), &scratch(), case);
    }
}

/// A valid glTF with its buffer embedded as a data URI: a quad under a rotated, scaled node, a
/// material, and a perspective camera without zfar.
const VALID_GLTF: &str = r#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,2]}],"nodes":[{"children":[1],"rotation":[0,0.7071068,0,0.7071068]},{"mesh":0,"scale":[2,1,0.5],"translation":[0,0,1]},{"camera":0,"translation":[0,0.5,3]}],"cameras":[{"type":"perspective","perspective":{"yfov":0.8,"znear":0.1}}],"materials":[{"pbrMetallicRoughness":{"baseColorFactor":[0.5,0.6,0.7,1]}}],"meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1},"indices":2,"material":0}]}],"accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},{"bufferView":1,"componentType":5126,"count":4,"type":"VEC3"},{"bufferView":2,"componentType":5123,"count":6,"type":"SCALAR"}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":48},{"buffer":0,"byteOffset":96,"byteLength":12}],"buffers":[{"byteLength":108,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAACAPwAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/AAABAAIAAQADAAIA"}]}"#;

/// A valid GLB written by the library: two triangles, with normals, colours and a camera.
/// Written once: the tests run in parallel threads over one scratch folder.
fn valid_glb() -> Vec<u8> {
    static GLB: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
    GLB.get_or_init(write_valid_glb).clone()
}

fn write_valid_glb() -> Vec<u8> {
    use glam::Vec3;
    let mesh = sepao::scene::Mesh {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.5)],
        normals: vec![Vec3::Z; 4],
        colors: vec![Vec3::new(0.2, 0.4, 0.6); 4],
        indices: vec![0, 1, 2, 1, 3, 2],
    };
    let camera = sepao::scene::Camera { eye: [0.5, 0.5, 3.0], target: [0.5, 0.5, 0.0], up: [0.0, 1.0, 0.0], fov_y_deg: 45.0, near: 0.1, far: 10.0 };
    let path = scratch().join("valid.glb");
    sepao::scene::write_glb(&path, &mesh, &[camera]).unwrap();
    std::fs::read(path).unwrap()
}

/// A GLB's JSON and BIN chunks, as the library writes them (JSON first, then BIN).
fn split_glb(bytes: &[u8]) -> (Vec<u8>, Vec<u8>) {
    let len = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
    let json_len = len(12);
    let bin_at = 20 + json_len;
    (bytes[20..bin_at].to_vec(), bytes[bin_at + 8..bin_at + 8 + len(bin_at)].to_vec())
}

/// A GLB with these chunks, lengths and padding right.
fn glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
    sepao::scene::glb_container(json, bin).unwrap()
}

/// JSON pointers to every value in the tree, containers included.
fn collect_leaves(value: &serde_json::Value, at: String, out: &mut Vec<String>) {
    match value {
        serde_json::Value::Object(map) => map.iter().for_each(|(k, v)| collect_leaves(v, format!("{at}/{k}"), out)),
        serde_json::Value::Array(items) => items.iter().enumerate().for_each(|(i, v)| collect_leaves(v, format!("{at}/{i}"), out)),
        _ => {}
    }
    out.push(at);
}

fn check_gltf(bytes: &[u8], dir: &std::path::Path, name: &str) {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    match sepao::scene::load_gltf(&path) {
        Ok(gltf) => {
            let mesh = &gltf.mesh;
            assert!(mesh.triangle_count() > 0);
            assert!(mesh.positions.iter().all(|p| p.is_finite()));
            assert_eq!(mesh.normals.len(), mesh.positions.len());
            assert!(mesh.normals.iter().all(|n| n.is_finite()));
            assert!(mesh.colors.iter().all(|c| c.is_finite()));
            assert!(mesh.indices.iter().all(|&i| (i as usize) < mesh.positions.len()));
            for c in &gltf.cameras {
                assert!(glam::Vec3::from(c.eye).is_finite() && glam::Vec3::from(c.target).is_finite() && glam::Vec3::from(c.up).is_finite());
                assert!(c.fov_y_deg > 0.0 && c.fov_y_deg < 180.0 && c.near > 0.0 && c.far > c.near && c.far.is_finite(), "{c:?}");
            }
        }
        Err(e) => assert!(e.to_string().contains(path.to_str().unwrap()), "the error must name the file: {e}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn gltf_with_arbitrary_bytes_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..400), case in 0usize..1_000_000, glb in any::<bool>()) {
        // A GLB's magic in front, half the time, to get past the first check.
        let mut data = if glb { b"glTF\x02\0\0\0".to_vec() } else { Vec::new() };
        data.extend(bytes);
        check_gltf(&data, &scratch(), &format!("case{case}.{}", if glb { "glb" } else { "gltf" }));
    }

    #[test]
    fn mutated_glbs_never_panic(
        edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0u8..3), 1..8),
        cut in proptest::option::of(any::<prop::sample::Index>()),
        repair in any::<bool>(),
        case in 0usize..1_000_000,
    ) {
        let bytes = if repair {
            // Edits inside the chunks, the container's lengths then made right, so that the
            // edits reach the JSON and the buffer rather than stop at the header.
            let (mut json, mut bin) = split_glb(&valid_glb());
            for (at, byte, how) in edits {
                let chunk = if at.index(2) == 0 { &mut json } else { &mut bin };
                let at = at.index(chunk.len());
                match how {
                    0 => chunk[at] = byte,
                    1 => chunk.insert(at, byte),
                    _ => { chunk.remove(at); }
                }
            }
            glb(&json, &bin)
        } else {
            let mut bytes = valid_glb();
            for (at, byte, how) in edits {
                let at = at.index(bytes.len());
                match how {
                    0 => bytes[at] = byte,
                    1 => bytes.insert(at, byte),
                    _ => { bytes.remove(at); }
                }
            }
            bytes
        };
        let mut bytes = bytes;
        if let Some(cut) = cut {
            bytes.truncate(cut.index(bytes.len() + 1));
        }
        check_gltf(&bytes, &scratch(), &format!("case{case}.glb"));
    }

    #[test]
    fn gltf_with_mutated_values_never_panics(
        edits in proptest::collection::vec((any::<prop::sample::Index>(), prop::sample::select(vec![
            "-1", "0", "1", "2", "3", "4", "5", "6", "7", "0.5", "1e9", "4294967295", "1e39", "-1e39", "5120", "5121", "5123", "5125", "5126",
            "null", "[]", "{}", "\"VEC2\"", "\"VEC4\"", "\"SCALAR\"", "\"MAT4\"", "[0,0,0,0]", "[1,2,3]", "\"x.bin\"", "\"data:,\"",
        ])), 1..6),
        case in 0usize..1_000_000,
    ) {
        // Values replaced anywhere in the tree, so the document stays JSON and reaches the loader.
        let mut doc: serde_json::Value = serde_json::from_str(VALID_GLTF).unwrap();
        for (at, value) in edits {
            let mut leaves = Vec::new();
            collect_leaves(&doc, String::new(), &mut leaves);
            let pointer = &leaves[at.index(leaves.len())];
            if let Some(slot) = doc.pointer_mut(pointer) {
                *slot = serde_json::from_str(value).unwrap();
            }
        }
        check_gltf(&serde_json::to_vec(&doc).unwrap(), &scratch(), &format!("case{case}.gltf"));
    }

    #[test]
    fn mutated_gltf_json_never_panics(
        edits in proptest::collection::vec((0usize..VALID_GLTF.len(), prop::sample::select(vec![
            "", "-", "0", "9", "1e39", "-1e39", "4294967295", "-1", "null", "true", "\"", "[", "]", "{", "}", ",", ":",
            "\"VEC2\"", "\"SCALAR\"", "5126", "5121", "\"mode\":0,", "\"mode\":5,", "\"sparse\":{},", "\"targets\":[{}],",
            "\"matrix\":[0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0],", "\"children\":[0],", "\"byteStride\":4,", "\"scale\":[0,0,0],",
        ])), 1..5),
        case in 0usize..1_000_000,
    ) {
        let mut text = VALID_GLTF.to_string();
        for (at, insert) in edits {
            let at = at.min(text.len());
            if text.is_char_boundary(at) {
                text.insert_str(at, insert);
            }
        }
        check_gltf(text.as_bytes(), &scratch(), &format!("case{case}.gltf"));
    }
}

#[test]
fn the_fuzzers_seeds_load() {
    let dir = scratch();
    for (name, bytes) in [("seed.gltf", VALID_GLTF.as_bytes().to_vec()), ("seed.glb", valid_glb())] {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        let gltf = sepao::scene::load_gltf(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(gltf.mesh.triangle_count(), 2, "{name}");
        assert_eq!(gltf.cameras.len(), 1, "{name}");
    }
}
