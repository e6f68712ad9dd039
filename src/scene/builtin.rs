//! Scenes generated in code, so that nothing needs downloading.

use super::{Camera, Light, LightKind, Mesh, Scene};
use glam::{Quat, Vec3};
use std::f32::consts::{PI, TAU};

/// A regular grid over the parallelogram `origin + u·s + v·t`, s, t ∈ [0, 1], facing `u × v`.
pub fn grid(origin: Vec3, u: Vec3, v: Vec3, nu: u32, nv: u32) -> Mesh {
    let normal = u.cross(v).normalize();
    let mut mesh = Mesh::default();
    for j in 0..=nv {
        for i in 0..=nu {
            mesh.positions.push(origin + u * (i as f32 / nu as f32) + v * (j as f32 / nv as f32));
            mesh.normals.push(normal);
        }
    }
    let row = nu + 1;
    for j in 0..nv {
        for i in 0..nu {
            let a = j * row + i;
            mesh.indices.extend_from_slice(&[a, a + 1, a + row + 1, a, a + row + 1, a + row]);
        }
    }
    mesh
}

/// An axis-aligned box with flat-shaded faces, each an n × n grid.
pub fn cuboid(centre: Vec3, half: Vec3, n: u32) -> Mesh {
    let mut mesh = Mesh::default();
    let faces = [
        (Vec3::X, Vec3::Y, Vec3::Z),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::Z, Vec3::X),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::Y, Vec3::X),
    ];
    for (normal, a, b) in faces {
        let (a, b) = if a.cross(b).dot(normal) > 0.0 { (a, b) } else { (b, a) };
        let (ha, hb, hn) = (a * half, b * half, normal * half);
        mesh.append(&grid(centre + hn - ha - hb, ha * 2.0, hb * 2.0, n, n));
    }
    mesh
}

/// A UV sphere.
pub fn sphere(centre: Vec3, radius: f32, segments: u32, rings: u32) -> Mesh {
    let mut mesh = Mesh::default();
    for j in 0..=rings {
        let phi = PI * j as f32 / rings as f32;
        for i in 0..=segments {
            let theta = TAU * i as f32 / segments as f32;
            let n = Vec3::new(phi.sin() * theta.cos(), phi.cos(), phi.sin() * theta.sin());
            mesh.positions.push(centre + n * radius);
            mesh.normals.push(n);
        }
    }
    let row = segments + 1;
    for j in 0..rings {
        for i in 0..segments {
            let a = j * row + i;
            if j != 0 {
                mesh.indices.extend_from_slice(&[a, a + 1, a + row + 1]);
            }
            if j != rings - 1 {
                mesh.indices.extend_from_slice(&[a, a + row + 1, a + row]);
            }
        }
    }
    mesh
}

/// A torus around the y axis.
pub fn torus(centre: Vec3, major: f32, minor: f32, segments: u32, sides: u32) -> Mesh {
    let mut mesh = Mesh::default();
    for j in 0..=segments {
        let u = TAU * j as f32 / segments as f32;
        let ring = Vec3::new(u.cos(), 0.0, u.sin());
        for i in 0..=sides {
            let v = TAU * i as f32 / sides as f32;
            let n = ring * v.cos() + Vec3::Y * v.sin();
            mesh.positions.push(centre + ring * major + n * minor);
            mesh.normals.push(n);
        }
    }
    let row = sides + 1;
    for j in 0..segments {
        for i in 0..sides {
            let a = j * row + i;
            mesh.indices.extend_from_slice(&[a, a + row, a + row + 1, a, a + row + 1, a + 1]);
        }
    }
    mesh
}

/// An open vertical cylinder (a pillar or a leg) standing on y = base.
pub fn cylinder(base: Vec3, radius: f32, height: f32, segments: u32, stacks: u32) -> Mesh {
    let mut mesh = Mesh::default();
    for j in 0..=stacks {
        let y = height * j as f32 / stacks as f32;
        for i in 0..=segments {
            let a = TAU * i as f32 / segments as f32;
            let n = Vec3::new(a.cos(), 0.0, a.sin());
            mesh.positions.push(base + n * radius + Vec3::Y * y);
            mesh.normals.push(n);
        }
    }
    let row = segments + 1;
    for j in 0..stacks {
        for i in 0..segments {
            let a = j * row + i;
            mesh.indices.extend_from_slice(&[a, a + row, a + row + 1, a, a + row + 1, a + 1]);
        }
    }
    mesh
}

