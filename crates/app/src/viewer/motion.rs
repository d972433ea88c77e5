//! How long each motion key was held: the key-down time integrated from the instants the
//! presses and releases reached the viewer, so that the walk follows the time a key was held
//! whatever the frame rate. A press and its release between two frames still move by the time
//! between them; a key held across frames moves by the whole time it was down, however many
//! frames that took.
//!
//! winit's keyboard events carry no timestamp, so the event loop stamps each with
//! `Instant::now()` as it receives it; events are received between frames, so a press and a
//! release that both happened during one long frame arrive together and count as a tap of
//! [`TAP_S`].

use std::time::{Duration, Instant};

/// What a motion key does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Motion {
    /// Walk (or fly) forward.
    Forward,
    /// Walk back.
    Back,
    /// Step left.
    Left,
    /// Step right.
    Right,
    /// Raise the eye (walking) or climb (flying).
    Up,
    /// Lower the eye or descend.
    Down,
    /// Turn the view left (azimuth down).
    TurnLeft,
    /// Turn the view right.
    TurnRight,
    /// Tilt the view up (altitude up).
    TurnUp,
    /// Tilt the view down.
    TurnDown,
    /// Narrow the field of view.
    ZoomIn,
    /// Widen the field of view.
    ZoomOut,
}

impl Motion {
    /// Every motion, in the order of [`Steps`]' entries.
    pub const ALL: [Motion; 12] = [
        Motion::Forward,
        Motion::Back,
        Motion::Left,
        Motion::Right,
        Motion::Up,
        Motion::Down,
        Motion::TurnLeft,
        Motion::TurnRight,
        Motion::TurnUp,
        Motion::TurnDown,
        Motion::ZoomIn,
        Motion::ZoomOut,
    ];

    fn index(self) -> usize {
        Motion::ALL.iter().position(|m| *m == self).unwrap_or(0)
    }
}

/// Seconds each motion was held during one frame (from the last frame to this one).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Steps {
    seconds: [f64; 12],
}

impl Steps {
    /// The seconds `m` was held.
    pub fn get(&self, m: Motion) -> f64 {
        self.seconds[m.index()]
    }

    /// The same with `m` held for `s` seconds.
    #[cfg(test)]
    pub fn with(mut self, m: Motion, s: f64) -> Steps {
        self.seconds[m.index()] = s;
        self
    }

    /// Whether any motion was held at all.
    pub fn any(&self) -> bool {
        self.seconds.iter().any(|s| *s > 0.0)
    }
}

/// A press and its release that reach the viewer less than [`SAME_BATCH_S`] apart arrived in
/// one batch after a long frame (no hand is that quick): they count as a tap of this many
/// seconds, a typical short key press.
pub const TAP_S: f64 = 0.1;
/// See [`TAP_S`], seconds.
pub const SAME_BATCH_S: f64 = 0.005;
/// The most seconds one frame may move by: a longer gap between frames is a stall of the whole
/// process (a suspended laptop, a debugger), not a slow frame, and the keys' time beyond it is
/// dropped.
pub const MAX_FRAME_S: f64 = 15.0;

/// The motion keys down and the time they were held since the last frame.
#[derive(Debug, Clone, Default)]
pub struct KeyClock<K> {
    /// The keys down and the motion each was pressed for (its release ends that motion even if
    /// the modifiers changed meanwhile).
    down: Vec<(K, Motion)>,
    /// Since when each motion has been held (by one key or more).
    since: [Option<Instant>; 12],
    /// Seconds each motion was held since the last [`KeyClock::take`], from keys released.
    held: [f64; 12],
    /// When the last [`KeyClock::take`] ran.
    last_take: Option<Instant>,
}

impl<K: Copy + PartialEq> KeyClock<K> {
    /// A clock with no key down.
    pub fn new() -> KeyClock<K> {
        KeyClock { down: Vec::new(), since: [None; 12], held: [0.0; 12], last_take: None }
    }

    /// `key` went down at `at`, for `motion` (a repeat of a key already down is ignored).
    pub fn press(&mut self, key: K, motion: Motion, at: Instant) {
        if self.down.iter().any(|(k, _)| *k == key) {
            return;
        }
        self.down.push((key, motion));
        self.since[motion.index()].get_or_insert(at);
    }

    /// `key` went up at `at`; returns whether it was a motion key down.
    pub fn release(&mut self, key: K, at: Instant) -> bool {
        let Some(i) = self.down.iter().position(|(k, _)| *k == key) else { return false };
        let (_, m) = self.down.swap_remove(i);
        // Another key for the same motion still down goes on holding it.
        if self.down.iter().any(|(_, m2)| *m2 == m) {
            return true;
        }
        let Some(since) = self.since[m.index()].take() else { return true };
        self.held[m.index()] += match self.last_take {
            // Pressed before the last frame: only the part after it is left to move.
            Some(t) if t > since => at.saturating_duration_since(t).as_secs_f64(),
            _ => {
                let s = at.saturating_duration_since(since).as_secs_f64();
                if s < SAME_BATCH_S {
                    TAP_S
                } else {
                    s
                }
            }
        };
        true
    }

