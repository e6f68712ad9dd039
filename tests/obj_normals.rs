//! The normals an OBJ without `vn` gets, against hand-worked answers: a cube's faces stay flat
//! (axis-aligned exactly), a finely tessellated cylinder's side is smooth (radial) while its
//! caps stay flat, a sphere's are within a fraction of a degree of the analytic ones, the
//! file's smoothing groups decide where they are given (`s`, including `s off`), and an object
//! with `vn` keeps its own.

mod common;

use common::Scratch;
use glam::Vec3;
use sepao::scene::{load_obj, Mesh, Smoothing};
use std::fmt::Write;

/// `text` written as `NAME.obj` and loaded.
fn load(scratch: &Scratch, name: &str, text: &str) -> sepao::error::Result<Mesh> {
    let path = scratch.0.join(name);
    std::fs::write(&path, text).unwrap();
    load_obj(&path)
}

/// The normal of each triangle's three corners, in the mesh's order.
fn corner_normals(mesh: &Mesh) -> Vec<[Vec3; 3]> {
    mesh.indices.chunks_exact(3).map(|t| [0, 1, 2].map(|k| mesh.normals[t[k] as usize])).collect()
}

/// The unit cube on 8 shared vertices, each face a quad wound outwards; tobj cuts each quad
/// into two triangles, in face order.
const CUBE: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
                    f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";

/// Smoothing over the shared vertices would tilt every corner to a diagonal, (±1, ±1, ±1)/√3;
/// the 90° edges stay sharp, so each corner has its face's axis, exactly.
#[test]
fn a_cube_without_normals_keeps_flat_axis_aligned_faces() {
    let scratch = Scratch::new("obj-normals-cube");
    let mesh = load(&scratch, "cube.obj", CUBE).unwrap();
    let faces = [Vec3::NEG_Z, Vec3::Z, Vec3::NEG_Y, Vec3::Y, Vec3::NEG_X, Vec3::X];
    for (t, corners) in corner_normals(&mesh).iter().enumerate() {
        assert_eq!(*corners, [faces[t / 2]; 3], "triangle {t}");
    }
    assert_eq!(mesh.positions.len(), 24, "each corner of the cube split into its three faces' vertices");
}

/// A cylinder of `segments` around, radius 1 from y = 0 to 2, its side quads and two caps (one
/// polygon each, which tobj cuts into a fan) on the same 2 × `segments` rim vertices.
fn cylinder_obj(segments: usize) -> String {
    let mut text = String::new();
    for y in [0.0, 2.0] {
        for i in 0..segments {
            let a = std::f64::consts::TAU * i as f64 / segments as f64;
            writeln!(text, "v {} {y} {}", a.cos(), -a.sin()).unwrap();
        }
    }
    let (bottom, top) = (|i: usize| i % segments + 1, |i: usize| i % segments + 1 + segments);
    for i in 0..segments {
        writeln!(text, "f {} {} {} {}", bottom(i), bottom(i + 1), top(i + 1), top(i)).unwrap();
    }
    // Top facing +y (counter-clockwise seen from above), bottom facing −y.
    text += "f";
    (0..segments).for_each(|i| write!(text, " {}", top(i)).unwrap());
    text += "\nf";
    (0..segments).rev().for_each(|i| write!(text, " {}", bottom(i)).unwrap());
    text + "\n"
}

/// The side's faces meet at 360°/32 = 11.25°, under the 30° threshold, so the side is smooth;
/// the rim's 90° stays sharp, so the caps are flat. Angle-weighted, a rim corner of the side
/// sums two quads' 90° corners, the same each side of it, so its normal is radial (to rounding;
/// an area weight would tilt it, since tobj's cut gives the two quads' triangles at the corner
/// different areas). Measured: within 1.5e-7 of radial (rounding); the bound is 1e-6.
#[test]
fn a_fine_cylinder_without_normals_is_smooth_on_its_side_and_flat_on_its_caps() {
    let scratch = Scratch::new("obj-normals-cylinder");
    let segments = 32;
    let mesh = load(&scratch, "cylinder.obj", &cylinder_obj(segments)).unwrap();
    let mut worst = 0.0f32;
    for (t, corners) in corner_normals(&mesh).iter().enumerate() {
        let tri = &mesh.indices[3 * t..3 * t + 3];
        for k in 0..3 {
            let p = mesh.positions[tri[k] as usize];
            let n = corners[k];
            if t < 2 * segments {
                let radial = Vec3::new(p.x, 0.0, p.z).normalize();
                worst = worst.max((n - radial).length());
            } else {
                let cap = if p.y > 1.0 { Vec3::Y } else { Vec3::NEG_Y };
                assert_eq!(n, cap, "cap triangle {t}, corner {k}");
            }
        }
    }
    println!("side normals against radial: largest difference {worst:e}");
    assert!(worst < 1e-6, "side normals differ from radial by up to {worst}");
}

