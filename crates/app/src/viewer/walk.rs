//! Walking and flying: the viewer's camera as a pure state machine (keys held and seconds in,
//! a pose out), as Stellarium's Scenery3d walks: the eye stays `eye_height` above the ground
//! mesh (the heightmap) while walking; fly mode leaves the ground.
//!
//! Frames: world (x east, y north, z up, metres); angles in degrees (azimuth from north through
//! east, altitude above the horizon, FOV across the window width).

use super::collide;
use super::motion::{Motion, Steps};
use glam::DVec3;
use render::camera::Camera;

/// Walking speed without modifiers, metres per second.
pub const WALK_SPEED: f64 = 1.4;
/// Eye-height change (PgUp/PgDn) and fly climb rate without modifiers, metres per second.
pub const CLIMB_SPEED: f64 = 1.0;
/// The lowest eye height above the ground, metres.
pub const MIN_EYE_HEIGHT: f64 = 0.05;
/// The field of view's range, degrees.
pub const FOV_RANGE: (f64, f64) = (1.0, 150.0);
/// Turning by the keys (Stellarium's layout): fields of view per second held, so the view turns
/// as fast across the screen whatever the zoom (30°/s at a 60° FOV).
pub const TURN_FOVS_PER_S: f64 = 0.5;
/// Zooming by the keys: the field of view halves (or doubles) per second held.
pub const ZOOM_FACTOR_PER_S: f64 = 2.0;

/// The motion keys held down (the tests' way of holding keys for a time).
#[cfg(test)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Held {
    /// W or ↑.
    pub forward: bool,
    /// S or ↓.
    pub back: bool,
    /// A or ←: step left.
    pub left: bool,
    /// D or →: step right.
    pub right: bool,
    /// Page Up: raise the eye (walking) or climb (flying).
    pub up: bool,
    /// Page Down: lower the eye or descend.
    pub down: bool,
    /// Shift: ×10.
    pub shift: bool,
    /// Alt: ×5 (Shift and Alt together: ×50).
    pub alt: bool,
}

#[cfg(test)]
impl Held {
    /// These keys held for `dt_s` seconds.
    pub fn for_seconds(&self, dt_s: f64) -> Steps {
        let s = |on: bool| if on { dt_s } else { 0.0 };
        Steps::default()
            .with(Motion::Forward, s(self.forward))
            .with(Motion::Back, s(self.back))
            .with(Motion::Left, s(self.left))
            .with(Motion::Right, s(self.right))
            .with(Motion::Up, s(self.up))
            .with(Motion::Down, s(self.down))
    }
}

/// Stellarium's speed modifiers: Shift ×10, Alt ×5, both ×50.
pub fn speed_factor(shift: bool, alt: bool) -> f64 {
    match (shift, alt) {
        (true, true) => 50.0,
        (true, false) => 10.0,
        (false, true) => 5.0,
        (false, false) => 1.0,
    }
}

/// The walker: where the eye is and where it looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walker {
    /// The eye, world frame, metres.
    pub eye: DVec3,
    /// Eye height above the ground while walking, metres.
    pub eye_height: f64,
    /// View azimuth, degrees, [0, 360).
    pub azimuth_deg: f64,
    /// View altitude, degrees, −89.9 … 89.9.
    pub altitude_deg: f64,
    /// Field of view across the window width, degrees.
    pub fov_deg: f64,
    /// Flying: the eye leaves the ground and W/S move along the view direction.
    pub fly: bool,
}

impl Walker {
    /// A walker standing at `feet` (world, metres; only x and y are used: the feet go onto
    /// `ground(x, y)`, the ground height in metres) with the eye `eye_height` above them,
    /// looking at `az_alt_fov` (degrees).
    pub fn new(feet: DVec3, eye_height: f64, az_alt_fov: [f64; 3], ground: impl Fn(f64, f64) -> f64) -> Walker {
        let mut w = Walker {
            eye: feet,
            eye_height: eye_height.max(MIN_EYE_HEIGHT),
            azimuth_deg: az_alt_fov[0].rem_euclid(360.0),
            altitude_deg: az_alt_fov[1].clamp(-89.9, 89.9),
            fov_deg: az_alt_fov[2].clamp(FOV_RANGE.0, FOV_RANGE.1),
            fly: false,
        };
        w.settle(&ground);
        w
    }