/// The default scene (about 50k triangles): a floor in a room corner, spheres and a torus
/// resting on it (contact areas), a staircase and the corner itself (concavities), a table
/// (an overhang), a row of thin pillars (thin features), and a far wall behind everything, so
/// that silhouettes stand against distant geometry.
pub fn default_scene() -> Scene {
    let mut m = Mesh::default();
    // Floor, 12 × 12, and the two walls of the corner behind-left.
    let (floor, wall, far) = (Vec3::new(0.78, 0.74, 0.68), Vec3::new(0.85, 0.85, 0.82), Vec3::new(0.6, 0.68, 0.8));
    m.append(&grid(Vec3::new(-6.0, 0.0, 6.0), Vec3::X * 12.0, Vec3::NEG_Z * 12.0, 80, 80).paint(floor));
    m.append(&grid(Vec3::new(-6.0, 0.0, -6.0), Vec3::X * 7.0, Vec3::Y * 3.5, 40, 20).paint(wall));
    m.append(&grid(Vec3::new(-6.0, 0.0, 6.0), Vec3::NEG_Z * 12.0, Vec3::Y * 3.5, 40, 20).paint(wall));
    // The far wall, well behind the floor's end.
    m.append(&grid(Vec3::new(-20.0, -2.0, -16.0), Vec3::X * 40.0, Vec3::Y * 16.0, 20, 10).paint(far));
    // Spheres on the floor, one in the corner.
    m.append(&sphere(Vec3::new(-1.0, 1.0, 0.5), 1.0, 64, 40).paint(Vec3::new(0.75, 0.2, 0.15)));
    m.append(&sphere(Vec3::new(1.6, 0.6, 2.2), 0.6, 64, 40).paint(Vec3::new(0.2, 0.55, 0.25)));
    m.append(&sphere(Vec3::new(-5.2, 0.8, -5.2), 0.8, 64, 40).paint(Vec3::new(0.2, 0.3, 0.7)));
    // A torus lying on the floor.
    m.append(&torus(Vec3::new(2.6, 0.3, -0.6), 1.0, 0.3, 96, 48).paint(Vec3::new(0.85, 0.55, 0.15)));
    // A table: a slab on four legs.
    let wood = Vec3::new(0.55, 0.38, 0.22);
    m.append(&cuboid(Vec3::new(-3.0, 1.3, 3.0), Vec3::new(1.2, 0.06, 0.8), 4).paint(wood));
    for (dx, dz) in [(-1.0, -0.65), (1.0, -0.65), (-1.0, 0.65), (1.0, 0.65)] {
        m.append(&cylinder(Vec3::new(-3.0 + dx, 0.0, 3.0 + dz), 0.06, 1.24, 16, 4).paint(wood));
    }
    // Thin pillars in a row.
    for i in 0..12 {
        m.append(&cylinder(Vec3::new(-2.0 + i as f32 * 0.45, 0.0, -3.2), 0.03, 2.5, 24, 8).paint(Vec3::new(0.5, 0.5, 0.55)));
    }
    // A staircase against the back wall.
    for s in 0..8 {
        let h = 0.25 * (s + 1) as f32;
        m.append(&cuboid(Vec3::new(0.5 + s as f32 * 0.3, h * 0.5, -5.6), Vec3::new(0.15, h * 0.5, 0.4), 2));
    }
    let camera = Camera {
        eye: [4.5, 4.2, 8.5],
        target: [-0.5, 0.6, -1.0],
        up: [0.0, 1.0, 0.0],
        fov_y_deg: 50.0,
        near: 0.1,
        far: 60.0,
    };
    Scene::new("default", m, camera, 1.0)
}

/// A semicircular arch in the plane z = `centre.z`, springing from `centre ± (radius, 0, 0)`:
/// its soffit (inner surface), extrados and both faces, a band `thickness` wide (radially) and
/// `depth` deep (along z), each surface `segments` quads around.
pub fn arch(centre: Vec3, radius: f32, thickness: f32, depth: f32, segments: u32) -> Mesh {
    let mut mesh = Mesh::default();
    let (r0, r1, dz) = (radius, radius + thickness, depth * 0.5);
    let at = |r: f32, a: f32, z: f32| centre + Vec3::new(r * a.cos(), r * a.sin(), z);
    let radial = |a: f32| Vec3::new(a.cos(), a.sin(), 0.0);
    // Each surface is a strip of quads over the angle; `corner(i, side)` gives the vertex and
    // its normal at angle step i on one of the strip's two edges.
    let mut strip = |corner: &dyn Fn(f32, usize) -> (Vec3, Vec3)| {
        let base = mesh.positions.len() as u32;
        for i in 0..=segments {
            let a = PI * i as f32 / segments as f32;
            for side in 0..2 {
                let (p, n) = corner(a, side);
                mesh.positions.push(p);
                mesh.normals.push(n);
            }
        }
        for i in 0..segments {
            let a = base + 2 * i;
            mesh.indices.extend_from_slice(&[a, a + 2, a + 3, a, a + 3, a + 1]);
        }
    };
    strip(&|a, side| (at(r0, a, if side == 0 { -dz } else { dz }), -radial(a)));
    strip(&|a, side| (at(r1, a, if side == 0 { dz } else { -dz }), radial(a)));
    strip(&|a, side| (at(if side == 0 { r0 } else { r1 }, a, dz), Vec3::Z));
    strip(&|a, side| (at(if side == 0 { r1 } else { r0 }, a, -dz), Vec3::NEG_Z));
    mesh
}

