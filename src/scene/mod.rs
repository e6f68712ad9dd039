//! Scenes: triangle meshes (from OBJ or glTF files, or generated in code) and a camera that frames them.

mod builtin;
mod effect;
mod file;
pub mod framing;
mod gltf;
mod normals;
mod obj;

pub use builtin::{
    arch, box_corner_scene, builtin_descriptions, cuboid, grid, builtin_mesh_plane_and_sphere, builtin_names, builtin_scene, closed_box_scene, default_scene, floating_sphere_scene, interior_scene, plane_scene, pole_before_wall_scene, sphere_on_plane_scene,
    thin_object_scene,
};
pub use crate::ao::Intrinsics;
pub use effect::Effect;
pub use file::load_scene_file;
pub use self::gltf::{glb_container, load_gltf, write_glb, GltfScene};
pub use normals::{Smoothing, SMOOTHING_ANGLE_DEG};
pub use obj::load_obj;

use crate::ao::overrides::AoOverrides;
use crate::error::{Error, Result};
use glam::{Mat4, Vec3, Vec4};
use serde::Serialize;
use std::path::Path;

/// The albedo of geometry that names no material.
pub const DEFAULT_ALBEDO: Vec3 = Vec3::new(0.8, 0.8, 0.8);

/// An indexed triangle mesh; every vertex has a position, a normal and a diffuse albedo (world
/// space). `colors` may be shorter than `positions`: the rest are [`DEFAULT_ALBEDO`].
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub colors: Vec<Vec3>,
    pub indices: Vec<u32>,
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Appends another mesh.
    pub fn append(&mut self, other: &Mesh) {
        let base = self.positions.len() as u32;
        self.colors.resize(self.positions.len(), DEFAULT_ALBEDO);
        self.colors.extend((0..other.positions.len()).map(|i| other.colors.get(i).copied().unwrap_or(DEFAULT_ALBEDO)));
        self.positions.extend_from_slice(&other.positions);
        self.normals.extend_from_slice(&other.normals);
        self.indices.extend(other.indices.iter().map(|i| i + base));
    }

    /// Axis-aligned bounds (min, max).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for p in &self.positions {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        (lo, hi)
    }

    /// Gives every vertex the albedo `color`.
    pub fn paint(mut self, color: Vec3) -> Mesh {
        self.colors = vec![color; self.positions.len()];
        self
    }

    /// Interleaved position, normal, albedo: the G-buffer pipeline's vertex layout.
    pub fn interleaved(&self) -> Vec<[f32; 9]> {
        (0..self.positions.len())
            .map(|i| {
                let (p, n) = (self.positions[i], self.normals[i]);
                let c = self.colors.get(i).copied().unwrap_or(DEFAULT_ALBEDO);
                [p.x, p.y, p.z, n.x, n.y, n.z, c.x, c.y, c.z]
            })
            .collect()
    }

    /// Area-weighted vertex normals over shared vertices, smooth across every edge: for a
    /// generated mesh that is smooth everywhere. A model's loader uses
    /// [`Mesh::generate_normals`] instead, which keeps its creases. Degenerate triangles add
    /// nothing; a vertex with no area around it keeps a zero normal, which the G-buffer pass
    /// replaces by the face normal.
    pub fn compute_normals(&mut self) {
        self.normals = vec![Vec3::ZERO; self.positions.len()];
        for tri in self.indices.chunks_exact(3) {
            let [a, b, c] = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
            let n = (self.positions[b] - self.positions[a]).cross(self.positions[c] - self.positions[a]);
            if n.is_finite() {
                for i in [a, b, c] {
                    self.normals[i] += n;
                }
            }
        }
        for n in &mut self.normals {
            *n = n.normalize_or_zero();
        }
    }
}

/// A pinhole camera.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Camera {
    pub eye: [f32; 3],
    pub target: [f32; 3],
    pub up: [f32; 3],
    /// Vertical field of view, degrees.
    pub fov_y_deg: f32,
    pub near: f32,
    pub far: f32,
}

