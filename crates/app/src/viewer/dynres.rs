//! Dynamic resolution: while the view moves (keys held, a drag) and frames are slow, the 3D
//! view is drawn at a fraction of the window's resolution with lighter shadows and scaled up;
//! once still for [`SETTLE_S`] it is drawn once more at full quality. The fraction follows the
//! frame time of the moving frames toward [`TARGET_FRAME_S`]. On a software adapter (llvmpipe,
//! lavapipe: `DeviceType::Cpu`) moving frames start reduced; on a GPU they start at full
//! resolution and are reduced only if they are slower than the target.
//!
//! A pure state machine: the caller passes its clock in seconds.

/// The frame time the moving frames aim at, seconds (12.5 frames per second, a margin above
/// the 10 a walk needs to look continuous).
pub const TARGET_FRAME_S: f64 = 0.08;
/// Seconds without motion before the full-quality frame is drawn (a tap of a key, or keys
/// pressed one after another, do not each wait for a full-quality frame).
pub const SETTLE_S: f64 = 0.15;
/// The smallest fraction of the window's width and height drawn.
pub const MIN_SCALE: f64 = 0.2;
/// The fraction a software adapter starts moving at.
pub const CPU_START_SCALE: f64 = 0.25;
/// Fractions are multiples of this (each new size is a new target texture).
const STEP: f64 = 1.0 / 40.0;

/// How one frame is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quality {
    /// Fraction of the window's width and height the 3D view is drawn at (1: full).
    pub scale: f64,
    /// Lighter shadows, no parallax mapping (the moving frames of a reduced view).
    pub light: bool,
}

impl Quality {
    /// Full resolution and the settings as they are.
    pub const FULL: Quality = Quality { scale: 1.0, light: false };

    /// Whether this is the full quality.
    pub fn is_full(&self) -> bool {
        *self == Quality::FULL
    }

    /// The size drawn for a `w`×`h` window, pixels (at least 1×1).
    pub fn size(&self, (w, h): (u32, u32)) -> (u32, u32) {
        let s = |n: u32| ((n as f64 * self.scale).round() as u32).clamp(1, n.max(1));
        (s(w), s(h))
    }
}

/// The state: the fraction moving frames are drawn at and since when the view is still.
#[derive(Debug, Clone)]
pub struct DynRes {
    /// Follow the frame time (off: always full quality).
    pub enabled: bool,
    /// Fraction of the moving frames.
    moving_scale: f64,
    /// Since when the view is still (the last moving frame, caller's seconds); `None` while
    /// it moves.
    still_since: Option<f64>,
    /// When the last moving frame was drawn.
    moving_at: Option<f64>,
    /// The last frame's quality.
    last: Quality,
}

impl DynRes {
    /// The state for an adapter (`cpu`: a software rasterizer).
    pub fn new(cpu: bool) -> DynRes {
        DynRes {
            enabled: true,
            moving_scale: if cpu { CPU_START_SCALE } else { 1.0 },
            still_since: Some(f64::NEG_INFINITY),
            moving_at: None,
            last: Quality::FULL,
        }
    }

    /// The quality of a frame drawn at `now_s` with the view moving or not.
    pub fn quality(&mut self, now_s: f64, moving: bool) -> Quality {
        let q = if !self.enabled {
            Quality::FULL
        } else if moving {
            self.still_since = None;
            self.moving_at = Some(now_s);
            self.moving()
        } else {
            let since = *self.still_since.get_or_insert(self.moving_at.unwrap_or(now_s));
            // (A nanosecond's margin: the settle time measured in floating point.)
            if now_s - since >= SETTLE_S - 1e-9 || self.last.is_full() {
                Quality::FULL
            } else {
                self.last
            }
        };
        self.last = q;
        q
    }

    /// The quality of a moving frame.
    fn moving(&self) -> Quality {
        if self.moving_scale >= 1.0 {
            Quality::FULL
        } else {
            Quality { scale: self.moving_scale, light: true }
        }
    }

