//! Moving the viewer's camera: fly (WASD, Q/E down and up, drag to look) or orbit (drag
//! around a target, scroll to come closer), with a speed scaled to the scene's size. The
//! camera it gives each frame is per-frame data (`Frame::set_camera`), never a rebuild.

use crate::scene::Camera;
use glam::Vec3;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Navigation {
    Fly,
    Orbit,
}

/// The keys held down, as the directions they move in.
#[derive(Clone, Copy, Debug, Default)]
pub struct Held {
    pub forward: bool,
    pub back: bool,
    pub left: bool,
    pub right: bool,
    pub up: bool,
    pub down: bool,
    pub fast: bool,
}

impl Held {
    fn direction(&self) -> Vec3 {
        let axis = |plus: bool, minus: bool| (plus as i32 - minus as i32) as f32;
        Vec3::new(axis(self.forward, self.back), axis(self.right, self.left), axis(self.up, self.down))
    }
}

/// Radians of turn per pixel of drag.
const TURN_PER_PIXEL: f32 = 0.005;
/// The steepest the view may look up or down, short of the pole where "up" is undefined.
const MAX_PITCH: f32 = 89.0 * std::f32::consts::PI / 180.0;
/// Seconds to fly across the scene's diagonal at normal speed (Shift: four times faster).
const CROSSING_SECONDS: f32 = 8.0;

pub struct Navigator {
    pub mode: Navigation,
    eye: Vec3,
    /// Around +y, 0 looking down −z.
    yaw: f32,
    /// Up from the horizontal.
    pitch: f32,
    /// How far ahead the target lies: the orbit's radius.
    distance: f32,
    fov_y_deg: f32,
    up: [f32; 3],
    bounds: (Vec3, Vec3),
    /// Scene units per second.
    speed: f32,
    pub held: Held,
    /// The camera jumped to, until the first move: given back as it was, since rebuilding it
    /// from the angles above rounds its eye and target.
    exact: Option<Camera>,
}

impl Navigator {
    pub fn new(camera: &Camera, bounds: (Vec3, Vec3)) -> Navigator {
        let diagonal = (bounds.1 - bounds.0).length();
        let diagonal = if diagonal.is_finite() && diagonal > 0.0 { diagonal } else { 1.0 };
        let mut navigator = Navigator {
            mode: Navigation::Fly,
            eye: Vec3::ZERO,
            yaw: 0.0,
            pitch: 0.0,
            distance: 1.0,
            fov_y_deg: camera.fov_y_deg,
            up: camera.up,
            bounds,
            speed: diagonal / CROSSING_SECONDS,
            held: Held::default(),
            exact: None,
        };
        navigator.jump_to(camera);
        navigator
    }

    /// Takes `camera`'s eye, direction and field of view (a scene file's camera chosen).
    pub fn jump_to(&mut self, camera: &Camera) {
        let eye = Vec3::from(camera.eye);
        let to_target = Vec3::from(camera.target) - eye;
        let forward = to_target.normalize_or(Vec3::NEG_Z);
        self.eye = eye;
        self.distance = to_target.length().max(1e-3);
        self.pitch = forward.y.clamp(-1.0, 1.0).asin().clamp(-MAX_PITCH, MAX_PITCH);
        self.yaw = forward.x.atan2(-forward.z);
        self.fov_y_deg = camera.fov_y_deg;
        self.up = camera.up;
        self.exact = Some(*camera);
    }

    fn forward(&self) -> Vec3 {
        Vec3::new(self.pitch.cos() * self.yaw.sin(), self.pitch.sin(), -self.pitch.cos() * self.yaw.cos())
    }

    fn right(&self) -> Vec3 {
        Vec3::new(self.yaw.cos(), 0.0, self.yaw.sin())
    }

    fn target(&self) -> Vec3 {
        self.eye + self.forward() * self.distance
    }

    /// The camera now, its near and far planes fitted to the scene's bounds.
    pub fn camera(&self) -> Camera {
        if let Some(camera) = self.exact {
            return camera;
        }
        let mut camera = Camera::looking(self.eye, self.target(), self.fov_y_deg, self.bounds);
        camera.up = self.up;
        camera
    }

    /// Moves by `forward`, `right` and `up` scene units, along the view (fly) or panning the
    /// eye and the target together (orbit).
    pub fn walk(&mut self, [forward, right, up]: [f32; 3]) {
        self.exact = None;
        self.eye += self.forward() * forward + self.right() * right + Vec3::Y * up;
    }

    /// Turns by `yaw` and `pitch` radians: the view about the eye (fly), or the eye about the
    /// target (orbit).
    pub fn look(&mut self, yaw: f32, pitch: f32) {
        self.exact = None;
        let target = self.target();
        self.yaw += yaw;
        self.pitch = (self.pitch + pitch).clamp(-MAX_PITCH, MAX_PITCH);
        if self.mode == Navigation::Orbit {
            self.eye = target - self.forward() * self.distance;
        }
    }