/// The near plane's floor, as a fraction of the scene's diagonal D, for an eye inside the
/// bounds (or beside them, where they reach behind it). The G-buffer itself stores linear view
/// depth λ = −z in 32-bit float (`GBUFFER_FORMAT`, written from the interpolated view-space
/// position), relative precision 2⁻²⁴ whatever the planes; near and far only decide what is
/// clipped and what the D32_SFLOAT depth *test* can tell apart. That test stores
/// d = F (λ − N) / (λ (F − N)), whose float spacing is 2⁻²⁴ for d ≥ ½, so two surfaces at depth
/// λ resolve when they are Δλ ≈ 2⁻²⁴ λ² / N apart (F ≫ N). At the far end of an interior
/// (λ ≈ F ≤ D) with N = f D that is Δλ ≈ 2⁻²⁴ D / f: with f = 1e-3, 6e-5 D (1.3 mm in the
/// built-in 22 m hall), finer than any geometry a scene separates, while the near plane cuts
/// only what lies within 1/1000 of the scene's size from the eye. f = 1e-5 would blur the test
/// to 0.6 % of D at the far wall.
pub const NEAR_FRACTION: f32 = 1e-3;

/// How far inside the nearest corner's depth the near plane lies, and how far beyond the
/// farthest corner the far plane, so that rounding never clips the bounds' own faces.
pub const CLIP_MARGIN: f32 = 0.01;

impl Camera {
    /// The first view of a mesh with no camera given: from inside when the mesh is closed around
    /// its middle (an interior), from outside when it is an object (`framing::frame`).
    pub fn framing(mesh: &Mesh) -> Camera {
        framing::frame(mesh).camera
    }

    /// A camera at `eye` looking at `target`, +y up, with near and far fitted to `bounds`
    /// ([`Camera::fit_clip_planes`]).
    pub fn looking(eye: Vec3, target: Vec3, fov_y_deg: f32, bounds: (Vec3, Vec3)) -> Camera {
        let mut camera = Camera { eye: eye.into(), target: target.into(), up: [0.0, 1.0, 0.0], fov_y_deg, near: 1.0, far: 2.0 };
        camera.fit_clip_planes(bounds);
        camera
    }

    /// Sets near and far from the eye and the scene's bounds (min, max): every place that sets a
    /// camera calls this (the framing, `--eye/--target/--fov`, scene files without near/far).
    /// - far: the distance to the farthest corner of the bounds (plus [`CLIP_MARGIN`]);
    /// - near: the nearest corner's depth along the view direction, when the bounds lie wholly
    ///   in front of the eye (no geometry in them can be nearer), else — the eye inside the
    ///   bounds, or beside them — [`NEAR_FRACTION`] of the diagonal, which is also the floor.
    ///
    /// Both depend on the eye and the view direction only, not the field of view or aspect.
    pub fn fit_clip_planes(&mut self, (lo, hi): (Vec3, Vec3)) {
        let eye = Vec3::from(self.eye);
        let forward = (Vec3::from(self.target) - eye).normalize_or_zero();
        let diagonal = (hi - lo).length();
        // A point (or empty, or overflowing) bounds has no size to take a fraction of.
        let extent = if diagonal.is_finite() && diagonal > 0.0 { diagonal } else { eye.length().max(1.0) };
        let (mut nearest, mut farthest) = (f32::INFINITY, 0.0f32);
        for i in 0..8 {
            let corner = Vec3::new(if i & 1 == 0 { lo.x } else { hi.x }, if i & 2 == 0 { lo.y } else { hi.y }, if i & 4 == 0 { lo.z } else { hi.z });
            let d = corner - eye;
            nearest = nearest.min(d.dot(forward));
            farthest = farthest.max(d.length());
        }
        // `max` ignores a NaN from empty bounds: the floor stands.
        let near = (nearest * (1.0 - CLIP_MARGIN)).max(NEAR_FRACTION * extent);
        let far = farthest * (1.0 + CLIP_MARGIN);
        self.near = near;
        self.far = if far.is_finite() && far > near { far } else { near / NEAR_FRACTION };
    }