    /// Puts the eye `eye_height` above the ground (walking only).
    fn settle(&mut self, ground: &impl Fn(f64, f64) -> f64) {
        if !self.fly {
            self.eye.z = ground(self.eye.x, self.eye.y) + self.eye_height;
        }
    }

    /// The eye's height above the ground under it, metres (the eye height while walking).
    pub fn height_above_ground(&self, ground: impl Fn(f64, f64) -> f64) -> f64 {
        self.eye.z - ground(self.eye.x, self.eye.y)
    }

    /// [`Walker::step_colliding`] without walls (the tests' walker).
    #[cfg(test)]
    pub fn step(&mut self, held: &Held, dt_s: f64, ground: impl Fn(f64, f64) -> f64) {
        self.step_colliding(held, dt_s, ground, None);
    }

    /// Advances by `dt_s` seconds with the keys `held` ([`Walker::step_by`]).
    #[cfg(test)]
    pub fn step_colliding(
        &mut self,
        held: &Held,
        dt_s: f64,
        ground: impl Fn(f64, f64) -> f64,
        walls: Option<&dyn collide::Walls>,
    ) {
        let dt = if dt_s.is_finite() { dt_s.max(0.0) } else { 0.0 };
        self.step_by(&held.for_seconds(dt), speed_factor(held.shift, held.alt), ground, walls);
    }

    /// Moves by the seconds each motion key was held (`steps`) at `speed` times the walking
    /// speed (Shift, Alt): the motion is speed × time held, so it does not depend on the frame
    /// rate. Turning and zooming come first by half, then the walk, then the other half (the
    /// walk follows the view turning under it). `walls`, when given, stop the eye before them
    /// and let it slide along them ([`collide::allowed_motion`]): walking, the horizontal motion
    /// is checked at eye and knee height; flying, the whole motion, climbing included.
    pub fn step_by(
        &mut self,
        steps: &Steps,
        speed: f64,
        ground: impl Fn(f64, f64) -> f64,
        walls: Option<&dyn collide::Walls>,
    ) {
        let t = |m: Motion| {
            let s = steps.get(m);
            if s.is_finite() {
                s.max(0.0)
            } else {
                0.0
            }
        };
        let k = if speed.is_finite() { speed.max(0.0) } else { 1.0 };
        let turn = (t(Motion::TurnRight) - t(Motion::TurnLeft), t(Motion::TurnUp) - t(Motion::TurnDown));
        let zoom = t(Motion::ZoomOut) - t(Motion::ZoomIn);
        self.turn_and_zoom(turn.0 / 2.0, turn.1 / 2.0, zoom / 2.0);
        let (fwd, side, climb) =
            (t(Motion::Forward) - t(Motion::Back), t(Motion::Right) - t(Motion::Left), t(Motion::Up) - t(Motion::Down));
        let a = self.azimuth_deg.to_radians();
        let flat = DVec3::new(a.sin(), a.cos(), 0.0);
        let right = DVec3::new(a.cos(), -a.sin(), 0.0);
        let ahead = if self.fly { self.direction() } else { flat };
        // Both axes held together go diagonally, no faster than along one.
        let mut d = ahead * fwd + right * side;
        let longest = fwd.abs().max(side.abs());
        if d.length() > longest {
            d = d.normalize_or_zero() * longest;
        }
        let mut motion = d * WALK_SPEED * k;
        if self.fly {
            motion.z += climb * CLIMB_SPEED * k;
        }
        if let Some(w) = walls {
            let knee = (!self.fly).then(|| (self.eye_height - collide::KNEE_HEIGHT).max(0.0));
            motion = collide::allowed_motion(w, self.eye, motion, knee);
        }
        self.eye += motion;
        if !self.fly {
            self.eye_height = (self.eye_height + climb * CLIMB_SPEED * k).max(MIN_EYE_HEIGHT);
        }
        self.settle(&ground);
        self.turn_and_zoom(turn.0 / 2.0, turn.1 / 2.0, zoom / 2.0);
    }