/// An interior (about 60k triangles): a hall with a floor, walls and a ceiling, two colonnades
/// of round columns carrying semicircular arches, crates on the floor and a low bench along a
/// wall. Large open areas (floor, walls, vaults seen from below) beside creases (column feet,
/// wall corners, the crates' contact edges), with the camera inside.
pub fn interior_scene() -> Scene {
    let mut m = Mesh::default();
    let (stone, plaster, floor, wood) =
        (Vec3::new(0.72, 0.70, 0.66), Vec3::new(0.86, 0.84, 0.80), Vec3::new(0.62, 0.58, 0.52), Vec3::new(0.55, 0.40, 0.25));
    // The hall: x ∈ [-6, 6], z ∈ [-14, 4], floor at y = 0, ceiling at y = 6.
    m.append(&grid(Vec3::new(-6.0, 0.0, 4.0), Vec3::X * 12.0, Vec3::NEG_Z * 18.0, 60, 90).paint(floor));
    m.append(&grid(Vec3::new(-6.0, 6.0, -14.0), Vec3::X * 12.0, Vec3::Z * 18.0, 30, 45).paint(plaster));
    m.append(&grid(Vec3::new(-6.0, 0.0, 4.0), Vec3::NEG_Z * 18.0, Vec3::Y * 6.0, 60, 20).paint(plaster));
    m.append(&grid(Vec3::new(6.0, 0.0, -14.0), Vec3::Z * 18.0, Vec3::Y * 6.0, 60, 20).paint(plaster));
    m.append(&grid(Vec3::new(-6.0, 0.0, -14.0), Vec3::X * 12.0, Vec3::Y * 6.0, 40, 20).paint(plaster));
    // Two colonnades at x = ±3.2, columns every 3 units, arches between them along z, and an
    // arch across the nave between each facing pair.
    for side in [-1.0f32, 1.0] {
        let x = 3.2 * side;
        for i in 0..6 {
            let z = 2.0 - 3.0 * i as f32;
            m.append(&cylinder(Vec3::new(x, 0.0, z), 0.3, 3.6, 32, 8).paint(stone));
            m.append(&cuboid(Vec3::new(x, 0.12, z), Vec3::new(0.42, 0.12, 0.42), 2).paint(stone));
            m.append(&cuboid(Vec3::new(x, 3.7, z), Vec3::new(0.4, 0.1, 0.4), 2).paint(stone));
            if i < 5 {
                let span = arch(Vec3::ZERO, 1.2, 0.3, 0.5, 24);
                let rotate = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
                let mut a = span;
                for (p, n) in a.positions.iter_mut().zip(a.normals.iter_mut()) {
                    *p = rotate * *p + Vec3::new(x, 3.8, z - 1.5);
                    *n = rotate * *n;
                }
                m.append(&a.paint(stone));
            }
        }
    }
    for i in 0..6 {
        m.append(&arch(Vec3::new(0.0, 3.8, 2.0 - 3.0 * i as f32), 2.9, 0.3, 0.5, 40).paint(stone));
    }
    // Crates on the floor, one leaning on another's side, and a bench against the left wall.
    m.append(&cuboid(Vec3::new(-1.2, 0.4, -2.0), Vec3::splat(0.4), 4).paint(wood));
    m.append(&cuboid(Vec3::new(-0.5, 0.3, -1.7), Vec3::splat(0.3), 4).paint(wood));
    m.append(&cuboid(Vec3::new(1.0, 0.5, -6.0), Vec3::new(0.8, 0.5, 0.5), 4).paint(wood));
    m.append(&cuboid(Vec3::new(-5.6, 0.25, -5.0), Vec3::new(0.35, 0.25, 3.0), 6).paint(wood));
    let camera = Camera { eye: [1.2, 1.7, 3.4], target: [-0.6, 1.4, -8.0], up: [0.0, 1.0, 0.0], fov_y_deg: 60.0, near: 0.05, far: 60.0 };
    let mut scene = Scene::new("interior", m, camera, 1.0);
    // The hall is closed: lamps under the vault, not the sun.
    scene.lights = [(-2.0, 0.0), (2.0, -6.0), (-1.0, -11.0)]
        .map(|(x, z)| Light { kind: LightKind::Point { position: [x, 5.2, z] }, color: [1.0, 0.92, 0.8], intensity: 9.0, shadows: false })
        .to_vec();
    scene
}