    /// A drag of (dx, dy) pixels.
    pub fn drag(&mut self, dx: f32, dy: f32) {
        match self.mode {
            Navigation::Fly => self.look(dx * TURN_PER_PIXEL, -dy * TURN_PER_PIXEL),
            // Dragging right swings the eye left around the target: the scene turns with the mouse.
            Navigation::Orbit => self.look(-dx * TURN_PER_PIXEL, dy * TURN_PER_PIXEL),
        }
    }

    /// A scroll of `lines`: closer to the target (orbit), or faster (fly).
    pub fn scroll(&mut self, lines: f32) {
        let factor = 0.9f32.powf(lines);
        match self.mode {
            Navigation::Orbit => {
                self.exact = None;
                let target = self.target();
                self.distance = (self.distance * factor).max(1e-3);
                self.eye = target - self.forward() * self.distance;
            }
            Navigation::Fly => self.speed /= factor,
        }
    }

    /// Advances by `seconds` with the keys held; whether the camera moved.
    pub fn update(&mut self, seconds: f32) -> bool {
        let direction = self.held.direction();
        if direction == Vec3::ZERO || seconds <= 0.0 {
            return false;
        }
        let step = self.speed * seconds * if self.held.fast { 4.0 } else { 1.0 };
        self.walk((direction * step).into());
        true
    }
}

/// The camera as a scene file's `[[camera]]` entry and as `sepao render` flags, so a view found
/// by hand renders offline (the flags keep render's +y up; the entry gives the camera's own).
pub fn describe(camera: &Camera) -> String {
    let v = |p: [f32; 3]| format!("[{}, {}, {}]", p[0], p[1], p[2]);
    let flag = |p: [f32; 3]| format!("{},{},{}", p[0], p[1], p[2]);
    format!(
        "[[camera]]\neye = {}\ntarget = {}\nup = {}\nfov_y_deg = {}\n\n--eye {} --target {} --fov {}\n",
        v(camera.eye),
        v(camera.target),
        v(camera.up),
        camera.fov_y_deg,
        flag(camera.eye),
        flag(camera.target),
        camera.fov_y_deg
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bounds() -> (Vec3, Vec3) {
        (Vec3::splat(-2.0), Vec3::splat(2.0))
    }

    #[test]
    fn a_navigator_gives_back_the_camera_it_started_from_exactly_and_from_its_angles_closely() {
        let camera = Camera::looking(Vec3::new(3.0, 2.0, 5.0), Vec3::new(0.0, 0.5, 0.0), 50.0, bounds());
        let mut n = Navigator::new(&camera, bounds());
        let exact = n.camera();
        assert_eq!((exact.eye, exact.target, exact.near, exact.far), (camera.eye, camera.target, camera.near, camera.far));
        // No turn at all: the camera rebuilt from the yaw, pitch and distance of an off-axis view.
        n.look(0.0, 0.0);
        let back = n.camera();
        for (a, b) in camera.eye.iter().zip(back.eye).chain(camera.target.iter().zip(back.target)) {
            assert!((a - b).abs() < 1e-5, "{camera:?} vs {back:?}");
        }
        assert_eq!(back.fov_y_deg, camera.fov_y_deg);
        assert!((back.near - camera.near).abs() < 1e-5 && (back.far - camera.far).abs() < 1e-4, "{camera:?} vs {back:?}");
    }

    #[test]
    fn walking_forward_moves_along_the_view_and_orbiting_keeps_the_distance() {
        let camera = Camera::looking(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, 45.0, bounds());
        let mut n = Navigator::new(&camera, bounds());
        n.walk([1.0, 0.0, 0.0]);
        assert!((Vec3::from(n.camera().eye) - Vec3::new(0.0, 0.0, 4.0)).length() < 1e-5);
        n.walk([0.0, 1.0, 0.0]);
        assert!((Vec3::from(n.camera().eye) - Vec3::new(1.0, 0.0, 4.0)).length() < 1e-5, "right is +x looking down −z");
        let mut o = Navigator::new(&camera, bounds());
        o.mode = Navigation::Orbit;
        o.look(std::f32::consts::FRAC_PI_2, 0.0);
        let c = o.camera();
        assert!((Vec3::from(c.target) - Vec3::ZERO).length() < 1e-4, "{c:?}");
        assert!((Vec3::from(c.eye).length() - 5.0).abs() < 1e-4, "{c:?}");
        assert!((Vec3::from(c.eye) - Vec3::new(-5.0, 0.0, 0.0)).length() < 1e-4, "a quarter turn right: {c:?}");
    }

    #[test]
    fn the_description_is_a_camera_entry_and_flags() {
        let camera = Camera::looking(Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.0, 0.5, 0.0), 45.0, bounds());
        let text = describe(&camera);
        assert!(text.contains("[[camera]]\neye = [1, 2, 3]\ntarget = [0, 0.5, 0]\nup = [0, 1, 0]\nfov_y_deg = 45"), "{text}");
        assert!(text.contains("--eye 1,2,3 --target 0,0.5,0 --fov 45"), "{text}");
    }
}
