//! `--bench-walk SECONDS`: a scripted walk through the viewer's own input path. It presses W
//! (then S, alternately, so the walk stays in the scene) for [`WALK_S`], releases it, waits for
//! the first full-quality frame after the stop, rests [`REST_S`] and goes again until the time
//! is up; then it reports the frames per second while walking, the median frame time and the
//! time from the release to the full-quality frame on screen.
//!
//! The key events go through [`KeyClock`] stamped at their scheduled instants, as the event
//! loop stamps real ones, so the walk measured is the walk a person gets.

use super::dynres::Quality;
use super::motion::{after, KeyClock, Motion};
use std::time::Instant;
use winit::keyboard::KeyCode;

/// Seconds each walk holds its key.
pub const WALK_S: f64 = 3.0;
/// Seconds between the full-quality frame and the next walk (and before the first).
pub const REST_S: f64 = 0.5;
/// Seconds after the stop at which a missing full-quality frame counts as never (the walk goes
/// on).
pub const MAX_SETTLE_S: f64 = 10.0;

#[derive(Debug, Clone, Copy)]
enum Phase {
    /// Not started (before the first frame is on screen).
    Start,
    /// Waiting to press at `until`.
    Rest { until: Instant },
    /// The key is down until `until`.
    Walk { key: KeyCode, until: Instant },
    /// Released at `stopped`; waiting for the full-quality frame.
    Settle { stopped: Instant },
}

/// The script and what it measured.
#[derive(Debug, Clone)]
pub struct BenchWalk {
    seconds: f64,
    t0: Option<Instant>,
    phase: Phase,
    walks: u32,
    /// Present-to-present seconds of consecutive moving frames.
    moving_frames: Vec<f64>,
    /// The smallest and largest size a moving frame was drawn at, pixels.
    sizes: Option<((u32, u32), (u32, u32))>,
    /// Seconds from each release to the full-quality frame on screen (`None`: not within
    /// [`MAX_SETTLE_S`]).
    to_full: Vec<Option<f64>>,
    last_present: Option<(Instant, bool)>,
}

impl BenchWalk {
    /// A walk of `seconds` (its first press [`REST_S`] after the first frame).
    pub fn new(seconds: f64) -> BenchWalk {
        BenchWalk {
            seconds: if seconds.is_finite() { seconds.max(0.0) } else { 0.0 },
            t0: None,
            phase: Phase::Start,
            walks: 0,
            moving_frames: Vec::new(),
            sizes: None,
            to_full: Vec::new(),
            last_present: None,
        }
    }

    /// Presses and releases what is due at `now` (at their scheduled instants).
    pub fn drive(&mut self, keys: &mut KeyClock<KeyCode>, now: Instant) {
        match self.phase {
            Phase::Rest { until } if now >= until => {
                let (key, motion) =
                    if self.walks % 2 == 0 { (KeyCode::KeyW, Motion::Forward) } else { (KeyCode::KeyS, Motion::Back) };
                keys.press(key, motion, until);
                self.walks += 1;
                self.phase = Phase::Walk { key, until: after(until, WALK_S) };
            }
            Phase::Walk { key, until } if now >= until => {
                keys.release(key, until);
                self.phase = Phase::Settle { stopped: until };
            }
            _ => {}
        }
    }

    /// A frame drawn at `q` (`moving`: while the view moved) was presented at `now`; `size`
    /// is what the 3D view was drawn at, pixels.
    pub fn presented(&mut self, now: Instant, q: Quality, moving: bool, size: (u32, u32)) {
        if let (Some((t, true)), true) = (self.last_present, moving) {
            self.moving_frames.push(now.saturating_duration_since(t).as_secs_f64());
        }
        if moving {
            self.sizes = Some(match self.sizes {
                None => (size, size),
                Some((lo, hi)) => (lo.min(size), hi.max(size)),
            });
        }
        self.last_present = Some((now, moving));
        match self.phase {
            Phase::Start => {
                self.t0 = Some(now);
                self.phase = Phase::Rest { until: after(now, REST_S) };
            }
            Phase::Settle { stopped } => {
                let s = now.saturating_duration_since(stopped).as_secs_f64();
                if q.is_full() && !moving {
                    self.to_full.push(Some(s));
                } else if s > MAX_SETTLE_S {
                    self.to_full.push(None);
                } else {
                    return;
                }
                self.phase = Phase::Rest { until: after(now, REST_S) };
            }
            _ => {}
        }
    }

