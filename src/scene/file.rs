//! Scene files (TOML): meshes with transforms and materials, cameras, lights, the AO settings,
//! the output resolution and the effects the scene calls for. Every mistake is an error that
//! names the file, the line and what is wrong.
//!
//! ```toml
//! effects = ["ao", "blur", "shading", "direct", "shadows"]
//! resolution = [1024, 768]
//! ambient = [0.55, 0.6, 0.7]        # optional
//! sky = [0.62, 0.66, 0.72]          # optional
//!
//! [ao]                              # every key optional, as render's flags (ao::overrides)
//! technique = "hbao"
//! variant = "separable"
//! size = 11                         # or preset = "low", "medium", "high", "ultra"
//! radius = 0.5
//! pattern = 4
//! layout = "world"                  # or "pixel": one tap a pixel, the paper's Eq. (1)
//! depth_mip = false                 # true: taps 16 px or more out read a depth MIP
//! tap_depth = "r32f"                # or "gbuffer", "r16f": what the taps read
//! blur = "separable"                # or "bilateral", "box"
//! power = 2.2                       # the AO's strength in the shading and ao.png: AO^power
//!
//! [[mesh]]
//! obj = "meshes/bunny.obj"          # relative to this file; the MTL's diffuse colours apply
//! translate = [0, 0, 0]
//! rotate_deg = [0, 90, 0]           # about x, then y, then z
//! scale = 2.0                       # or [sx, sy, sz]
//! diffuse = [0.8, 0.3, 0.2]         # overrides the MTL
//!
//! [[mesh]]
//! gltf = "meshes/chair.glb"         # glTF 2.0 (.gltf or .glb), relative to this file: every
//!                                   # triangle of its default scene, placed by its nodes, its
//!                                   # base colours applied; then translate/rotate_deg/scale/
//!                                   # diffuse as for obj. Its cameras are not read here (the
//!                                   # scene's are the [[camera]] entries). An obj = "…" that
//!                                   # names a .gltf or .glb is read as glTF too.
//!
//! [[mesh]]
//! builtin = "sphere"                # sphere, box, plane, torus, cylinder, or the geometry of a
//!                                   # built-in scene: default-scene, interior-scene
//! radius = 1.0                      # generator parameters, see MeshEntry
//!
//! [[camera]]                        # the first is used; none: the framing (scene::framing)
//! eye = [4, 3, 6]
//! target = [0, 0.5, 0]
//! fov_y_deg = 45
//! near = 0.05                       # optional, both: derived from the eye and the bounds
//! far = 100                         # (Camera::fit_clip_planes)
//!
//! [[light]]
//! type = "directional"              # or "point", with position = [x, y, z]
//! direction = [0.4, 1, 0.6]         # towards the light
//! color = [1, 1, 1]
//! intensity = 2.0
//! shadows = true
//! ```

use super::builtin::{cuboid, cylinder, grid, sphere, torus};
use super::{Camera, Light, LightKind, Mesh, Scene, SceneSettings};
use crate::error::{Error, Result};
use super::Effect;
use crate::ao::overrides::AoOverrides;
use glam::{EulerRot, Mat3, Quat, Vec3};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    name: Option<String>,
    effects: Option<Spanned<Vec<Spanned<Effect>>>>,
    resolution: Option<[u32; 2]>,
    ambient: Option<[f32; 3]>,
    sky: Option<[f32; 3]>,
    /// The AO parameters, read as the command line reads them (`ao::overrides`).
    #[serde(default)]
    ao: AoOverrides,
    #[serde(default)]
    mesh: Vec<Spanned<MeshEntry>>,
    #[serde(default)]
    camera: Vec<CameraEntry>,
    #[serde(default)]
    light: Vec<LightEntry>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Scale {
    Uniform(f32),
    PerAxis([f32; 3]),
}