/// An open square plane of side 2·half, seen at `angle_deg` from its normal (0 = face-on),
/// filling the view: the first hard case (it must read unoccluded).
pub fn plane_scene(angle_deg: f32) -> Scene {
    let half = 1000.0;
    let mesh = grid(Vec3::new(-half, 0.0, half), Vec3::X * 2.0 * half, Vec3::NEG_Z * 2.0 * half, 8, 8);
    let angle = angle_deg.to_radians();
    let distance = 5.0;
    let eye = Quat::from_rotation_x(-angle) * Vec3::new(0.0, distance, 0.0);
    let up = Quat::from_rotation_x(-angle) * Vec3::NEG_Z;
    let camera = Camera { eye: eye.into(), target: [0.0, 0.0, 0.0], up: up.into(), fov_y_deg: 40.0, near: 0.05, far: 5000.0 };
    Scene::new(format!("plane-{angle_deg}"), mesh, camera, 0.5)
}

/// A large plane y = 0 and a sphere of radius r centred at height d above the origin (the
/// truth's analytic check).
pub fn builtin_mesh_plane_and_sphere(r: f32, d: f32) -> Mesh {
    let mut m = grid(Vec3::new(-50.0, 0.0, 50.0), Vec3::X * 100.0, Vec3::NEG_Z * 100.0, 4, 4);
    m.append(&sphere(Vec3::new(0.0, d, 0.0), r, 256, 128));
    m
}

/// A floor and two walls meeting in a corner, seen from the open side: a concavity with a
/// known ray-traced answer.
pub fn box_corner_scene() -> Scene {
    let mut m = Mesh::default();
    m.append(&grid(Vec3::new(0.0, 0.0, 4.0), Vec3::X * 4.0, Vec3::NEG_Z * 4.0, 16, 16));
    m.append(&grid(Vec3::new(0.0, 0.0, 0.0), Vec3::X * 4.0, Vec3::Y * 4.0, 16, 16));
    m.append(&grid(Vec3::new(0.0, 0.0, 4.0), Vec3::NEG_Z * 4.0, Vec3::Y * 4.0, 16, 16));
    let camera = Camera { eye: [3.5, 3.0, 3.5], target: [0.0, 0.3, 0.0], up: [0.0, 1.0, 0.0], fov_y_deg: 50.0, near: 0.05, far: 50.0 };
    Scene::new("box-corner", m, camera, 0.5)
}

/// A sphere resting on a plane: a contact area.
pub fn sphere_on_plane_scene() -> Scene {
    let mut m = grid(Vec3::new(-4.0, 0.0, 4.0), Vec3::X * 8.0, Vec3::NEG_Z * 8.0, 16, 16);
    m.append(&sphere(Vec3::new(0.0, 1.0, 0.0), 1.0, 64, 40));
    let camera = Camera { eye: [0.0, 2.5, 4.5], target: [0.0, 0.5, 0.0], up: [0.0, 1.0, 0.0], fov_y_deg: 45.0, near: 0.05, far: 50.0 };
    Scene::new("sphere-on-plane", m, camera, 0.5)
}

/// A thin, concave object (an L-shaped bracket of two thin slabs) far in front of a wall: the
/// silhouette case. The gap (4 units) is five times the suggested radius (0.8), so the
/// wall must read unoccluded around the bracket, and the bracket's own crease must not be
/// transported onto the wall.
pub fn thin_object_scene() -> Scene {
    let mut m = grid(Vec3::new(-6.0, -4.0, -4.0), Vec3::X * 12.0, Vec3::Y * 8.0, 24, 16);
    m.append(&cuboid(Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.04, 0.8), 4));
    m.append(&cuboid(Vec3::new(-0.96, 0.8, 0.0), Vec3::new(0.04, 0.8, 0.8), 4));
    let camera = Camera { eye: [1.5, 2.8, 4.0], target: [0.0, 0.2, -0.5], up: [0.0, 1.0, 0.0], fov_y_deg: 45.0, near: 0.05, far: 50.0 };
    Scene::new("thin-object", m, camera, 0.8)
}