    /// World → view: right-handed, the camera at the origin looking down -z, +y up.
    pub fn view(&self) -> Mat4 {
        let eye = Vec3::from(self.eye);
        let forward = (Vec3::from(self.target) - eye).normalize();
        // An `up` parallel to the view direction leaves the roll undefined: fall back to another.
        let side = forward.cross(Vec3::from(self.up)).try_normalize().unwrap_or_else(|| {
            let up = if forward.y.abs() < 0.99 { Vec3::Y } else { Vec3::Z };
            forward.cross(up).normalize()
        });
        let up = side.cross(forward);
        Mat4::from_cols(
            Vec4::new(side.x, up.x, -forward.x, 0.0),
            Vec4::new(side.y, up.y, -forward.y, 0.0),
            Vec4::new(side.z, up.z, -forward.z, 0.0),
            Vec4::new(-side.dot(eye), -up.dot(eye), forward.dot(eye), 1.0),
        )
    }

    /// View → Vulkan clip space: depth 0 at the near plane to 1 at the far plane, y pointing
    /// down the image:
    ///     x_c = (g / aspect) x,  y_c = -g y,  z_c = (F z + N F) / (N - F),  w_c = -z,
    /// with g = 1 / tan(fov_y / 2).
    pub fn projection(&self, aspect: f32) -> Mat4 {
        let g = 1.0 / (self.fov_y_deg.to_radians() * 0.5).tan();
        let (n, f) = (self.near, self.far);
        Mat4::from_cols(
            Vec4::new(g / aspect, 0.0, 0.0, 0.0),
            Vec4::new(0.0, -g, 0.0, 0.0),
            Vec4::new(0.0, 0.0, f / (n - f), -1.0),
            Vec4::new(0.0, 0.0, n * f / (n - f), 0.0),
        )
    }

    /// The intrinsics the AO kernels reconstruct positions with.
    pub fn intrinsics(&self, width: u32, height: u32) -> Intrinsics {
        let focal = height as f32 * 0.5 / (self.fov_y_deg.to_radians() * 0.5).tan();
        Intrinsics { focal, principal: [width as f32 * 0.5, height as f32 * 0.5] }
    }
}


/// A light of the final shading.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LightKind {
    /// Parallel light; `direction` points *towards* the light (world space).
    Directional { direction: [f32; 3] },
    /// A point light at `position` (world space), falling off as 1/d².
    Point { position: [f32; 3] },
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Light {
    pub kind: LightKind,
    pub color: [f32; 3],
    pub intensity: f32,
    /// Whether the light casts shadows (gets a shadow map).
    pub shadows: bool,
}

/// What a scene file says about how to render it, beyond its geometry.
#[derive(Clone, Debug, Default)]
pub struct SceneSettings {
    /// The effects the scene calls for (`None`: the command's default, AO and blur).
    pub effects: Option<Vec<Effect>>,
    pub resolution: Option<(u32, u32)>,
    /// The `[ao]` table: parameters left out keep the command line's or the defaults. Its
    /// `power` is the AO's strength in the final shading and the displayed AO, AO^power (HBAO+'s
    /// power exponent, XeGTAO's FinalValuePower); the raw AO every metric reads is left as it is.
    pub ao: AoOverrides,
}

impl SceneSettings {
    /// The power, [`DEFAULT_POWER`](crate::ao::overrides::DEFAULT_POWER) where the scene
    /// names none.
    pub fn ao_power(&self) -> f32 {
        self.ao.power()
    }
}

/// A mesh with the camera to render it from, its lights, and its settings.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: String,
    pub mesh: Mesh,
    pub camera: Camera,
    /// Other cameras a scene file names (the first is `camera`).
    pub extra_cameras: Vec<Camera>,
    /// A radius that suits the scene's scale (the `render` default).
    pub suggested_radius: f32,
    pub lights: Vec<Light>,
    /// Ambient radiance of the final shading (scaled by AO).
    pub ambient: [f32; 3],
    /// Background colour of the final shading.
    pub sky: [f32; 3],
    pub settings: SceneSettings,
    /// Which side the framing looked at, when no camera was given and `camera` is the framing's.
    pub framing: Option<framing::FramingKind>,
}

impl Scene {
    /// A scene with the default lighting: one white directional light from above-front-right
    /// with shadows, a soft blue-grey ambient, a grey sky.
    pub fn new(name: impl Into<String>, mesh: Mesh, camera: Camera, suggested_radius: f32) -> Scene {
        Scene {
            name: name.into(),
            mesh,
            camera,
            extra_cameras: Vec::new(),
            suggested_radius,
            lights: vec![Light { kind: LightKind::Directional { direction: [0.4, 1.0, 0.6] }, color: [1.0, 0.96, 0.9], intensity: 1.3, shadows: true }],
            ambient: [0.32, 0.35, 0.42],
            sky: [0.62, 0.66, 0.72],
            settings: SceneSettings::default(),
            framing: None,
        }
    }