/// One mesh: an OBJ file or a built-in generator, placed by scale, rotation, translation.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MeshEntry {
    obj: Option<Spanned<String>>,
    gltf: Option<Spanned<String>>,
    builtin: Option<Spanned<String>>,
    /// sphere, cylinder: radius (default 1); torus: tube radius `minor` and ring `radius`.
    radius: Option<f32>,
    /// torus: tube radius (default 0.25).
    minor: Option<f32>,
    /// cylinder: height (default 1).
    height: Option<f32>,
    /// box: full extents (default [1, 1, 1]); plane: [width, _, depth] (default [10, _, 10]).
    size: Option<[f32; 3]>,
    /// Tessellation: segments around (default 48) …
    segments: Option<u32>,
    /// … and rings / rows (default 32).
    rings: Option<u32>,
    translate: Option<[f32; 3]>,
    rotate_deg: Option<[f32; 3]>,
    scale: Option<Scale>,
    diffuse: Option<[f32; 3]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraEntry {
    eye: [f32; 3],
    target: [f32; 3],
    up: Option<[f32; 3]>,
    fov_y_deg: Option<f32>,
    near: Option<f32>,
    far: Option<f32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "lowercase", tag = "type")]
enum LightEntry {
    Directional { direction: [f32; 3], color: Option<[f32; 3]>, intensity: Option<f32>, shadows: Option<bool> },
    Point { position: [f32; 3], color: Option<[f32; 3]>, intensity: Option<f32>, shadows: Option<bool> },
}

/// Line number (1-based) of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].bytes().filter(|&b| b == b'\n').count() + 1
}

struct Ctx<'a> {
    path: &'a Path,
    text: &'a str,
}

impl Ctx<'_> {
    fn error_at(&self, offset: usize, message: impl std::fmt::Display) -> Error {
        Error::Other(format!("{}:{}: {message}", self.path.display(), line_of(self.text, offset)))
    }
}

