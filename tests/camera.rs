//! The camera: near and far derived from the eye wherever a camera is set; the first view of a
//! model that comes without one (inside an interior, outside an object); and the warning a
//! blank render prints. The models are OBJs as a user's export might come (no normals, a missing
//! MTL), written by the tests from the built-in geometry.

mod common;

use common::*;
use glam::{Vec3, Vec4};
use sepao::experiments::render::{Still, StillOptions, StillReport};
use sepao::progress::Silent;
use sepao::scene::framing::{frame, FramingKind};
use sepao::scene::{Camera, Mesh, Scene, NEAR_FRACTION};
use sepao::vk::Device;
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn scratch(name: &str) -> Scratch {
    Scratch::new(&format!("camera-{name}"))
}

/// The built-in interior's geometry as `hall.obj` in `dir`.
fn hall_obj(dir: &Path) -> PathBuf {
    let path = dir.join("hall.obj");
    write_obj(&path, &sepao::scene::interior_scene().mesh);
    path
}

/// `sepao render`'s defaults (AO and its blur) at 128×96.
fn options(scene: &Path) -> StillOptions {
    StillOptions {
        scene: scene.to_str().unwrap().to_string(),
        width: Some(128),
        height: Some(96),
        // the bilateral blur the bounds were measured with
        ao: sepao::ao::overrides::AoOverrides { run: sepao::ao::overrides::AoRun { blur: Some(sepao::BlurKind::Bilateral), ..Default::default() }, ..Default::default() },
        effects: None,
        no_blur: false,
        multibounce: false,
        camera: 1,
        eye: None,
        target: None,
        fov: None,
        submit_ms: sepao::experiments::render::DEFAULT_SUBMIT_MS,
        frame_index: 0,
    }
}

fn render(device: &Arc<Device>, options: &StillOptions) -> StillReport {
    Still::new(options).expect("resolve the render").render(device, &Silent).expect("render")
}

/// The world position each pixel shows (`None` for the background), from the G-buffer's linear
/// depth and the camera the frame was rendered with.
fn world_points(report: &StillReport) -> Vec<Option<Vec3>> {
    let g = &report.outputs.gbuffer;
    let world = report.summary.camera.view().inverse();
    let (f, c) = (g.intrinsics.focal, g.intrinsics.principal);
    (0..g.texels.len())
        .map(|i| {
            let depth = g.texels[i][3];
            let (x, y) = ((i as u32 % g.width) as f32 + 0.5, (i as u32 / g.width) as f32 + 0.5);
            (depth > 0.0).then(|| (world * Vec4::new(depth * (x - c[0]) / f, -depth * (y - c[1]) / f, -depth, 1.0)).truncate())
        })
        .collect()
}

/// The q-quantile of the covered pixels' linear depths.
fn depth_quantile(report: &StillReport, q: f64) -> f32 {
    let mut depths: Vec<f32> = report.outputs.gbuffer.texels.iter().map(|t| t[3]).filter(|&d| d > 0.0).collect();
    depths.sort_by(f32::total_cmp);
    depths[((depths.len() - 1) as f64 * q).round() as usize]
}

fn inside(p: Vec3, (lo, hi): (Vec3, Vec3)) -> bool {
    p.cmpgt(lo).all() && p.cmplt(hi).all()
}