    /// The same scene scaled by `factor` about the origin (mesh, camera and suggested radius):
    /// the AO image must not change (a hard case).
    pub fn scaled(&self, factor: f32) -> Scene {
        let mut s = self.clone();
        for p in &mut s.mesh.positions {
            *p *= factor;
        }
        s.camera.eye = (Vec3::from(s.camera.eye) * factor).into();
        s.camera.target = (Vec3::from(s.camera.target) * factor).into();
        s.camera.near *= factor;
        s.camera.far *= factor;
        s.suggested_radius *= factor;
        s.name = format!("{} ×{factor}", self.name);
        s
    }

    /// The scene's mirror image in the plane x = 0 (mesh, normals, camera and lights): correct
    /// AO of the mirrored scene is the mirror image of the scene's AO.
    pub fn mirrored_x(&self) -> Scene {
        let flip = |v: [f32; 3]| [-v[0], v[1], v[2]];
        let mut s = self.clone();
        for p in &mut s.mesh.positions {
            p.x = -p.x;
        }
        for n in &mut s.mesh.normals {
            n.x = -n.x;
        }
        for camera in std::iter::once(&mut s.camera).chain(&mut s.extra_cameras) {
            camera.eye = flip(camera.eye);
            camera.target = flip(camera.target);
            camera.up = flip(camera.up);
        }
        for light in &mut s.lights {
            light.kind = match light.kind {
                LightKind::Directional { direction } => LightKind::Directional { direction: flip(direction) },
                LightKind::Point { position } => LightKind::Point { position: flip(position) },
            };
        }
        s.name = format!("{} mirrored", self.name);
        s
    }

    /// `spec` is a built-in scene name or the path of an OBJ, glTF (.gltf, .glb) or scene file
    /// (.toml).
    pub fn load(spec: &str) -> Result<Scene> {
        if let Some(scene) = builtin_scene(spec) {
            return Ok(scene);
        }
        let path = Path::new(spec);
        if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml")) {
            return file::load_scene_file(path);
        }
        if is_gltf(path) {
            let gltf = load_gltf_noting(path)?;
            let mut cameras = gltf.cameras.into_iter();
            // The file's first camera, else the first view an OBJ gets (inside an interior,
            // outside an object).
            let (camera, kind) = match cameras.next() {
                Some(camera) => (camera, None),
                None => {
                    let framed = framing::frame(&gltf.mesh);
                    (framed.camera, Some(framed.kind))
                }
            };
            let (lo, hi) = gltf.mesh.bounds();
            let mut scene = Scene::new(spec, gltf.mesh, camera, (hi - lo).length() * 0.04);
            scene.extra_cameras = cameras.collect();
            scene.framing = kind;
            return Ok(scene);
        }
        if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj")) || path.exists() {
            let mesh = load_obj(path)?;
            let framed = framing::frame(&mesh);
            let (lo, hi) = mesh.bounds();
            let suggested_radius = (hi - lo).length() * 0.04;
            let mut scene = Scene::new(spec, mesh, framed.camera, suggested_radius);
            scene.framing = Some(framed.kind);
            return Ok(scene);
        }
        Err(Error::InvalidParameter(format!(
            "scene {spec:?} is neither a built-in scene ({}), an OBJ or glTF file (.obj, .gltf, .glb) nor a scene file (.toml)",
            builtin_names().join(", ")
        )))
    }
}

/// Whether the file's extension names glTF (.gltf, .glb).
fn is_gltf(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// Loads a glTF file and says on stderr, in one line, what it skipped (points, lines,
/// orthographic cameras), so that a scene missing a part is not a silent surprise.
fn load_gltf_noting(path: &Path) -> Result<GltfScene> {
    let gltf = load_gltf(path)?;
    if let Some(note) = gltf.skipped_note(path) {
        eprintln!("{note}");
    }
    Ok(gltf)
}