/// Loads a scene file.
pub fn load_scene_file(path: &Path) -> Result<Scene> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
    let ctx = Ctx { path, text: &text };
    let file: SceneFile = toml::from_str(&text).map_err(|e| {
        let message = e.message().to_string();
        match e.span() {
            Some(span) => ctx.error_at(span.start, message),
            None => Error::Other(format!("{}: {message}", path.display())),
        }
    })?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();

    // Effects and their prerequisites.
    let effects = match &file.effects {
        Some(list) => {
            let values: Vec<Effect> = list.get_ref().iter().map(|e| *e.get_ref()).collect();
            if let Err((effect, needed)) = Effect::check_set(&values) {
                let at = list.get_ref().iter().find(|e| *e.get_ref() == effect).map_or(list.span().start, |e| e.span().start);
                return Err(ctx.error_at(at, format!("effect \"{effect}\" needs \"{needed}\", which the scene does not list")));
            }
            if values.is_empty() {
                return Err(ctx.error_at(list.span().start, "effects is empty: list at least one of ao, shading"));
            }
            Some(values)
        }
        None => None,
    };

    // Meshes.
    if file.mesh.is_empty() {
        return Err(Error::Other(format!("{}: the scene has no [[mesh]]", path.display())));
    }
    let mut mesh = Mesh::default();
    for entry in &file.mesh {
        mesh.append(&build_mesh(&ctx, &dir, entry)?);
    }

    // Cameras: near and far, where the file leaves them out, fitted to the bounds from the eye.
    let bounds = mesh.bounds();
    let mut cameras = Vec::new();
    for (i, c) in file.camera.iter().enumerate() {
        let fov_y_deg = c.fov_y_deg.unwrap_or(45.0);
        let up = c.up.unwrap_or([0.0, 1.0, 0.0]);
        let finite = Vec3::from(c.eye).is_finite() && Vec3::from(c.target).is_finite() && Vec3::from(up).is_finite();
        let planes_ok = c.near.is_none_or(|n| n.is_finite() && n > 0.0) && c.far.is_none_or(|f| f.is_finite() && f > 0.0);
        if !(finite && planes_ok && fov_y_deg > 0.0 && fov_y_deg < 180.0 && Vec3::from(c.eye) != Vec3::from(c.target)) {
            return Err(Error::Other(format!(
                "{}: camera {} is invalid (needs finite numbers, 0 < fov_y_deg < 180, positive near and far, eye ≠ target)",
                path.display(),
                i + 1
            )));
        }
        let mut camera = Camera::looking(Vec3::from(c.eye), Vec3::from(c.target), fov_y_deg, bounds);
        camera.up = up;
        let derived = (camera.near, camera.far);
        camera.near = c.near.unwrap_or(camera.near);
        camera.far = c.far.unwrap_or(camera.far);
        if camera.near >= camera.far {
            let source = |given: Option<f32>| if given.is_some() { "given" } else { "derived from the scene's bounds" };
            return Err(Error::Other(format!(
                "{}: camera {}: near {} ({}) is not nearer than far {} ({}); leave both out to derive them from the eye (near {:.4}, far {:.4} here)",
                path.display(),
                i + 1,
                camera.near,
                source(c.near),
                camera.far,
                source(c.far),
                derived.0,
                derived.1
            )));
        }
        cameras.push(camera);
    }
    let framed = cameras.is_empty().then(|| super::framing::frame(&mesh));
    let camera = match framed {
        Some(f) => f.camera,
        None => cameras.remove(0),
    };

    let settings = SceneSettings { effects, resolution: file.resolution.map(|r| (r[0], r[1])), ao: file.ao };

    let (lo, hi) = mesh.bounds();
    let mut scene = Scene::new(file.name.clone().unwrap_or_else(|| path.display().to_string()), mesh, camera, (hi - lo).length() * 0.04);
    scene.extra_cameras = cameras;
    scene.settings = settings;
    scene.framing = framed.map(|f| f.kind);
    for (name, value) in [("ambient", file.ambient), ("sky", file.sky)] {
        if value.is_some_and(|v| !v.iter().all(|x| x.is_finite() && *x >= 0.0)) {
            return Err(Error::Other(format!("{}: {name} must be three finite, non-negative numbers", path.display())));
        }
    }
    if let Some(a) = file.ambient {
        scene.ambient = a;
    }
    if let Some(s) = file.sky {
        scene.sky = s;
    }
    for (i, l) in file.light.iter().enumerate() {
        let (v, color, intensity) = match l {
            LightEntry::Directional { direction, color, intensity, .. } => (*direction, *color, *intensity),
            LightEntry::Point { position, color, intensity, .. } => (*position, *color, *intensity),
        };
        let ok = v.iter().all(|x| x.is_finite())
            && color.is_none_or(|c| c.iter().all(|x| x.is_finite() && *x >= 0.0))
            && intensity.is_none_or(|x| x.is_finite() && x >= 0.0)
            && !matches!(l, LightEntry::Directional { direction, .. } if Vec3::from(*direction).length_squared() == 0.0);
        if !ok {
            return Err(Error::Other(format!(
                "{}: light {} is invalid (finite numbers, a non-zero direction, colour and intensity not negative)",
                path.display(),
                i + 1
            )));
        }
    }
    if !file.light.is_empty() {
        scene.lights = file
            .light
            .iter()
            .map(|l| match *l {
                LightEntry::Directional { direction, color, intensity, shadows } => Light {
                    kind: LightKind::Directional { direction },
                    color: color.unwrap_or([1.0; 3]),
                    intensity: intensity.unwrap_or(1.0),
                    shadows: shadows.unwrap_or(false),
                },
                LightEntry::Point { position, color, intensity, shadows } => Light {
                    kind: LightKind::Point { position },
                    color: color.unwrap_or([1.0; 3]),
                    intensity: intensity.unwrap_or(1.0),
                    shadows: shadows.unwrap_or(false),
                },
            })
            .collect();
    }
    Ok(scene)
}

