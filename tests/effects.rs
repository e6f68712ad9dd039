//! A frame runs exactly the passes its effects lead to, and scene files with mistakes end in
//! errors that name the file and the line.

mod common;

use common::*;
use sepao::gpu::Frame;
use sepao::scene::Effect;
use sepao::scene::{Light, LightKind, Scene};
use sepao::{AoParams, Technique, Variant};

fn scene_with_two_lights() -> Scene {
    let mut scene = sepao::scene::sphere_on_plane_scene();
    scene.lights = vec![
        Light { kind: LightKind::Directional { direction: [0.3, 1.0, 0.4] }, color: [1.0; 3], intensity: 1.2, shadows: true },
        Light { kind: LightKind::Point { position: [2.0, 3.0, 2.0] }, color: [1.0; 3], intensity: 4.0, shadows: false },
    ];
    scene
}

#[test]
fn each_effect_runs_exactly_its_passes() {
    use Effect::*;
    let device = Gpu::new();
    let scene = scene_with_two_lights();
    let params = AoParams { size: 7, radius: 0.5, ..AoParams::default() };
    let cases: &[&[Effect]] = &[
        &[Ao],
        &[Ao, Blur],
        &[Shading],
        &[Shading, Direct],
        &[Shading, Direct, Shadows],
        &[Ao, Shading, Direct],
        &[Ao, Blur, Shading, Direct, Shadows],
    ];
    for &effects in cases {
        let mut frame = Frame::new(&device, &scene, 64, 48, effects, &params).unwrap();
        let passes = frame.record().unwrap();
        let timings = frame.run().unwrap();
        // Every recorded pass was timed by the GPU, its stamps in order (lavapipe has
        // timestamps, so a missing or negative interval is a fault of the frame's stamps).
        for t in &timings.passes {
            assert!(t.gpu_ms.is_some_and(|ms| ms.is_finite() && ms >= 0.0), "{effects:?}: {:?} has no GPU time: {:?}", t.pass, t.gpu_ms);
        }
        let names: Vec<&str> = passes.iter().map(|p| p.name()).collect();
        let count = |n: &str| names.iter().filter(|&&x| x == n).count();
        let has = |e| effects.contains(&e);
        assert_eq!(count("gbuffer"), 1, "{effects:?}: {names:?}");
        assert_eq!(count("ao_line_x") + count("ao_transport_y"), if has(Ao) { 2 } else { 0 }, "{effects:?}: {names:?}");
        assert_eq!(count("ao_blur_x") + count("ao_blur_y"), 2 * usize::from(has(Blur)), "{effects:?}: {names:?}");
        // Two lights, one with shadows: one shadow map, and only when shadows are asked for.
        assert_eq!(count("shadow_map"), usize::from(has(Shadows)), "{effects:?}: {names:?}");
        assert_eq!(count("shading"), usize::from(has(Shading)), "{effects:?}: {names:?}");
        let out = frame.outputs().unwrap();
        assert_eq!(out.ao.is_some(), has(Ao));
        assert_eq!(out.final_rgba.is_some(), has(Shading));
        if let Some(ao) = &out.ao {
            assert_all_finite("ao", ao);
        }
    }
}

#[test]
fn each_effect_adds_only_its_own_images() {
    // Image memory the frame's passes use (`image_memory_bytes`: the AO passes count the images
    // their plan uses, each allocated the first time a plan needs it).
    use Effect::*;
    let device = Gpu::new();
    let scene = scene_with_two_lights();
    let params = AoParams::default();
    let memory = |effects: &[Effect]| Frame::new(&device, &scene, 64, 48, effects, &params).unwrap().image_memory_bytes();
    let ao = memory(&[Ao]);
    let blurred = memory(&[Ao, Blur]);
    let shading = memory(&[Shading]);
    let ao_shading = memory(&[Ao, Shading]);
    let direct = memory(&[Shading, Direct]);
    let shadows = memory(&[Shading, Direct, Shadows]);
    assert!(blurred > ao, "the blur adds its output image");
    assert!(ao_shading > shading, "shading alone uses no AO image");
    assert_eq!(direct, shading, "direct light is arithmetic in the shading pass: no image");
    // Two lights, one with shadows = true: exactly one 2048² D32 map.
    let map = 2048u64 * 2048 * 4;
    assert!(shadows - direct >= map && shadows - direct < 2 * map, "one shadow map: {} bytes", shadows - direct);
}