/// A thin square pole (0.1 thick, a tenth of the suggested radius) standing on a floor 0.3 in
/// front of a wall: the case where thickness matters. Light reaches the wall and the floor behind
/// and beside the pole around it, which a ray tracer sees; a horizon method takes the pole for a
/// solid height field and darkens a halo behind it (docs/findings.md, "Visibility bitmask AO").
pub fn pole_before_wall_scene() -> Scene {
    let mut m = grid(Vec3::new(-4.0, 0.0, 4.0), Vec3::X * 8.0, Vec3::NEG_Z * 4.0, 32, 16);
    m.append(&grid(Vec3::new(-4.0, 0.0, 0.0), Vec3::X * 8.0, Vec3::Y * 4.0, 32, 16));
    m.append(&cuboid(Vec3::new(0.0, 1.2, 0.35), Vec3::new(0.05, 1.2, 0.05), 8));
    let camera = Camera { eye: [0.9, 1.5, 3.0], target: [0.0, 0.9, 0.0], up: [0.0, 1.0, 0.0], fov_y_deg: 50.0, near: 0.05, far: 50.0 };
    Scene::new("pole-before-wall", m, camera, 1.0)
}

/// A sphere alone in empty space: convex, with a silhouette against the background all around.
pub fn floating_sphere_scene() -> Scene {
    let m = sphere(Vec3::ZERO, 1.0, 64, 40);
    let camera = Camera { eye: [0.0, 0.0, 4.0], target: [0.0, 0.0, 0.0], up: [0.0, 1.0, 0.0], fov_y_deg: 45.0, near: 0.05, far: 50.0 };
    Scene::new("floating-sphere", m, camera, 0.5)
}

/// The camera inside a closed box (seen from within: every pixel is a wall, floor or ceiling).
pub fn closed_box_scene() -> Scene {
    let m = cuboid(Vec3::new(0.0, 1.0, 0.0), Vec3::new(2.0, 1.0, 2.0), 8);
    let camera = Camera { eye: [1.2, 1.3, 1.5], target: [-1.0, 0.5, -1.0], up: [0.0, 1.0, 0.0], fov_y_deg: 70.0, near: 0.05, far: 20.0 };
    Scene::new("closed-box", m, camera, 0.5)
}

/// The built-in scenes, with what each is for.
pub fn builtin_descriptions() -> Vec<(&'static str, &'static str)> {
    vec![
        ("default", "about 46k triangles: contact areas, concavities, an overhang, thin pillars, a far wall"),
        ("plane", "an open plane, face-on (must read unoccluded)"),
        ("plane-<degrees>", "the open plane seen at that angle from its normal, 0 to 89.9"),
        ("box-corner", "a floor and two walls meeting in a corner"),
        ("sphere-on-plane", "a sphere resting on a plane: a contact area"),
        ("thin-object", "a thin L-shaped bracket far in front of a wall: silhouettes"),
        ("pole-before-wall", "a pole a tenth of R thick, 0.3 R before a wall, on a floor: where a thickness matters"),
        ("floating-sphere", "a lone sphere against empty background"),
        ("closed-box", "the camera inside a closed box"),
        ("interior", "about 60k triangles: a hall with colonnades, arches, crates and a floor; the camera inside"),
    ]
}

/// The names `Scene::load` accepts besides OBJ and scene-file paths.
pub fn builtin_names() -> Vec<&'static str> {
    builtin_descriptions().into_iter().map(|d| d.0).collect()
}

/// A built-in scene by name.
pub fn builtin_scene(name: &str) -> Option<Scene> {
    match name {
        "default" => Some(default_scene()),
        "plane" => Some(plane_scene(0.0)),
        "box-corner" => Some(box_corner_scene()),
        "sphere-on-plane" => Some(sphere_on_plane_scene()),
        "thin-object" => Some(thin_object_scene()),
        "pole-before-wall" => Some(pole_before_wall_scene()),
        "floating-sphere" => Some(floating_sphere_scene()),
        "closed-box" => Some(closed_box_scene()),
        "interior" => Some(interior_scene()),
        _ => name.strip_prefix("plane-").and_then(|a| a.parse::<f32>().ok()).filter(|a| (0.0..90.0).contains(a)).map(plane_scene),
    }
}