/// A UV sphere of radius 1: 48 segments around, 24 bands from pole to pole (7.5° each way),
/// quads between the bands and triangles at the poles, on shared vertices.
fn sphere_obj(segments: usize, bands: usize) -> String {
    let mut text = String::from("v 0 1 0\n");
    for j in 1..bands {
        let theta = std::f64::consts::PI * j as f64 / bands as f64;
        for i in 0..segments {
            let phi = std::f64::consts::TAU * i as f64 / segments as f64;
            writeln!(text, "v {} {} {}", theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin()).unwrap();
        }
    }
    text += "v 0 -1 0\n";
    let ring = |j: usize, i: usize| 2 + (j - 1) * segments + i % segments;
    let south = 2 + (bands - 1) * segments;
    for i in 0..segments {
        writeln!(text, "f 1 {} {}", ring(1, i), ring(1, i + 1)).unwrap();
        for j in 1..bands - 1 {
            writeln!(text, "f {} {} {} {}", ring(j, i), ring(j + 1, i), ring(j + 1, i + 1), ring(j, i + 1)).unwrap();
        }
        writeln!(text, "f {} {} {south}", ring(bands - 1, i + 1), ring(bands - 1, i)).unwrap();
    }
    text
}

/// Every corner's normal against the sphere's, p / |p|. A flat face's normal is up to about
/// half its diagonal from a corner's (several degrees at 7.5° a face); smoothed, the corners
/// are close. Measured: 0.16° at most, the flat faces 5.30°; the bound is 0.5°.
#[test]
fn a_fine_sphere_without_normals_is_smooth() {
    let scratch = Scratch::new("obj-normals-sphere");
    let mesh = load(&scratch, "sphere.obj", &sphere_obj(48, 24)).unwrap();
    let largest_angle = |mesh: &Mesh| mesh.positions.iter().zip(&mesh.normals).map(|(p, n)| n.angle_between(p.normalize()).to_degrees()).fold(0.0f32, f32::max);
    let worst = largest_angle(&mesh);
    let mut faceted = mesh.clone();
    faceted.generate_normals(Smoothing::Flat);
    let flat = largest_angle(&faceted);
    println!("sphere normals against the analytic ones: up to {worst:.4}° (flat faces: up to {flat:.2}°)");
    assert!(worst < 0.5, "smoothed normals differ from the sphere's by up to {worst}°");
    assert!(flat > 2.0, "the bound would not tell flat faces from smooth ones: flat differ by only {flat}°");
}

/// Two quads sharing the edge from (1,0,0) to (1,0,−1): A in the xz plane facing +y, B folded
/// up about that edge by 10°, facing (−sin 10°, cos 10°, 0). 10° is under the threshold, so
/// without `s` lines they are smoothed; `s` lines say otherwise. `before_a` and `before_b` go
/// before each face. An `l` of three corners comes first, which tobj reads as a triangle (far
/// from the quads), so that the groups' count of triangles must follow tobj's.
fn fold(before_a: &str, before_b: &str) -> String {
    let (s, c) = 10f64.to_radians().sin_cos();
    format!(
        "v 0 0 0\nv 1 0 0\nv 1 0 -1\nv 0 0 -1\nv {x} {s} 0\nv {x} {s} -1\nv 5 5 5\nv 6 5 5\nv 5 6 5\n\
         l 7 8 9\n{before_a}\nf 1 2 3 4\ng b\n{before_b}\nf 2 5 6 3\n",
        x = 1.0 + c
    )
}