    /// Turns right by `right_s`, tilts up by `up_s` seconds of [`TURN_FOVS_PER_S`] and widens
    /// the view by `out_s` seconds of [`ZOOM_FACTOR_PER_S`] (negative: the other way).
    fn turn_and_zoom(&mut self, right_s: f64, up_s: f64, out_s: f64) {
        let rate = TURN_FOVS_PER_S * self.fov_deg;
        self.azimuth_deg = (self.azimuth_deg + right_s * rate).rem_euclid(360.0);
        self.altitude_deg = (self.altitude_deg + up_s * rate).clamp(-89.9, 89.9);
        self.fov_deg = (self.fov_deg * ZOOM_FACTOR_PER_S.powf(out_s)).clamp(FOV_RANGE.0, FOV_RANGE.1);
    }

    /// Switches fly mode; landing puts the eye back `eye_height` above the ground.
    pub fn set_fly(&mut self, fly: bool, ground: impl Fn(f64, f64) -> f64) {
        self.fly = fly;
        self.settle(&ground);
    }

    /// Mouse look by dragging the scene: a drag of (`dx`, `dy`) pixels (x right, y down) in a
    /// window `width_px` wide turns the view so that the scene follows the pointer.
    pub fn drag(&mut self, dx: f64, dy: f64, width_px: f64) {
        let k = self.fov_deg / width_px.max(1.0);
        self.azimuth_deg = (self.azimuth_deg - dx * k).rem_euclid(360.0);
        self.altitude_deg = (self.altitude_deg + dy * k).clamp(-89.9, 89.9);
    }

    /// The mouse wheel: `lines` notches up narrow the field of view by 10 % each.
    pub fn zoom(&mut self, lines: f64) {
        if lines.is_finite() {
            self.fov_deg = (self.fov_deg * 1.1f64.powf(-lines)).clamp(FOV_RANGE.0, FOV_RANGE.1);
        }
    }

    /// The unit view direction, world frame.
    pub fn direction(&self) -> DVec3 {
        let (a, h) = (self.azimuth_deg.to_radians(), self.altitude_deg.to_radians());
        DVec3::new(h.cos() * a.sin(), h.cos() * a.cos(), h.sin())
    }

