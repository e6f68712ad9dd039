//! The camera paths the temporal experiment walks: the scene's own camera held still, turned
//! about its target (orbit) or moved towards it (dolly).

use crate::error::{Error, Result};
use crate::scene::Camera;
use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

/// How the camera moves from one frame to the next.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CameraPath {
    /// The scene's camera, every frame.
    Static,
    /// The eye turns about the vertical through the target, [`ORBIT_DEG_PER_FRAME`] a frame.
    Orbit,
    /// The eye moves towards the target, [`DOLLY_PER_FRAME`] of the starting distance a frame.
    Dolly,
}

/// The orbit's turn a frame, degrees: 64 frames turn the view by 32°.
pub const ORBIT_DEG_PER_FRAME: f32 = 0.5;
/// The dolly's step a frame, as a fraction of the eye's starting distance to the target: 64
/// frames take the eye a third of the way in.
pub const DOLLY_PER_FRAME: f32 = 1.0 / 192.0;

impl CameraPath {
    pub const ALL: [CameraPath; 3] = [CameraPath::Static, CameraPath::Orbit, CameraPath::Dolly];

    pub fn name(self) -> &'static str {
        match self {
            CameraPath::Static => "static",
            CameraPath::Orbit => "orbit",
            CameraPath::Dolly => "dolly",
        }
    }

    pub fn moves(self) -> bool {
        self != CameraPath::Static
    }

    /// The camera of frame `frame` (0: `start`), near and far fitted to `bounds`.
    pub fn camera(self, start: &Camera, frame: u32, bounds: (Vec3, Vec3)) -> Camera {
        let (eye, target) = (Vec3::from(start.eye), Vec3::from(start.target));
        let eye = match self {
            CameraPath::Static => return *start,
            CameraPath::Orbit => target + Quat::from_rotation_y((ORBIT_DEG_PER_FRAME * frame as f32).to_radians()) * (eye - target),
            CameraPath::Dolly => eye + (target - eye) * (DOLLY_PER_FRAME * frame as f32),
        };
        let mut camera = Camera { eye: eye.into(), ..*start };
        camera.fit_clip_planes(bounds);
        camera
    }
}

impl std::fmt::Display for CameraPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for CameraPath {
    type Err = Error;
    fn from_str(s: &str) -> Result<CameraPath> {
        CameraPath::ALL.into_iter().find(|p| p.name() == s).ok_or_else(|| {
            Error::InvalidParameter(format!("unknown camera path {s:?}; expected one of: static, orbit, dolly"))
        })
    }
}