#[test]
fn smoothing_groups_decide_where_normals_are_smoothed() {
    let scratch = Scratch::new("obj-normals-groups");
    let (s, c) = 10f32.to_radians().sin_cos();
    let (a, b) = (Vec3::Y, Vec3::new(-s, c, 0.0));
    for (name, before_a, before_b, smooth) in [
        ("no_groups", "", "", true),
        ("same_group", "s 1", "", true),
        ("two_groups", "s 1", "s 2", false),
        ("off", "s off", "", false),
        ("zero", "s 0", "s 0", false),
        ("off_then_on", "s off", "s 1", false),
    ] {
        let mesh = load(&scratch, &format!("{name}.obj"), &fold(before_a, before_b)).unwrap();
        let corners = corner_normals(&mesh);
        assert_eq!(corners.len(), 5, "{name}: the l line's triangle and the two quads'");
        let flat = corners[1..3].iter().flatten().all(|n| (*n - a).length() < 1e-6) && corners[3..5].iter().flatten().all(|n| (*n - b).length() < 1e-6);
        assert_eq!(!flat, smooth, "{name}: {corners:?}");
    }
}

#[test]
fn a_bad_smoothing_group_names_the_line() {
    let scratch = Scratch::new("obj-normals-bad-group");
    for (text, says) in [("v 0 0 0\ns smooth\n", "line 2: smoothing group \"smooth\""), ("s\n", "line 1: `s` needs a smoothing group")] {
        let error = load(&scratch, "bad.obj", text).unwrap_err().to_string();
        assert!(error.contains(says) && error.contains("bad.obj"), "{text:?}: {error}");
    }
}

/// An object with `vn` keeps the file's normals, even beside one that has none.
#[test]
fn an_object_with_normals_keeps_them_beside_one_without() {
    let scratch = Scratch::new("obj-normals-mixed");
    let text = format!("o cube\n{CUBE}o tilted\nv 3 0 0\nv 4 0 0\nv 3 0 -1\nvn 0 0.6 0.8\nf 9//1 10//1 11//1\n");
    let mesh = load(&scratch, "mixed.obj", &text).unwrap();
    let corners = corner_normals(&mesh);
    assert_eq!(corners.len(), 13);
    let tilted = corners.iter().filter(|c| c[0] == Vec3::new(0.0, 0.6, 0.8)).count();
    assert_eq!(tilted, 1, "the file's own normal, (0, 0.6, 0.8), not the face's +y");
    assert_eq!(corners.iter().filter(|c| c.iter().all(|n| [Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z].contains(n))).count(), 12, "the cube's flat faces");
}

/// The floor under the boxes: a quad 1/100 below them, so that their bottoms do not fight it
/// for the depth test.
const FLOOR: &str = "v -6 -0.01 -6\nv 6 -0.01 -6\nv 6 -0.01 6\nv -6 -0.01 6\nf 1 4 3 2\n";

/// Boxes on a floor as an exporter writes them: each box on 8 shared vertices, six quads.
fn boxes_obj() -> String {
    let mut text = String::from(FLOOR);
    let boxes = [([-3.0, -2.0], [1.0, 1.2, 0.8]), ([0.5, -1.5], [1.5, 0.6, 0.6]), ([2.5, 1.5], [0.5, 2.0, 0.5]), ([-1.0, 2.0], [0.7, 0.7, 0.7]), ([-1.0, 2.0], [0.35, 1.75, 0.35]), ([3.5, -3.0], [1.2, 0.4, 1.2]), ([-4.0, 3.5], [0.8, 1.6, 1.0])];
    for (b, ([x, z], [hx, hy, hz])) in boxes.iter().enumerate() {
        for corner in 0..8 {
            let pick = |bit: usize, h: f64| if corner & bit == 0 { -h } else { h };
            writeln!(text, "v {} {} {}", x + pick(1, *hx), hy + pick(2, *hy), z + pick(4, *hz)).unwrap();
        }
        let v = |i: usize| 5 + 8 * b + i;
        // Corner i: x from bit 0, y from bit 1, z from bit 2; each face wound outwards.
        for face in [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]] {
            writeln!(text, "f {} {} {} {}", v(face[0]), v(face[1]), v(face[2]), v(face[3])).unwrap();
        }
    }
    text
}

