//! Bad input ends with a clear error and a non-zero exit status, never a panic; and the happy
//! path of `sepao render` writes every file it promises.

mod common;

use common::{sepao, sepao_command, Scratch};

use std::process::Output;

fn scratch(name: &str) -> Scratch {
    Scratch::new(&format!("cli-{name}"))
}

/// Asserts a failure whose stderr names every one of `expected`, with no panic.
fn assert_fails_with(output: &Output, expected: &[&str]) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "expected a failure, got success; stderr:\n{stderr}");
    assert!(!stderr.contains("panicked"), "panicked:\n{stderr}");
    for e in expected {
        assert!(stderr.contains(e), "stderr does not mention {e:?}:\n{stderr}");
    }
}

#[test]
fn a_missing_or_unreadable_obj_is_a_clear_error() {
    let out = sepao(&["render", "--validation", "--scene", "/nonexistent/mesh.obj", "--width", "8", "--height", "8"]);
    assert_fails_with(&out, &["/nonexistent/mesh.obj", "No such file"]);
    // A directory cannot be read as a file (root reads any file, so permissions cannot show it).
    let dir = scratch("unreadable");
    let out = sepao(&["render", "--validation", "--scene", dir.to_str().unwrap(), "--width", "8", "--height", "8"]);
    assert_fails_with(&out, &[dir.to_str().unwrap(), "directory"]);
}

#[test]
fn malformed_objs_are_clear_errors_naming_file_and_line() {
    let dir = scratch("malformed");
    let cases: &[(&str, &str, &[&str])] = &[
        ("not_a_number.obj", "v 0 0 0\nv 1 x 0\nv 0 1 0\nf 1 2 3\n", &["line 2", "not a number"]),
        ("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n", &["line 3", "not finite"]),
        ("index_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", &["line 4", "out of range"]),
        ("index_zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", &["line 4", "start at 1"]),
        ("normal_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n", &["line 5", "normal index 2"]),
        ("truncated.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2", &["line 4", "at least 3"]),
        ("truncated_vertex.obj", "v 0 0 0\nv 1 0 0\nv 0 1", &["line 3", "needs 3 coordinates"]),
        ("inf.obj", "v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n", &["line 2", "not finite"]),
        ("no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", &["no faces"]),
        ("binary.obj", "\u{0}\u{1}\u{2}\u{ff}garbage", &["binary.obj"]),
    ];
    for (name, text, expected) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let out = sepao(&["render", "--validation", "--scene", path.to_str().unwrap(), "--width", "8", "--height", "8", "--out", dir.to_str().unwrap()]);
        let mut all = vec![*name];
        all.extend_from_slice(expected);
        assert_fails_with(&out, &all);
    }
}

#[test]
fn bad_parameters_are_clear_errors() {
    let cases: &[(&[&str], &[&str])] = &[
        (&["--size", "4"], &["size 4", "odd"]),
        (&["--size", "1"], &["size 1", "between 3 and 63"]),
        (&["--size", "65"], &["size 65", "between 3 and 63"]),
        (&["--radius", "0"], &["radius 0", "positive"]),
        (&["--radius=-1"], &["radius -1", "positive"]),
        (&["--radius", "NaN"], &["radius NaN", "positive"]),
        (&["--width", "0"], &["width and height must be at least 1"]),
        (&["--height", "0"], &["width and height must be at least 1"]),
        (&["--width", "100000"], &["maxImageDimension2D"]),
        (&["--technique", "ssao"], &["unknown technique", "crytek, vo, hbao"]),
        (&["--variant", "fast"], &["unknown variant", "separable"]),
        (&["--pattern", "3"], &["pattern 3"]),
        (&["--layout", "diagonal"], &["unknown layout", "world, pixel"]),
    ];
    for (args, expected) in cases {
        let mut all = vec!["render", "--validation"];
        all.extend_from_slice(args);
        let out = sepao(&all);
        assert_fails_with(&out, expected);
    }
}

#[test]
fn no_vulkan_device_says_how_to_install_lavapipe() {
    for args in [&["info"][..], &["render", "--width", "8", "--height", "8"][..]] {
        let out = sepao_command()
            .args(args)
            .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
            .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
            .output()
            .unwrap();
        assert_fails_with(&out, &["no Vulkan device", "mesa-vulkan-drivers"]);
    }
}