#[test]
fn ao_darkens_the_ambient_term_of_the_final_shading() {
    use Effect::*;
    let device = Gpu::new();
    let scene = sepao::scene::box_corner_scene();
    let params = AoParams { size: 9, radius: 0.5, ..AoParams::default() };
    let mean = |effects: &[Effect]| {
        let mut frame = Frame::new(&device, &scene, 64, 48, effects, &params).unwrap();
        frame.record().unwrap();
        frame.run().unwrap();
        let rgba = frame.outputs().unwrap().final_rgba.unwrap();
        rgba.chunks_exact(4).map(|p| p[0] as f64 + p[1] as f64 + p[2] as f64).sum::<f64>() / rgba.len() as f64
    };
    let without = mean(&[Shading]);
    let with = mean(&[Ao, Blur, Shading]);
    assert!(with < without, "AO should darken the corner: {with} vs {without}");
}

#[test]
fn a_scene_file_renders_every_effect_it_lists() {
    let dir = Scratch::new("scenefile");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("tri.obj"), "mtllib tri.mtl\nv -1 0 -1\nv 1 0 -1\nv 0 0 1\nusemtl red\nf 1 3 2\n").unwrap();
    std::fs::write(dir.join("tri.mtl"), "newmtl red\nKd 0.9 0.1 0.1\n").unwrap();
    let file = dir.join("scene.toml");
    std::fs::write(
        &file,
        r#"
effects = ["ao", "blur", "shading", "direct", "shadows"]
resolution = [48, 32]

[ao]
technique = "hbao"
size = 7
radius = 0.5

[[mesh]]
builtin = "plane"
size = [8, 0, 8]

[[mesh]]
builtin = "sphere"
radius = 0.7
translate = [0, 0.7, 0]
diffuse = [0.2, 0.4, 0.8]

[[mesh]]
obj = "tri.obj"
translate = [2, 0.01, 0]
scale = 0.8

[[camera]]
eye = [0, 3, 5]
target = [0, 0.4, 0]

[[camera]]
eye = [4, 2, 0]
target = [0, 0.4, 0]
fov_y_deg = 60

[[light]]
type = "directional"
direction = [0.3, 1, 0.5]
intensity = 1.5
shadows = true

[[light]]
type = "point"
position = [2, 2, 2]
intensity = 3
"#,
    )
    .unwrap();
    let out = dir.join("out");
    let o = sepao(&["render", "--validation", "--scene", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(!stderr.contains("vulkan:"), "validation messages:\n{stderr}");
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["width"], 48);
    assert_eq!(report["technique"], "hbao");
    let passes: Vec<&str> = report["passes"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(passes, ["gbuffer", "tap_depth", "ao_line_x", "ao_transport_y", "ao_blur_x", "ao_blur_y", "shadow_map", "shading"]);
    let final_png = image::open(out.join("final.png")).unwrap();
    assert_eq!((final_png.width(), final_png.height()), (48, 32));
    assert!(out.join("ao.png").is_file());
    // The second camera sees the scene from elsewhere; a third does not exist.
    let o = sepao(&["render", "--validation", "--scene", file.to_str().unwrap(), "--camera", "2", "--effects", "ao", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["camera"]["eye"][0], 4.0);
    let o = sepao(&["render", "--validation", "--scene", file.to_str().unwrap(), "--camera", "3", "--out", out.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("2 camera(s)"));
}

#[test]
fn scene_file_mistakes_name_the_file_and_the_line() {
    let dir = Scratch::new("scenefile-bad");
    std::fs::create_dir_all(&dir).unwrap();
    let mesh = "[[mesh]]\nbuiltin = \"sphere\"\n";
    let cases: &[(&str, String, &str, &str)] = &[
        ("unknown_key.toml", format!("effects = [\"ao\"]\n{mesh}colour = [1, 0, 0]\n"), ":4:", "unknown field `colour`"),
        ("wrong_type.toml", format!("effects = [\"ao\"]\nresolution = \"big\"\n{mesh}"), ":2:", "invalid type"),
        ("missing_mesh.toml", "effects = [\"ao\"]\n\n[[mesh]]\nobj = \"nowhere.obj\"\n".to_string(), ":4:", "not found"),
        ("unknown_effect.toml", format!("effects = [\"ao\", \"bloom\"]\n{mesh}"), ":1:", "bloom"),
        ("needs_another.toml", format!("effects = [\"shading\",\n  \"shadows\"]\n{mesh}"), ":2:", "\"shadows\" needs \"direct\""),
        ("unknown_technique.toml", format!("effects = [\"ao\"]\n{mesh}[ao]\ntechnique = \"ssdo\"\n"), ":5:", "unknown technique"),
        ("unknown_layout.toml", format!("effects = [\"ao\"]\n{mesh}[ao]\nsize = 9\nlayout = \"screen\"\n"), ":6:", "unknown layout"),
        ("depth_mip_not_a_bool.toml", format!("effects = [\"ao\"]\n{mesh}[ao]\ndepth_mip = \"yes\"\n"), ":5:", "invalid type"),
        ("power_zero.toml", format!("effects = [\"ao\"]\n{mesh}[ao]\npower = 0.0\n"), ":5:", "[ao] power 0: must be a positive, finite number"),
    ];
    for (name, text, line, what) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let o = sepao(&["render", "--validation", "--scene", path.to_str().unwrap(), "--out", dir.join("out").to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{name}: expected a failure");
        assert!(!stderr.contains("panicked"), "{name}: panicked:\n{stderr}");
        let located = format!("{}{line}", path.display());
        assert!(stderr.contains(&located), "{name}: the error does not say {located:?}:\n{stderr}");
        assert!(stderr.contains(what), "{name}: the error does not say {what:?}:\n{stderr}");
    }
}

/// The example scene files in scenes/ render as they say, with validation: the default scene
/// with every effect, an interior seen from inside (its AO is not blank: the camera is not
/// outside a closed box), and the thin-object hard case (its wall unoccluded, its crease not).
#[test]
fn the_example_scene_files_render_as_they_say() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let out = Scratch::new("example-scenes");
    for (file, passes, darkest_below) in [
        ("default-all-effects.toml", &["gbuffer", "tap_depth", "ao_cross", "ao_blur_x", "ao_blur_y", "shadow_map", "shading"][..], 0.9),
        ("interior.toml", &["gbuffer", "tap_depth", "ao_cross", "ao_blur_x", "ao_blur_y", "shading"][..], 0.9),
        ("thin-object.toml", &["gbuffer", "tap_depth", "ao_cross", "ao_blur_x", "ao_blur_y"][..], 0.95),
    ] {
        let dir = out.join(file);
        let o = sepao(&["render", "--validation", "--scene", root.join(file).to_str().unwrap(), "--width", "96", "--height", "72", "--out", dir.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{file}: {stderr}");
        let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
        let ran: Vec<&str> = report["passes"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap()).collect();
        assert_eq!(ran, passes, "{file}");
        let darkest = report["ao_min"].as_f64().unwrap();
        assert!(darkest < darkest_below, "{file}: the AO is blank (darkest {darkest})");
    }
    // --eye and --target move the camera; nonsense is a clear error.
    let interior = root.join("interior.toml");
    let o = sepao(&["render", "--validation", "--scene", interior.to_str().unwrap(), "--width", "32", "--height", "24", "--eye", "0,2,-3", "--target", "0,1,-10", "--fov", "70", "--effects", "ao", "--out", out.join("moved").to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("moved/report.json")).unwrap()).unwrap();
    assert_eq!(report["camera"]["eye"][2], -3.0);
    assert_eq!(report["camera"]["fov_y_deg"], 70.0);
    let o = sepao(&["render", "--scene", interior.to_str().unwrap(), "--eye", "0,2", "--out", out.join("bad").to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("three finite numbers"));
}

/// One frame re-recorded with another variant (`set_ao`) gives what a fresh frame of that
/// variant gives, AO and final shading bit for bit: the figures render every panel that way. The
/// last plan does not blur, so the shading must follow the AO to another image.
#[test]
fn a_frame_re_recorded_with_another_variant_equals_a_fresh_one() {
    let device = Gpu::new();
    let scene = default_scene();
    let effects = [Effect::Ao, Effect::Blur, Effect::Shading, Effect::Direct];
    let first = AoParams { technique: Technique::Crytek, variant: Variant::Full, size: 5, radius: scene.suggested_radius, ..AoParams::default() };
    let mut frame = Frame::new(&device, &scene, 64, 48, &effects, &first).unwrap();
    frame.record().unwrap();
    frame.run().unwrap();
    let unblurred = [Effect::Ao, Effect::Shading, Effect::Direct];
    for (technique, variant, blur) in [
        (Technique::Hbao, Variant::SeparableNaive, true),
        (Technique::Vo, Variant::SeparablePolar, true),
        (Technique::Gtao, Variant::Separable, true),
        (Technique::Crytek, Variant::SeparablePolar, false),
    ] {
        let params = AoParams { technique, variant, blur, ..first };
        frame.set_ao(&params).unwrap();
        frame.record().unwrap();
        frame.run().unwrap();
        let reused = frame.outputs().unwrap();
        let mut fresh = Frame::new(&device, &scene, 64, 48, if blur { &effects } else { &unblurred }, &params).unwrap();
        fresh.record().unwrap();
        fresh.run().unwrap();
        let fresh = fresh.outputs().unwrap();
        assert_eq!(reused.ao, fresh.ao, "{technique} {variant} blur {blur}: the re-recorded AO differs");
        assert_eq!(reused.final_rgba, fresh.final_rgba, "{technique} {variant} blur {blur}: the re-recorded shading differs");
    }
    // a frame built without the blur takes no plan that blurs
    let mut plain = Frame::new(&device, &scene, 64, 48, &unblurred, &first).unwrap();
    let refused = plain.set_ao(&AoParams { blur: true, ..first });
    assert!(matches!(refused, Err(sepao::Error::InvalidParameter(_))), "{:?}", refused.err());
}

/// The camera is per-frame data: a frame moved to another camera (and another field of view)
/// renders exactly what a frame built for that camera renders, with the shadows' and lights'
/// view-space data rewritten, and keeps no trace of the first camera.
#[test]
fn a_moved_camera_renders_what_a_frame_built_for_it_renders() {
    use Effect::*;
    let device = Gpu::new();
    let scene = scene_with_two_lights();
    let params = AoParams { size: 7, radius: 0.5, ..AoParams::default() };
    let effects = [Ao, Blur, Shading, Direct, Shadows];
    let mut moved_scene = scene.clone();
    moved_scene.camera.eye = [-2.5, 1.8, 3.2];
    moved_scene.camera.fov_y_deg = 50.0;
    moved_scene.camera.fit_clip_planes(moved_scene.mesh.bounds());

    let mut fresh = Frame::new(&device, &moved_scene, 64, 48, &effects, &params).unwrap();
    fresh.record().unwrap();
    fresh.run().unwrap();
    let expected = fresh.outputs().unwrap();

    let mut frame = Frame::new(&device, &scene, 64, 48, &effects, &params).unwrap();
    frame.record().unwrap();
    frame.run().unwrap();
    let before = frame.read_final().unwrap();
    frame.set_camera(moved_scene.camera).unwrap();
    assert!(frame.run().is_err(), "a frame whose camera moved must be recorded again before it runs");
    frame.record().unwrap();
    frame.run().unwrap();
    let moved = frame.outputs().unwrap();
    assert_ne!(before, moved.final_rgba.clone().unwrap(), "the camera moved: the image must change");
    assert_eq!(moved.final_rgba, expected.final_rgba, "final shading");
    assert_eq!(moved.ao, expected.ao, "AO");
    assert_eq!(moved.gbuffer.texels, expected.gbuffer.texels, "G-buffer");

    let mut bad = moved_scene.camera;
    bad.eye[0] = f32::NAN;
    let error = frame.set_camera(bad).unwrap_err().to_string();
    assert!(error.contains("finite"), "{error}");
}