    /// When the script next needs a frame (a press or release due), if it waits for one.
    pub fn wake_at(&self) -> Option<Instant> {
        match self.phase {
            Phase::Rest { until } | Phase::Walk { until, .. } => Some(until),
            Phase::Start | Phase::Settle { .. } => None,
        }
    }

    /// Whether the time is up (at the end of a walk's settle, so every walk is measured whole).
    pub fn done(&self, now: Instant) -> bool {
        let Some(t0) = self.t0 else { return false };
        let elapsed = now.saturating_duration_since(t0).as_secs_f64();
        let between = matches!(self.phase, Phase::Rest { .. });
        (elapsed >= self.seconds && between) || elapsed >= self.seconds + WALK_S + MAX_SETTLE_S
    }

    /// What it measured, one line each.
    pub fn report(&self) -> String {
        let n = self.moving_frames.len();
        let total: f64 = self.moving_frames.iter().sum();
        let mut times = self.moving_frames.clone();
        times.sort_by(f64::total_cmp);
        let median = |v: &[f64]| if v.is_empty() { f64::NAN } else { v[v.len() / 2] };
        let fps = if total > 0.0 { n as f64 / total } else { 0.0 };
        let sizes = match self.sizes {
            Some((lo, hi)) if lo == hi => format!("{}×{}", lo.0, lo.1),
            Some((lo, hi)) => format!("{}×{} to {}×{}", lo.0, lo.1, hi.0, hi.1),
            None => "-".into(),
        };
        let mut full: Vec<f64> = self.to_full.iter().flatten().copied().collect();
        full.sort_by(f64::total_cmp);
        let missed = self.to_full.iter().filter(|t| t.is_none()).count();
        format!(
            "bench-walk: {} walks of {WALK_S} s: {n} moving frames in {total:.1} s, {fps:.1} frames per second while \
             walking, median frame {:.0} ms, 3D view drawn at {sizes} while moving\n\
             bench-walk: from stopping to the full-quality frame: median {:.2} s, max {:.2} s over {} stops{}",
            self.walks,
            median(&times) * 1e3,
            median(&full),
            full.last().copied().unwrap_or(f64::NAN),
            full.len(),
            if missed > 0 { format!(", {missed} not within {MAX_SETTLE_S} s") } else { String::new() }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walks_stops_waits_for_full_quality_and_reports() {
        let t0 = Instant::now();
        let mut b = BenchWalk::new(1.0);
        let mut keys = KeyClock::new();
        let reduced = Quality { scale: 0.25, light: true };
        b.drive(&mut keys, t0);
        assert!(!keys.any_down() && b.wake_at().is_none(), "nothing before the first frame");
        b.presented(t0, Quality::FULL, false, (1280, 720));
        b.drive(&mut keys, after(t0, 0.6));
        assert!(keys.any_down(), "pressed after the rest");
        // Frames every 0.1 s while walking.
        let mut t = 0.6;
        while t < 0.6 + WALK_S {
            t += 0.1;
            b.drive(&mut keys, after(t0, t));
            b.presented(after(t0, t), reduced, true, (320, 180));
        }
        assert!(!keys.any_down(), "released after the walk");
        b.presented(after(t0, t + 0.5), Quality::FULL, false, (1280, 720));
        assert!(b.done(after(t0, t + 0.6)));
        let r = b.report();
        assert!(r.contains("10.0 frames per second") && r.contains("median frame 100 ms"), "{r}");
        assert!(r.contains("320×180") && r.contains("over 1 stops"), "{r}");
        let steps = keys.take(after(t0, t + 1.0));
        assert!(steps.get(Motion::Forward) > 0.0, "the key's time went through the key clock");
    }
}