#[test]
fn render_writes_every_promised_file() {
    let dir = scratch("render");
    let out = sepao(&["render", "--width", "64", "--height", "48", "--size", "5", "--out", dir.to_str().unwrap(), "--validation"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "render failed:\n{stderr}");
    assert!(!stderr.contains("vulkan:"), "validation messages:\n{stderr}");
    for f in ["ao.png", "ao.exr", "normals.png", "depth.png", "report.json"] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["width"], 64);
    assert_eq!(report["technique"], "crytek");
    assert_eq!(report["variant"], "separable");
    let passes: Vec<&str> = report["passes"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(passes, ["gbuffer", "tap_depth", "ao_line_x", "ao_transport_y", "ao_blur_x", "ao_blur_y"]);
    assert!(report["passes"][1]["gpu_ms"].as_f64().unwrap() > 0.0);
    let png = image::open(dir.join("ao.png")).unwrap();
    assert_eq!(png.color(), image::ColorType::L16, "ao.png must be 16-bit grey");
    let (exr, w, h) = sepao::output::read_ao_exr(&dir.join("ao.exr")).unwrap();
    assert_eq!((w, h), (64, 48));
    assert!(exr.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)));
}

#[test]
fn render_with_the_depth_mip_runs_its_prefilter_first() {
    let dir = scratch("depth-mip");
    let out = sepao(&["render", "--width", "64", "--height", "48", "--size", "9", "--radius", "4", "--depth-mip", "--out", dir.to_str().unwrap(), "--validation"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "render --depth-mip failed:\n{stderr}");
    assert!(!stderr.contains("vulkan:"), "validation messages:\n{stderr}");
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["params"]["depth_mip"], true);
    let passes: Vec<&str> = report["passes"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap()).collect();
    // the compact chain (with the MIP's depths) for the taps, the rgba32f MIP for the
    // transport's taps, whose normals its weight reads
    assert_eq!(passes, ["gbuffer", "tap_depth", "depth_mip", "ao_line_x", "ao_transport_y", "ao_blur_x", "ao_blur_y"]);
}