    /// The renderer's camera with the scene's near and far planes (metres).
    pub fn camera(&self, near: f64, far: f64) -> Camera {
        Camera {
            eye: self.eye,
            azimuth_deg: self.azimuth_deg,
            altitude_deg: self.altitude_deg,
            fov_deg: self.fov_deg,
            near,
            far,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A slope rising 0.1 m per metre east.
    fn slope(x: f64, _y: f64) -> f64 {
        0.1 * x
    }

    fn walker() -> Walker {
        Walker::new(DVec3::ZERO, 1.65, [90.0, 0.0, 60.0], slope)
    }

    fn near(a: f64, b: f64, eps: f64) -> bool {
        (a - b).abs() < eps
    }

    #[test]
    fn starts_on_the_ground_at_the_start_view() {
        let w = Walker::new(DVec3::new(10.0, 5.0, 99.0), 1.65, [450.0, 100.0, 400.0], slope);
        assert!(near(w.eye.z, 1.0 + 1.65, 1e-12), "feet on the heightmap: {}", w.eye.z);
        assert!(near(w.azimuth_deg, 90.0, 1e-12) && w.altitude_deg <= 89.9 && w.fov_deg == FOV_RANGE.1);
    }

    #[test]
    fn walks_forward_up_the_slope_at_walking_speed() {
        let mut w = walker();
        w.step(&Held { forward: true, ..Held::default() }, 0.2, slope);
        // Facing east: 1.4 m/s × 0.2 s = 0.28 m east; the eye follows the ground up.
        assert!(near(w.eye.x, 0.28, 1e-12) && near(w.eye.y, 0.0, 1e-12));
        assert!(near(w.eye.z, 0.028 + 1.65, 1e-12));
        assert!(near(w.height_above_ground(slope), 1.65, 1e-12));
    }

    #[test]
    fn strafes_and_backs_off_in_the_view_frame() {
        let mut w = Walker::new(DVec3::ZERO, 1.65, [0.0, 30.0, 60.0], |_, _| 0.0);
        w.step(&Held { right: true, ..Held::default() }, 0.1, |_, _| 0.0);
        assert!(near(w.eye.x, 0.14, 1e-12) && near(w.eye.y, 0.0, 1e-12), "facing north, right is east");
        w.step(&Held { back: true, ..Held::default() }, 0.1, |_, _| 0.0);
        assert!(near(w.eye.y, -0.14, 1e-12), "walking ignores the view altitude");
        // Diagonal is not faster than straight.
        let mut d = Walker::new(DVec3::ZERO, 1.65, [0.0, 0.0, 60.0], |_, _| 0.0);
        d.step(&Held { forward: true, right: true, ..Held::default() }, 0.25, |_, _| 0.0);
        assert!(near(d.eye.truncate().length(), WALK_SPEED * 0.25, 1e-12));
    }

    #[test]
    fn speed_modifiers_as_in_stellarium() {
        for (shift, alt, k) in [(false, false, 1.0), (true, false, 10.0), (false, true, 5.0), (true, true, 50.0)] {
            let mut w = Walker::new(DVec3::ZERO, 1.65, [0.0, 0.0, 60.0], |_, _| 0.0);
            w.step(&Held { forward: true, shift, alt, ..Held::default() }, 0.1, |_, _| 0.0);
            assert!(near(w.eye.y, WALK_SPEED * k * 0.1, 1e-9), "shift {shift} alt {alt}: {}", w.eye.y);
        }
    }

    #[test]
    fn frame_rate_independent() {
        let held = Held { forward: true, left: true, shift: true, ..Held::default() };
        let (mut fast, mut slow) = (walker(), walker());
        for _ in 0..100 {
            fast.step(&held, 0.002, slope);
        }
        for _ in 0..2 {
            slow.step(&held, 0.1, slope);
        }
        assert!((fast.eye - slow.eye).length() < 1e-9, "{:?} vs {:?}", fast.eye, slow.eye);
        // A slow frame walks the whole time the key was held (the stall cap is the key
        // clock's, motion::MAX_FRAME_S).
        let mut w = walker();
        w.step(&Held { forward: true, ..Held::default() }, 10.0, slope);
        assert!(near(w.eye.x, WALK_SPEED * 10.0, 1e-12));
        w.step(&Held { forward: true, ..Held::default() }, f64::NAN, slope);
        assert!(w.eye.is_finite());
    }

    #[test]
    fn page_up_and_down_change_the_eye_height() {
        let mut w = walker();
        w.step(&Held { up: true, ..Held::default() }, 0.25, slope);
        assert!(near(w.eye_height, 1.9, 1e-12) && near(w.eye.z, 1.9, 1e-12));
        w.step(&Held { down: true, shift: true, ..Held::default() }, 0.25, slope);
        assert!(near(w.eye_height, MIN_EYE_HEIGHT, 1e-12), "never below the ground: {}", w.eye_height);
    }

    #[test]
    fn flying_leaves_the_ground_and_landing_returns() {
        let mut w = Walker::new(DVec3::ZERO, 1.65, [0.0, 30.0, 60.0], slope);
        w.set_fly(true, slope);
        w.step(&Held { forward: true, ..Held::default() }, 0.25, slope);
        // Along the view direction: up by sin 30° of the distance.
        assert!(near(w.eye.z, 1.65 + 0.35 * 0.5, 1e-12), "{}", w.eye.z);
        w.step(&Held { up: true, alt: true, ..Held::default() }, 0.2, slope);
        assert!(near(w.eye.z, 1.65 + 0.175 + 1.0, 1e-12));
        assert!(near(w.eye_height, 1.65, 1e-12), "the walking eye height is kept");
        w.set_fly(false, slope);
        assert!(near(w.eye.z, 1.65, 1e-12));
    }

    #[test]
    fn drag_turns_with_the_scene_and_wheel_zooms() {
        let mut w = Walker::new(DVec3::ZERO, 1.65, [10.0, 0.0, 60.0], |_, _| 0.0);
        // Dragging the scene 100 px right in a 600 px window at 60°: the view turns 10° left.
        w.drag(100.0, 0.0, 600.0);
        assert!(near(w.azimuth_deg, 0.0, 1e-12));
        w.drag(100.0, -50.0, 600.0);
        assert!(near(w.azimuth_deg, 350.0, 1e-12) && near(w.altitude_deg, -5.0, 1e-12));
        w.drag(0.0, 1e6, 600.0);
        assert!(near(w.altitude_deg, 89.9, 1e-12));
        w.zoom(1.0);
        assert!(near(w.fov_deg, 60.0 / 1.1, 1e-9));
        w.zoom(-1000.0);
        assert!(near(w.fov_deg, FOV_RANGE.1, 1e-12));
        let c = w.camera(0.3, 3000.0);
        assert!(c.eye == w.eye && c.fov_deg == w.fov_deg && c.near == 0.3 && c.far == 3000.0);
    }

    #[test]
    fn keys_turn_tilt_and_zoom_by_the_time_held() {
        let mut w = Walker::new(DVec3::ZERO, 1.65, [0.0, 0.0, 60.0], |_, _| 0.0);
        let steps = Steps::default().with(Motion::TurnRight, 1.0).with(Motion::TurnUp, 0.5);
        w.step_by(&steps, 1.0, |_, _| 0.0, None);
        assert!(near(w.azimuth_deg, 30.0, 1e-9) && near(w.altitude_deg, 15.0, 1e-9), "{w:?}");
        assert!(w.eye == DVec3::new(0.0, 0.0, 1.65), "turning does not walk");
        w.step_by(&Steps::default().with(Motion::TurnLeft, 2.0), 1.0, |_, _| 0.0, None);
        assert!(near(w.azimuth_deg, 330.0, 1e-9));
        w.step_by(&Steps::default().with(Motion::ZoomIn, 1.0), 1.0, |_, _| 0.0, None);
        assert!(near(w.fov_deg, 30.0, 1e-9));
        w.step_by(&Steps::default().with(Motion::ZoomOut, 100.0), 1.0, |_, _| 0.0, None);
        assert!(near(w.fov_deg, FOV_RANGE.1, 1e-9));
    }

    #[test]
    fn walks_by_the_time_each_key_was_held() {
        // Forward 0.5 s of a frame: 0.7 m whatever the frame's length.
        let mut w = Walker::new(DVec3::ZERO, 1.65, [0.0, 0.0, 60.0], |_, _| 0.0);
        w.step_by(&Steps::default().with(Motion::Forward, 0.5), 1.0, |_, _| 0.0, None);
        assert!(near(w.eye.y, 0.5 * WALK_SPEED, 1e-12) && near(w.eye.x, 0.0, 1e-12));
        // Forward and back cancel; Shift's ×10.
        w.step_by(&Steps::default().with(Motion::Forward, 1.0).with(Motion::Back, 1.0), 10.0, |_, _| 0.0, None);
        assert!(near(w.eye.y, 0.5 * WALK_SPEED, 1e-12));
        w.step_by(&Steps::default().with(Motion::Right, 0.1), 10.0, |_, _| 0.0, None);
        assert!(near(w.eye.x, WALK_SPEED, 1e-12));
        // Walking while turning follows the view: a half turn while walking ends up beside
        // the start line, not on it.
        let mut t = Walker::new(DVec3::ZERO, 1.65, [0.0, 0.0, 60.0], |_, _| 0.0);
        t.step_by(&Steps::default().with(Motion::Forward, 1.0).with(Motion::TurnRight, 1.0), 1.0, |_, _| 0.0, None);
        assert!(t.eye.x > 0.1 && near(t.azimuth_deg, 30.0, 1e-9), "{t:?}");
        let nan = Steps::default().with(Motion::Forward, f64::NAN).with(Motion::TurnUp, f64::INFINITY);
        t.step_by(&nan, f64::NAN, |_, _| 0.0, None);
        assert!(t.eye.is_finite() && t.altitude_deg.is_finite());
    }
}