#[test]
fn near_and_far_enclose_the_bounds_from_an_eye_outside_and_stay_small_inside() {
    let bounds = sepao::scene::interior_scene().mesh.bounds();
    let (lo, hi) = bounds;
    let diagonal = (hi - lo).length();
    let corners: Vec<Vec3> = (0..8).map(|i| Vec3::new([lo.x, hi.x][i & 1], [lo.y, hi.y][(i >> 1) & 1], [lo.z, hi.z][(i >> 2) & 1])).collect();
    // Outside, the bounds wholly in front: every corner's depth lies between the planes, and
    // the near plane is within the 1 % margin of the nearest corner.
    let outside = Camera::looking(Vec3::new(2.0, 9.0, 40.0), Vec3::new(0.0, 3.0, -5.0), 45.0, bounds);
    let forward = (Vec3::from(outside.target) - Vec3::from(outside.eye)).normalize();
    let depths: Vec<f32> = corners.iter().map(|&c| (c - Vec3::from(outside.eye)).dot(forward)).collect();
    let nearest = depths.iter().copied().fold(f32::INFINITY, f32::min);
    assert!(outside.near <= nearest && outside.near >= 0.98 * nearest, "near {} against the nearest corner's depth {nearest}", outside.near);
    for c in &corners {
        assert!((*c - Vec3::from(outside.eye)).length() < outside.far, "corner {c} beyond far {}", outside.far);
    }
    // Inside: near is the fraction of the diagonal, below the distance to any wall.
    let inside = Camera::looking(Vec3::new(1.2, 1.7, 3.4), Vec3::new(-0.6, 1.4, -8.0), 60.0, bounds);
    assert!((inside.near - NEAR_FRACTION * diagonal).abs() < 1e-6, "near {} inside", inside.near);
    assert!(inside.near < 0.6, "near {} is beyond the nearest wall (0.6 away)", inside.near);
    for c in &corners {
        assert!((*c - Vec3::from(inside.eye)).length() < inside.far, "corner {c} beyond far {}", inside.far);
    }
    // Outside but beside the bounds (they reach behind the eye): the floor again.
    let beside = Camera::looking(Vec3::new(8.0, 3.0, 0.0), Vec3::new(8.0, 3.0, -10.0), 60.0, bounds);
    assert!((beside.near - NEAR_FRACTION * diagonal).abs() < 1e-6, "near {} beside", beside.near);
}

#[test]
fn scene_file_cameras_derive_the_planes_they_leave_out() {
    let dir = scratch("scene-file");
    let write = |name: &str, camera: &str| {
        let path = dir.join(name);
        std::fs::write(&path, format!("[[mesh]]\nbuiltin = \"interior-scene\"\n\n[[camera]]\neye = [1.2, 1.7, 3.4]\ntarget = [-0.6, 1.4, -8]\n{camera}")).unwrap();
        path
    };
    let derived = Camera::looking(Vec3::new(1.2, 1.7, 3.4), Vec3::new(-0.6, 1.4, -8.0), 45.0, sepao::scene::interior_scene().mesh.bounds());
    let none = Scene::load(write("none.toml", "").to_str().unwrap()).unwrap();
    assert_eq!((none.camera.near, none.camera.far), (derived.near, derived.far), "both derived");
    let near = Scene::load(write("near.toml", "near = 0.3\n").to_str().unwrap()).unwrap();
    assert_eq!((near.camera.near, near.camera.far), (0.3, derived.far), "near given, far derived");
    let far = Scene::load(write("far.toml", "far = 12\n").to_str().unwrap()).unwrap();
    assert_eq!((far.camera.near, far.camera.far), (derived.near, 12.0), "far given, near derived");
    let err = Scene::load(write("beyond.toml", "near = 500\n").to_str().unwrap()).unwrap_err().to_string();
    for expected in ["beyond.toml", "camera 1", "near 500", "given", "derived from the scene's bounds"] {
        assert!(err.contains(expected), "{err:?} does not mention {expected:?}");
    }
}