fn build_mesh(ctx: &Ctx, dir: &Path, entry: &Spanned<MeshEntry>) -> Result<Mesh> {
    let e = entry.get_ref();
    let at = entry.span().start;
    // `gltf = "…"` names a file as `obj = "…"` does; an `obj` with a glTF extension is read as glTF.
    let file_key = match (&e.obj, &e.gltf) {
        (Some(_), Some(_)) => return Err(ctx.error_at(at, "a [[mesh]] has either obj or gltf, not both")),
        (Some(obj), None) => Some((obj, super::is_gltf(Path::new(obj.get_ref())))),
        (None, gltf) => gltf.as_ref().map(|g| (g, true)),
    };
    let mut mesh = match (file_key, &e.builtin) {
        (Some((obj, is_gltf)), None) => {
            let file: PathBuf = dir.join(obj.get_ref());
            if !file.is_file() {
                return Err(ctx.error_at(obj.span().start, format!("mesh file {:?} not found (looked for {})", obj.get_ref(), file.display())));
            }
            if is_gltf {
                super::load_gltf_noting(&file).map_err(|err| ctx.error_at(obj.span().start, err))?.mesh
            } else {
                super::load_obj(&file).map_err(|err| ctx.error_at(obj.span().start, err))?
            }
        }
        (None, Some(name)) => {
            let positive = |v: Option<f32>| v.is_none_or(|v| v.is_finite() && v > 0.0);
            let size_ok = e.size.is_none_or(|s| s.iter().all(|v| v.is_finite() && *v >= 0.0));
            if !(positive(e.radius) && positive(e.minor) && positive(e.height) && size_ok) {
                return Err(ctx.error_at(at, "radius, minor and height must be positive and finite, size finite and not negative"));
            }
            let r = e.radius.unwrap_or(1.0);
            let seg = e.segments.unwrap_or(48).clamp(3, 1024);
            let rings = e.rings.unwrap_or(32).clamp(2, 1024);
            match name.get_ref().as_str() {
                "sphere" => sphere(Vec3::ZERO, r, seg, rings),
                "box" => cuboid(Vec3::ZERO, Vec3::from(e.size.unwrap_or([1.0; 3])) * 0.5, 1),
                "plane" => {
                    let s = e.size.unwrap_or([10.0, 0.0, 10.0]);
                    grid(Vec3::new(-s[0] * 0.5, 0.0, s[2] * 0.5), Vec3::X * s[0], Vec3::NEG_Z * s[2], seg, rings)
                }
                "torus" => torus(Vec3::ZERO, r, e.minor.unwrap_or(0.25), seg, rings),
                "cylinder" => cylinder(Vec3::ZERO, r, e.height.unwrap_or(1.0), seg, rings),
                // The built-in scenes' geometry, to light, frame or combine in a scene file.
                "default-scene" => super::builtin::default_scene().mesh,
                "interior-scene" => super::builtin::interior_scene().mesh,
                other => {
                    return Err(ctx.error_at(
                        name.span().start,
                        format!("unknown built-in mesh {other:?}; expected one of: sphere, box, plane, torus, cylinder, default-scene, interior-scene"),
                    ))
                }
            }
        }
        (Some(_), Some(_)) => return Err(ctx.error_at(at, "a [[mesh]] has either a file (obj, gltf) or builtin, not both")),
        (None, None) => return Err(ctx.error_at(at, "a [[mesh]] needs obj = \"file.obj\", gltf = \"file.glb\" or builtin = \"…\"")),
    };
    let scale = match e.scale {
        Some(Scale::Uniform(s)) => Vec3::splat(s),
        Some(Scale::PerAxis(s)) => Vec3::from(s),
        None => Vec3::ONE,
    };
    let rotation = e.rotate_deg.map_or(Quat::IDENTITY, |r| {
        Quat::from_euler(EulerRot::ZYX, r[2].to_radians(), r[1].to_radians(), r[0].to_radians())
    });
    let translate = Vec3::from(e.translate.unwrap_or([0.0; 3]));
    if !(scale.is_finite() && scale.abs().min_element() > 0.0 && rotation.is_finite() && translate.is_finite()) {
        return Err(ctx.error_at(at, "the mesh's transform must be finite, with a non-zero scale"));
    }
    let normal_matrix = Mat3::from_quat(rotation) * Mat3::from_diagonal(scale.recip());
    for p in &mut mesh.positions {
        *p = rotation * (*p * scale) + translate;
    }
    for n in &mut mesh.normals {
        *n = (normal_matrix * *n).normalize_or_zero();
    }
    if mesh.positions.iter().any(|p| !p.is_finite()) {
        return Err(ctx.error_at(at, "the mesh's parameters and transform put a vertex at a non-finite position"));
    }
    if let Some(d) = e.diffuse {
        if !d.iter().all(|c| c.is_finite() && *c >= 0.0) {
            return Err(ctx.error_at(at, "diffuse must be three finite, non-negative numbers"));
        }
        mesh = mesh.paint(Vec3::from(d));
    }
    Ok(mesh)
}