    /// Seconds from `now_s` until the full-quality frame is due, when a reduced one is shown
    /// and the view is still (the event loop wakes up then).
    pub fn refine_in(&self, now_s: f64) -> Option<f64> {
        if self.last.is_full() {
            return None;
        }
        let since = self.still_since.or(self.moving_at)?;
        Some((since + SETTLE_S - now_s).max(0.0))
    }

    /// The fraction of the moving frames now.
    #[cfg(test)]
    pub fn moving_scale(&self) -> f64 {
        self.moving_scale
    }

    /// Takes in how long a moving frame drawn at `q` took (from the previous frame's start to
    /// this one's, seconds): slower than [`TARGET_FRAME_S`] lowers the fraction, much faster
    /// raises it, by the square root of the ratio (the cost follows the pixels) and at most
    /// ×0.6 or ×1.25 a frame.
    pub fn record_moving_frame(&mut self, q: Quality, frame_s: f64) {
        if !frame_s.is_finite() || frame_s <= 0.0 {
            return;
        }
        let s = q.scale;
        let next = if frame_s > TARGET_FRAME_S * 1.1 {
            s * (TARGET_FRAME_S / frame_s).sqrt().max(0.6)
        } else if frame_s < TARGET_FRAME_S * 0.6 {
            s * (TARGET_FRAME_S / frame_s).sqrt().min(1.25)
        } else {
            s
        };
        let next = (next / STEP).round() * STEP;
        self.moving_scale = if next >= 1.0 - STEP / 2.0 { 1.0 } else { next.clamp(MIN_SCALE, 1.0) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moving_is_reduced_on_a_cpu_and_still_refines_after_the_settle_time() {
        let mut d = DynRes::new(true);
        assert!(d.quality(0.0, false).is_full(), "the first frame: full quality");
        let q = d.quality(1.0, true);
        assert!(q.scale == CPU_START_SCALE && q.light, "moving on a software adapter: reduced, {q:?}");
        assert_eq!(q.size((1280, 720)), (320, 180));
        assert_eq!(d.quality(1.1, true), q);
        // The last moving frame at 1.1: the full-quality frame is due the settle time later,
        // and a still frame before it keeps the reduced view.
        assert!(d.refine_in(1.12).is_some_and(|s| (s - (SETTLE_S - 0.02)).abs() < 1e-9));
        assert_eq!(d.quality(1.1 + SETTLE_S / 2.0, false), q);
        assert!(d.refine_in(1.1 + SETTLE_S / 2.0).is_some_and(|s| (s - SETTLE_S / 2.0).abs() < 1e-9));
        assert!(d.quality(1.1 + SETTLE_S, false).is_full(), "still for the settle time: full");
        assert_eq!(d.refine_in(2.0), None, "nothing left to refine");
        assert!(d.quality(5.0, false).is_full(), "and it stays full");
        // Off: always full.
        d.enabled = false;
        assert!(d.quality(6.0, true).is_full());
    }

    #[test]
    fn the_fraction_follows_the_frame_time() {
        let mut d = DynRes::new(false);
        assert!(d.quality(0.0, true).is_full(), "a GPU moves at full resolution while it is fast");
        d.record_moving_frame(Quality::FULL, 0.016);
        assert!(d.quality(0.1, true).is_full());
        // Slow frames: the fraction falls, by at most ×0.6 a frame, to the floor.
        d.record_moving_frame(Quality::FULL, 1.0);
        let q = d.quality(0.2, true);
        assert!((q.scale - 0.6).abs() < 1e-9 && q.light, "{q:?}");
        for _ in 0..20 {
            let q = d.quality(0.3, true);
            d.record_moving_frame(q, 2.0);
        }
        assert!((d.moving_scale() - MIN_SCALE).abs() < 1e-9);
        // Near the target it stays; fast frames raise it back to full.
        let q = d.quality(0.4, true);
        d.record_moving_frame(q, TARGET_FRAME_S);
        assert!((d.moving_scale() - MIN_SCALE).abs() < 1e-9);
        for _ in 0..20 {
            let q = d.quality(0.5, true);
            d.record_moving_frame(q, 0.001);
        }
        assert_eq!(d.moving_scale(), 1.0);
        d.record_moving_frame(Quality::FULL, f64::NAN);
        assert_eq!(d.moving_scale(), 1.0);
    }
}