#[test]
fn an_interior_obj_from_an_eye_inside_covers_the_screen_and_darkens_where_walls_meet() {
    let device = Gpu::new();
    let dir = scratch("inside-eye");
    let hall = hall_obj(&dir);
    // The case: the eye a few units from the walls, after a framing from elsewhere.
    let report = render(&device, &StillOptions { eye: Some(vec![1.2, 1.7, 3.4]), target: Some(vec![-0.6, 1.4, -8.0]), fov: Some(60.0), ..options(&hall) });
    let s = &report.summary;
    assert!(s.coverage >= 0.95, "{:.4} of the pixels covered (near {}, far {})", s.coverage, s.camera.near, s.camera.far);
    assert!(s.warnings.is_empty(), "warned: {:?}", s.warnings);
    // The hall's walls, floor and ceiling are its bounds' faces: a point's distances to them
    // say whether it lies where two meet (within 0.3, 1.3 % of the diagonal) or on an open
    // stretch of one (more than 2 from every other).
    let (lo, hi) = sepao::scene::interior_scene().mesh.bounds();
    let ao = report.outputs.ao.as_ref().unwrap();
    let (mut crease, mut open) = (Vec::new(), Vec::new());
    for (i, p) in world_points(&report).iter().enumerate() {
        let Some(p) = p else { continue };
        let mut d = [p.x - lo.x, hi.x - p.x, p.y - lo.y, hi.y - p.y, p.z - lo.z, hi.z - p.z];
        d.sort_by(f32::total_cmp);
        if d[0] < 0.05 && d[1] < 0.3 {
            crease.push(ao[i]);
        } else if d[0] < 0.05 && d[1] > 2.0 {
            open.push(ao[i]);
        }
    }
    let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    let mut sorted = crease.clone();
    sorted.sort_by(f32::total_cmp);
    eprintln!("{} crease pixels, mean AO {:.4}, p10 {:.4}, min {:.4}; {} open wall pixels, mean AO {:.4}", crease.len(), mean(&crease), sorted[sorted.len() / 10], sorted[0], open.len(), mean(&open));
    assert!(crease.len() >= 50 && open.len() >= 500, "{} crease and {} open pixels", crease.len(), open.len());
    // Crytek's raw AO at the default R (4 % of the diagonal) is faint. Measured at 128×96: the
    // crease pixels' 10th percentile 0.9618 (ten 8-bit grey levels below white), their mean
    // 0.0086 below the open walls' (0.9823 against 0.9909). Bounds: 0.975, and half the gap.
    assert!(sorted[sorted.len() / 10] <= 0.975, "the AO where walls meet reads {:.4} at its 10th percentile", sorted[sorted.len() / 10]);
    assert!(mean(&crease) <= mean(&open) - 0.004, "creases {:.4} against open walls {:.4}", mean(&crease), mean(&open));
}

#[test]
fn the_first_view_of_an_interior_obj_is_from_inside_and_sees_varied_depths() {
    let dir = scratch("interior-framing");
    let hall = hall_obj(&dir);
    let scene = Scene::load(hall.to_str().unwrap()).unwrap();
    let framed = frame(&scene.mesh);
    eprintln!("interior: {} of {} probes in a room", framed.rooms, framed.probes);
    assert_eq!(scene.framing, Some(FramingKind::Interior));
    let bounds = scene.mesh.bounds();
    assert!(inside(Vec3::from(scene.camera.eye), bounds), "eye {:?} outside the hall", scene.camera.eye);
    let device = Gpu::new();
    let report = render(&device, &options(&hall));
    let s = &report.summary;
    let (p10, p90) = (depth_quantile(&report, 0.1), depth_quantile(&report, 0.9));
    eprintln!("interior framing: eye {:?} target {:?}, coverage {:.4}, depth p10 {p10:.2} p90 {p90:.2}, AO min {:?}", s.camera.eye, s.camera.target, s.coverage, s.ao_min);
    assert!(s.coverage >= 0.95, "{:.4} of the pixels covered", s.coverage);
    // Measured at 128×96: p10 1.65, p90 14.47 (8.8×).
    assert!(p90 >= 3.0 * p10, "depths p10 {p10} to p90 {p90}: the view looks at a near wall");
    assert!(s.ao_min.unwrap() < 0.7, "AO min {:?}", s.ao_min);
    assert!(s.warnings.is_empty(), "warned: {:?}", s.warnings);
}