#[test]
fn render_takes_a_preset_and_a_power() {
    let dir = scratch("preset");
    let run = |extra: &[&str], sub: &str| {
        let out = dir.join(sub);
        let mut args = vec!["render", "--validation", "--width", "48", "--height", "36", "--technique", "gtao", "--variant", "full", "--out", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        let o = sepao(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
        (out, report)
    };
    // The preset picks the size whose taps are nearest its samples: GTAO's full star of k
    // slices with (k - 1) / 2 taps each side takes k (k - 1) taps, 6 at k = 3 and 20 at k = 5,
    // so High's 18 samples map to k = 5.
    let (_, report) = run(&["--preset", "high"], "high");
    assert_eq!(report["params"]["size"], 5);
    assert_eq!(report["preset"], "high");
    assert_eq!(report["samples_per_pixel"], 20);
    // The power darkens ao.png, and leaves the raw AO (ao.exr, the report's statistics) alone.
    let (plain, plain_report) = run(&["--power", "1"], "p1");
    let (strong, strong_report) = run(&["--power", "3"], "p3");
    assert_eq!(plain_report["ao_mean"], strong_report["ao_mean"]);
    assert_eq!(sepao::output::read_ao_exr(&plain.join("ao.exr")).unwrap().0, sepao::output::read_ao_exr(&strong.join("ao.exr")).unwrap().0);
    let mean = |p: &std::path::Path| {
        let img = image::open(p.join("ao.png")).unwrap().to_luma16();
        img.pixels().map(|v| v.0[0] as f64).sum::<f64>() / img.pixels().len() as f64
    };
    assert!(mean(&strong) < mean(&plain), "a power of 3 darkens ao.png");
    assert_fails_with(&sepao(&["render", "--power", "0", "--out", dir.join("bad").to_str().unwrap()]), &["invalid value '0' for '--power", "must be a positive, finite number"]);
    assert_fails_with(&sepao(&["render", "--preset", "extreme"]), &["extreme"]);
    assert_fails_with(&sepao(&["render", "--submit-ms", "0", "--out", dir.join("bad").to_str().unwrap()]), &["--submit-ms 0", "positive"]);
}

/// With no power given, every scene shows AO^2.2 in ao.png: a built-in showcase, a hard case,
/// an OBJ and a glTF file alike (the last two were shown raw, AO^1, before #32), and ao.exr
/// holds the raw AO, so ao.png is ao.exr raised to 2.2 pixel for pixel (to its 16-bit rounding).
#[test]
fn every_scene_renders_at_the_one_default_power() {
    let dir = scratch("default-power");
    let obj = dir.join("corner.obj");
    // A floor and two walls meeting in a corner: occlusion to raise.
    std::fs::write(&obj, "v 0 0 0\nv 2 0 0\nv 2 0 2\nv 0 0 2\nv 0 2 0\nv 2 2 0\nv 0 2 2\nf 1 4 3 2\nf 1 2 6 5\nf 1 5 7 4\n").unwrap();
    let glb = dir.join("default.glb");
    let scene = sepao::scene::default_scene();
    sepao::scene::write_glb(&glb, &scene.mesh, &[scene.camera]).unwrap();
    for (n, spec) in ["default", "box-corner", obj.to_str().unwrap(), glb.to_str().unwrap()].into_iter().enumerate() {
        let out = dir.join(format!("out-{n}"));
        let o = sepao(&["render", "--validation", "--width", "48", "--height", "36", "--size", "5", "--scene", spec, "--out", out.to_str().unwrap()]);
        assert!(o.status.success(), "{spec}: {}", String::from_utf8_lossy(&o.stderr));
        let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
        assert_eq!(report["ao_power"].as_f64().map(|p| p as f32), Some(2.2), "{spec}");
        let (raw, _, _) = sepao::output::read_ao_exr(&out.join("ao.exr")).unwrap();
        let shown = image::open(out.join("ao.png")).unwrap().to_luma16().into_raw();
        assert!(raw.iter().any(|&a| a < 0.95), "{spec}: no occlusion to raise");
        for (i, (&a, &p)) in raw.iter().zip(&shown).enumerate() {
            let expected = (a.clamp(0.0, 1.0).powf(2.2) * 65535.0).round() as u16;
            assert_eq!(p, expected, "{spec}: pixel {i}, raw AO {a}");
        }
    }
}

/// `sepao table1` checks its options before it opens a device: a bad radius with a device that
/// does not exist names the radius, not the device.
#[test]
fn table1_checks_its_options_before_it_opens_a_device() {
    let out = sepao(&["table1", "--radius-px", "16,0", "--device", "no such device", "--quiet"]);
    assert_fails_with(&out, &["--radius-px", "positive number of pixels"]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("no such device"), "the device was opened first");
    let out = sepao(&["table1", "--sizes", "4", "--device", "no such device", "--quiet"]);
    assert_fails_with(&out, &["size 4", "odd"]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("no such device"), "the device was opened first");
}

/// One resolve order for the AO parameters: the command line over the scene file's `[ao]`, over
/// the defaults (`AoParams::default()`, the scene's radius), and a bad `[ao]` value is the
/// command line's error with the file's line.
#[test]
fn render_takes_the_command_line_over_the_scene_file_over_the_defaults() {
    let dir = scratch("resolve-order");
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, "resolution = [32, 24]\n\n[ao]\ntechnique = \"hbao\"\nsize = 7\nradius = 0.8\nblur = \"box\"\n\n[[mesh]]\nbuiltin = \"default-scene\"\n").unwrap();
    let out = dir.join("out");
    let o = sepao(&["render", "--validation", "--scene", scene.to_str().unwrap(), "--technique", "vo", "--radius", "1.5", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let params = &report["params"];
    let defaults = serde_json::to_value(sepao::AoParams::default()).unwrap();
    // the command line's
    assert_eq!((params["technique"].as_str(), params["radius"].as_f64()), (Some("vo"), Some(1.5)));
    // the scene file's
    assert_eq!((params["size"].as_u64(), params["blur_kind"].as_str(), report["width"].as_u64()), (Some(7), Some("box"), Some(32)));
    // the defaults
    for key in ["variant", "pattern", "layout", "depth_mip", "tap_depth"] {
        assert_eq!(params[key], defaults[key], "{key}");
    }

    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[[mesh]]\nbuiltin = \"sphere\"\n\n[ao]\nblur = \"gauss\"\n").unwrap();
    assert_fails_with(&sepao(&["render", "--scene", bad.to_str().unwrap()]), &["bad.toml:5:", "unknown blur \"gauss\"", "bilateral, separable, box"]);
    assert_fails_with(&sepao(&["render", "--blur", "gauss"]), &["unknown blur \"gauss\"", "bilateral, separable, box"]);
}

/// `sepao temporal` takes render's flags for how the AO runs, but not those that choose it,
/// which its lists set: clap refuses them, pointing at the list, before a device opens.
#[test]
fn temporal_refuses_the_ao_flags_its_lists_set() {
    let out = sepao(&["temporal", "--technique", "vo", "--device", "no such device", "--quiet"]);
    assert_fails_with(&out, &["unexpected argument '--technique'", "--techniques"]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("no such device"), "the device was opened first");
}
