//! How long a model of about a million triangles takes: to load from OBJ, to frame, to build the
//! mesh truth's BVH, to upload and render one frame at 1024×768, and `sepao render` end to end.
//! Minutes on lavapipe, so ignored by default:
//!
//!     SEPAO_BIG_MESH_OUT=docs/results/lavapipe/big_mesh cargo test --release --test big_mesh -- --ignored --nocapture
//!
//! writes `timings.md` and `timings.json` there (elsewhere: a temporary folder). The mesh is
//! generated: a rolling terrain of 708 × 707 quads (1 001 112 triangles) written as an OBJ
//! without normals and with a missing MTL, as an export might come.

mod common;

use sepao::ao::is_covered;
use common::*;
use glam::Vec3;
use sepao::gpu::Frame;
use sepao::scene::{Effect, Scene};
use sepao::AoParams;
use std::path::PathBuf;
use std::time::Instant;

fn terrain() -> sepao::scene::Mesh {
    let (nu, nv, size) = (708, 707, 40.0f32);
    let mut mesh = sepao::scene::grid(Vec3::new(-size * 0.5, 0.0, size * 0.5), Vec3::X * size, Vec3::NEG_Z * size, nu, nv);
    for p in &mut mesh.positions {
        p.y = 0.8 * (p.x / 2.3).sin() * (p.z / 1.7).cos() + 0.3 * (1.3 * p.x + 0.7 * p.z).sin() + 0.05 * (7.0 * p.x).sin() * (5.0 * p.z).cos();
    }
    mesh
}

fn seconds(since: Instant) -> f64 {
    since.elapsed().as_secs_f64()
}

#[test]
#[ignore = "minutes on lavapipe: a measurement, run by hand (module doc)"]
fn a_million_triangle_obj_loads_builds_and_renders() {
    let out = std::env::var_os("SEPAO_BIG_MESH_OUT").map(PathBuf::from).unwrap_or_else(|| std::env::temp_dir().join(format!("sepao-big-mesh-{}", std::process::id())));
    std::fs::create_dir_all(&out).unwrap();
    let scratch = std::env::temp_dir().join(format!("sepao-big-mesh-obj-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    let obj = scratch.join("terrain.obj");
    write_obj(&obj, &terrain());
    let obj_bytes = std::fs::metadata(&obj).unwrap().len();

    let t = Instant::now();
    let mesh = sepao::scene::load_obj(&obj).unwrap();
    let load_s = seconds(t);
    let t = Instant::now();
    let framed = sepao::scene::framing::frame(&mesh);
    let framing_s = seconds(t);
    let t = Instant::now();
    let (tris, bvh) = sepao::cpu::truth::view_space_bvh(&mesh, &framed.camera);
    let bvh_s = seconds(t);
    assert_eq!(tris.len(), mesh.triangle_count());
    drop((tris, bvh));
    let triangles = mesh.triangle_count();
    let (lo, hi) = mesh.bounds();
    let mut scene = Scene::new("terrain", mesh, framed.camera, (hi - lo).length() * 0.04);
    scene.framing = Some(framed.kind);

    let device = Gpu::new();
    let params = AoParams { radius: scene.suggested_radius, ..AoParams::default() };
    let effects = [Effect::Ao, Effect::Blur];
    // The frame's fixed cost (pipelines, images) measured on a one-sphere scene, so that the
    // difference is the mesh's upload.
    let small = sepao::scene::floating_sphere_scene();
    let t = Instant::now();
    drop(Frame::new(&device, &small, 1024, 768, &effects, &params).unwrap());
    let frame_new_small_s = seconds(t);
    let t = Instant::now();
    let mut frame = Frame::new(&device, &scene, 1024, 768, &effects, &params).unwrap();
    let frame_new_s = seconds(t);
    let t = Instant::now();
    frame.record().unwrap();
    let timings = frame.run().unwrap();
    let run_s = seconds(t);
    let t = Instant::now();
    let outputs = frame.outputs().unwrap();
    let readback_s = seconds(t);
    let coverage = outputs.gbuffer.texels.iter().filter(|t| is_covered(t)).count() as f64 / outputs.gbuffer.texels.len() as f64;
    let gbuffer_ms = timings.passes.iter().find(|p| p.pass.name() == "gbuffer").and_then(|p| p.gpu_ms);
    let gpu_ms = timings.sum_ms(|_| true);
    // the fixture checks the validation log as it drops, before the command line's run
    drop((frame, outputs, device));

    // The user's path: `sepao render` on the OBJ, one process, without the validation layer.
    let render_out = scratch.join("render");
    let t = Instant::now();
    let o = sepao_command()
        .args(["render", "--scene", obj.to_str().unwrap(), "--width", "1024", "--height", "768", "--out", render_out.to_str().unwrap()])
        .output()
        .unwrap();
    let cli_s = seconds(t);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(render_out.join("report.json")).unwrap()).unwrap();

    let info = format!("{} ({})", report["device"]["name"].as_str().unwrap_or("?"), report["device"]["driver_version"].as_str().unwrap_or("?"));
    let rows = [
        ("OBJ parse, checks and normals (`load_obj`)", format!("{load_s:.2} s")),
        ("framing (its BVH, very fast build, and the probes' rays)", format!("{framing_s:.2} s")),
        ("the mesh truth's BVH (`view_space_bvh`, medium build)", format!("{bvh_s:.2} s")),
        ("`Frame::new` with the mesh (pipelines, images, staging upload)", format!("{frame_new_s:.2} s")),
        ("`Frame::new` with a 5k-triangle sphere (the fixed part)", format!("{frame_new_small_s:.2} s")),
        ("one frame, AO + blur, recorded and run (wall)", format!("{run_s:.2} s")),
        ("of which GPU, all passes (timestamps)", gpu_ms.map_or("–".into(), |ms| format!("{ms:.0} ms"))),
        ("of which GPU, the G-buffer pass (the raster)", gbuffer_ms.map_or("–".into(), |ms| format!("{ms:.0} ms"))),
        ("read back (G-buffer, AO)", format!("{readback_s:.2} s")),
        ("`sepao render --scene terrain.obj --width 1024 --height 768`, whole process", format!("{cli_s:.2} s")),
    ];
    let mut md = format!(
        "# A million triangles on {info}\n\n{triangles} triangles, OBJ {:.1} MB; framed as {:?}; {:.1} % of the pixels covered.\n\n| step | time |\n|---|---|\n",
        obj_bytes as f64 / 1e6,
        framed.kind,
        coverage * 100.0
    );
    for (what, value) in &rows {
        md += &format!("| {what} | {value} |\n");
    }
    eprintln!("{md}");
    std::fs::write(out.join("timings.md"), &md).unwrap();
    let json = serde_json::json!({
        "device": info, "triangles": triangles, "obj_bytes": obj_bytes, "coverage": coverage,
        "load_obj_s": load_s, "framing_s": framing_s, "truth_bvh_s": bvh_s,
        "frame_new_s": frame_new_s, "frame_new_small_s": frame_new_small_s, "run_s": run_s,
        "gpu_ms": gpu_ms, "gbuffer_gpu_ms": gbuffer_ms, "readback_s": readback_s, "cli_render_s": cli_s,
        "cli_passes": report["passes"],
    });
    std::fs::write(out.join("timings.json"), serde_json::to_string_pretty(&json).unwrap()).unwrap();
    let _ = std::fs::remove_dir_all(scratch);
    assert!(coverage > 0.1, "the terrain covers {coverage}");
}