#[test]
fn the_first_view_of_an_object_is_from_outside_and_holds_it_whole() {
    let dir = scratch("object-framing");
    let device = Gpu::new();
    let sphere: Mesh = sepao::scene::floating_sphere_scene().mesh;
    let cases = [("default.obj", sepao::scene::default_scene().mesh), ("sphere.obj", sphere)];
    for (name, mesh) in &cases {
        let path = dir.join(name);
        write_obj(&path, mesh);
        let scene = Scene::load(path.to_str().unwrap()).unwrap();
        assert_eq!(scene.framing, Some(FramingKind::Object), "{name}");
        assert!(!inside(Vec3::from(scene.camera.eye), mesh.bounds()), "{name}: eye {:?} inside the bounds", scene.camera.eye);
        let report = render(&device, &options(&path));
        let s = &report.summary;
        let g = &report.outputs.gbuffer;
        let (w, h) = (g.width as usize, g.height as usize);
        let border = (0..w * h).filter(|&i| (i % w == 0 || i % w == w - 1 || i / w == 0 || i / w == h - 1) && is_covered(&g.texels[i])).count();
        eprintln!("{name}: eye {:?}, coverage {:.4}, border pixels covered {border}, AO min {:?}", s.camera.eye, s.coverage, s.ao_min);
        if *name == "sphere.obj" {
            // Measured 0.545; a disc that fills the height of a 4:3 frame covers π/4/(4/3) = 0.59.
            assert!(s.coverage >= 0.45, "{name}: {:.4} of the pixels covered", s.coverage);
            assert_eq!(border, 0, "{name}: the sphere touches the image border");
        } else {
            // Measured 0.314: the far wall, 40 × 16, makes the bounds much larger than the room.
            assert!(s.coverage >= 0.25, "{name}: {:.4} of the pixels covered", s.coverage);
            assert!(s.ao_min.unwrap() < 0.7, "{name}: AO min {:?}", s.ao_min);
        }
        let direct = frame(&scene.mesh);
        eprintln!("{name}: {} of {} probes in a room", direct.rooms, direct.probes);
    }
}


#[test]
fn a_blank_render_warns_naming_causes_and_flags_and_still_succeeds() {
    let dir = scratch("blank");
    let hall = hall_obj(&dir);
    let hall = hall.to_str().unwrap();
    let run = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let mut args = vec!["render", "--validation", "--width", "64", "--height", "48", "--effects", "ao", "--out", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        let o = sepao(&args);
        let stderr = String::from_utf8_lossy(&o.stderr).to_string();
        assert!(o.status.success(), "{name}: failed:\n{stderr}");
        let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
        (stderr, report)
    };
    // Inside the hall, through the command line: covered, no warning.
    let (stderr, report) = run("inside", &["--scene", hall, "--eye", "1.2,1.7,3.4", "--target=-0.6,1.4,-8", "--fov", "60"]);
    assert!(!stderr.contains("warning"), "warned:\n{stderr}");
    assert!(report["coverage"].as_f64().unwrap() >= 0.95, "coverage {}", report["coverage"]);
    assert!(report["camera"]["near"].as_f64().unwrap() < 0.6, "near {}", report["camera"]["near"]);
    // Outside, looking away from the hall: nothing on screen.
    let (stderr, report) = run("away", &["--scene", hall, "--eye", "0,3,40", "--target", "0,3,80"]);
    assert_eq!(report["coverage"].as_f64().unwrap(), 0.0);
    for expected in ["warning", "0.00 % of the pixels", "outside a closed model", "--eye", "--target", "--fov", "near", "far", "scale"] {
        assert!(stderr.contains(expected), "stderr does not mention {expected:?}:\n{stderr}");
    }
    assert_eq!(report["warnings"].as_array().unwrap().len(), 1);
    // A lone convex sphere: covered, but no occlusion anywhere.
    let (stderr, _) = run("sphere", &["--scene", "floating-sphere"]);
    for expected in ["warning", "AO is 1 at every pixel", "--eye", "near", "--radius"] {
        assert!(stderr.contains(expected), "stderr does not mention {expected:?}:\n{stderr}");
    }
}