    /// Every key up at `at` (the window lost the focus: no key may stick).
    pub fn release_all(&mut self, at: Instant) {
        while let Some((k, _)) = self.down.last().copied() {
            self.release(k, at);
        }
    }

    /// Whether a motion key is down now.
    pub fn any_down(&self) -> bool {
        !self.down.is_empty()
    }

    /// Whether a motion key is down or was held since the last frame (there is motion to draw).
    pub fn pending(&self) -> bool {
        self.any_down() || self.held.iter().any(|s| *s > 0.0)
    }

    /// The seconds each motion was held since the last call (keys still down count up to
    /// `now` and go on from there), at most [`MAX_FRAME_S`] each.
    pub fn take(&mut self, now: Instant) -> Steps {
        let mut seconds = std::mem::replace(&mut self.held, [0.0; 12]);
        for (s, since) in seconds.iter_mut().zip(&self.since) {
            if let Some(since) = since {
                let from = match self.last_take {
                    Some(t) if t > *since => t,
                    _ => *since,
                };
                *s += now.saturating_duration_since(from).as_secs_f64();
            }
            *s = s.clamp(0.0, MAX_FRAME_S);
        }
        self.last_take = Some(now);
        Steps { seconds }
    }
}

/// `t0` plus `s` seconds (for tests and the scripted walk).
pub fn after(t0: Instant, s: f64) -> Instant {
    t0 + Duration::from_secs_f64(s.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn near(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn press_and_release_between_two_frames_count_the_time_between() {
        let t0 = Instant::now();
        let mut c = KeyClock::new();
        c.take(t0);
        c.press('w', Motion::Forward, after(t0, 0.2));
        assert!(c.release('w', after(t0, 0.7)));
        assert!(!c.any_down() && c.pending());
        let s = c.take(after(t0, 3.0));
        assert!(near(s.get(Motion::Forward), 0.5), "{s:?}");
        assert!(!c.pending());
        assert_eq!(c.take(after(t0, 4.0)), Steps::default(), "nothing left for the next frame");
    }

    #[test]
    fn held_across_frames_counts_the_whole_time_whatever_the_frame_count() {
        let t0 = Instant::now();
        for frames in [1usize, 3, 40] {
            let mut c = KeyClock::new();
            c.take(t0);
            c.press('w', Motion::Forward, after(t0, 0.1));
            let mut total = 0.0;
            for k in 1..=frames {
                total += c.take(after(t0, 0.1 + 2.0 * k as f64 / frames as f64)).get(Motion::Forward);
            }
            c.release('w', after(t0, 2.5));
            total += c.take(after(t0, 2.6)).get(Motion::Forward);
            assert!(near(total, 2.4), "{frames} frames: {total}");
        }
    }

    #[test]
    fn a_press_and_release_in_one_batch_is_a_tap() {
        let t0 = Instant::now();
        let mut c = KeyClock::new();
        c.take(t0);
        c.press('w', Motion::Back, after(t0, 9.0));
        c.release('w', after(t0, 9.0));
        assert!(near(c.take(after(t0, 9.1)).get(Motion::Back), TAP_S));
    }

    #[test]
    fn two_keys_for_one_motion_do_not_double_the_time() {
        let t0 = Instant::now();
        let mut c = KeyClock::new();
        c.take(t0);
        c.press('w', Motion::Forward, t0);
        c.press('u', Motion::Forward, after(t0, 0.5));
        c.release('w', after(t0, 1.0));
        assert!(c.any_down(), "the other key is still down");
        let s = c.take(after(t0, 2.0));
        assert!(near(s.get(Motion::Forward), 2.0), "{s:?}");
        // A repeat press does not restart the key.
        c.press('u', Motion::Forward, after(t0, 2.5));
        c.release('u', after(t0, 3.0));
        assert!(near(c.take(after(t0, 3.0)).get(Motion::Forward), 1.0));
    }

    #[test]
    fn the_release_ends_the_motion_of_its_press_and_a_stall_is_capped() {
        let t0 = Instant::now();
        let mut c = KeyClock::new();
        c.take(t0);
        c.press(1u32, Motion::TurnLeft, t0);
        c.press(2u32, Motion::Up, t0);
        let s = c.take(after(t0, 1000.0));
        assert!(near(s.get(Motion::TurnLeft), MAX_FRAME_S) && near(s.get(Motion::Up), MAX_FRAME_S));
        c.release_all(after(t0, 1000.5));
        let s = c.take(after(t0, 1001.0));
        assert!(near(s.get(Motion::TurnLeft), 0.5) && near(s.get(Motion::Up), 0.5) && !c.any_down());
        assert!(!c.release(1, after(t0, 1002.0)), "not down");
    }
}