/// Not a check but the measurement of #32 §6 behind docs/scenes.md's figures: the boxes
/// rendered with the normals the loader gave before (`Mesh::compute_normals`, every shared
/// vertex smoothed, area-weighted, which is what it did with an OBJ without `vn`) and with
/// today's (the loader's): how far each pixel's G-buffer normal tilts from the flat face's, and
/// how much GTAO's AO moves; and that today's are the flat faces' own.
/// `cargo test --release --test obj_normals -- --ignored --nocapture`
#[test]
#[ignore]
fn measure_the_smoothed_normals_of_boxes_against_flat_ones() {
    use common::Gpu;
    use sepao::gpu::Frame;
    use sepao::scene::{Effect, Scene};
    use sepao::{AoParams, Technique};
    let scratch = Scratch::new("obj-normals-measure");
    let path = scratch.0.join("boxes.obj");
    std::fs::write(&path, boxes_obj()).unwrap();
    let today = Scene::load(path.to_str().unwrap()).unwrap();
    let mut before = today.clone();
    // The mesh as tobj gives it (shared vertices), normals as the loader made them before #32.
    let (models, _) = tobj::load_obj(&path, &tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() }).unwrap();
    let m = &models[0].mesh;
    before.mesh = Mesh { positions: m.positions.chunks_exact(3).map(|p| Vec3::new(p[0], p[1], p[2])).collect(), indices: m.indices.clone(), ..Mesh::default() };
    before.mesh.compute_normals();

    let device = Gpu::new();
    let (w, h) = (512, 384);
    let params = AoParams { technique: Technique::Gtao, radius: today.suggested_radius, ..AoParams::default() };
    let render = |scene: &Scene| {
        let mut frame = Frame::new(&device, scene, w, h, &[Effect::Ao, Effect::Blur], &params).unwrap();
        frame.record().unwrap();
        frame.run().unwrap();
        frame.outputs().unwrap()
    };
    let (now, then) = (render(&today), render(&before));
    // The boxes' pixels: where the floor alone would show something else.
    let mut floor = today.clone();
    floor.mesh = load(&scratch, "floor.obj", FLOOR).unwrap();
    let floor = render(&floor);
    let (mut all, mut boxes) = (Vec::new(), Vec::new());
    let mut past_3_of_255 = 0;
    for ((a, b), f) in now.gbuffer.texels.iter().zip(&then.gbuffer.texels).zip(&floor.gbuffer.texels) {
        if !common::is_covered(a) {
            continue;
        }
        let (na, nb) = (Vec3::new(a[0], a[1], a[2]), Vec3::new(b[0], b[1], b[2]));
        let tilt = na.angle_between(nb).to_degrees();
        all.push(tilt);
        if f[3] != a[3] {
            boxes.push(tilt);
        }
        // normals.png holds n · 0.5 + 0.5 in 8 bits.
        past_3_of_255 += ((na - nb).abs().max_element() * 0.5 * 255.0 > 3.0) as usize;
    }
    let quantiles = |v: &mut Vec<f32>| {
        v.sort_by(f32::total_cmp);
        [0.5, 0.9, 1.0].map(|q| v[((v.len() - 1) as f64 * q) as usize])
    };
    let (on_all, on_boxes) = (quantiles(&mut all), quantiles(&mut boxes));
    let (ao_now, ao_then) = (now.ao.unwrap(), then.ao.unwrap());
    let rmse = (ao_now.iter().zip(&ao_then).map(|(a, b)| f64::from(a - b).powi(2)).sum::<f64>() / ao_now.len() as f64).sqrt();
    println!(
        "{w}×{h}, {} covered pixels, {} on the boxes. The smoothed normals tilt from the flat faces' by (median, p90, max) {:.2}°, {:.2}°, {:.1}° over all covered pixels and {:.2}°, {:.2}°, {:.1}° on the boxes; {:.1} % of the covered pixels differ by more than 3/255 in normals.png; GTAO's AO (blurred, as ao.exr) by RMSE {rmse:.4} over the image",
        all.len(),
        boxes.len(),
        on_all[0],
        on_all[1],
        on_all[2],
        on_boxes[0],
        on_boxes[1],
        on_boxes[2],
        100.0 * past_3_of_255 as f64 / all.len() as f64
    );
    // What was measured is the smoothing: the faces tilted before, and today's G-buffer holds
    // the flat faces' normals exactly (the boxes have no edge under 30°).
    let mut flat = today.clone();
    flat.mesh.generate_normals(Smoothing::Flat);
    let flat = render(&flat);
    assert!(on_boxes[2] > 1.0, "the smoothed normals did not tilt");
    assert!(now.gbuffer.texels == flat.gbuffer.texels, "the loader's normals of boxes are not the flat faces'");
}
