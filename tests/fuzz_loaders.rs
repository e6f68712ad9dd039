//! Property tests over the OBJ and scene-file loaders: whatever the bytes, they return a mesh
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
