//! The keyboard layouts of the walk and the Escape rule.
//!
//! Two layouts ([`Navigation`], a setting kept in viewer.json):
//! - **Stellarium** (the default): as in Stellarium with its Scenery3d plugin, the plain arrow
//!   keys turn the view, Ctrl + arrow keys walk, Ctrl + Page Up / Page Down change the eye
//!   height and the plain Page Up / Page Down zoom (Stellarium's `StelMovementMgr`);
//! - **WASD**: the arrow keys walk like W/A/S/D and Page Up / Page Down change the eye height;
//!   only the mouse turns the view.
//!
//! W/A/S/D walk in both. Stellarium's layout is the default: the scenes and the people this
//! viewer is for come from Stellarium's Scenery3d, the WASD keys and the mouse still walk and
//! turn as a game player expects, and it is the only layout that can turn the view without a
//! mouse (a remote desktop, a touchpad on a slow software adapter).
//!
//! Escape closes the topmost open panel; with none open, it asks first ("press Escape again
//! to quit") and quits on a second press within [`QUIT_CONFIRM_S`]; Ctrl+Q quits at once.

use super::motion::Motion;
use std::time::Instant;
use winit::keyboard::KeyCode;

/// The keyboard layout of the walk.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Navigation {
    /// Stellarium's: arrows turn, Ctrl+arrows walk, Ctrl+Page Up/Down eye height.
    #[default]
    Stellarium,
    /// Arrows walk as W/A/S/D, Page Up/Down eye height, the mouse turns.
    Wasd,
}

impl Navigation {
    /// Every layout with its settings name and what the settings panel says.
    pub const ALL: [(Navigation, &'static str, &'static str); 2] = [
        (Navigation::Stellarium, "stellarium", "Stellarium: arrows turn, Ctrl+arrows walk"),
        (Navigation::Wasd, "wasd", "WASD: arrows walk, the mouse turns"),
    ];

    /// The layout of a settings name.
    pub fn from_name(name: &str) -> Option<Navigation> {
        Navigation::ALL.iter().find(|(_, n, _)| *n == name).map(|(l, _, _)| *l)
    }

    /// The settings name.
    pub fn name(self) -> &'static str {
        Navigation::ALL.iter().find(|(l, _, _)| *l == self).map_or("stellarium", |(_, n, _)| n)
    }

    /// The motion of physical key `code` pressed with Control down (`ctrl`) or not; `None` for
    /// keys that do not move (Ctrl+S is the screenshot, not a step back).
    pub fn motion(self, code: KeyCode, ctrl: bool) -> Option<Motion> {
        let wasd = match code {
            KeyCode::KeyW => Some(Motion::Forward),
            KeyCode::KeyS => Some(Motion::Back),
            KeyCode::KeyA => Some(Motion::Left),
            KeyCode::KeyD => Some(Motion::Right),
            _ => None,
        };
        if let Some(m) = wasd {
            return (!ctrl).then_some(m);
        }
        match (self, code, ctrl) {
            (Navigation::Wasd, KeyCode::ArrowUp, _) => Some(Motion::Forward),
            (Navigation::Wasd, KeyCode::ArrowDown, _) => Some(Motion::Back),
            (Navigation::Wasd, KeyCode::ArrowLeft, _) => Some(Motion::Left),
            (Navigation::Wasd, KeyCode::ArrowRight, _) => Some(Motion::Right),
            (Navigation::Wasd, KeyCode::PageUp, _) => Some(Motion::Up),
            (Navigation::Wasd, KeyCode::PageDown, _) => Some(Motion::Down),
            (Navigation::Stellarium, KeyCode::ArrowUp, true) => Some(Motion::Forward),
            (Navigation::Stellarium, KeyCode::ArrowDown, true) => Some(Motion::Back),
            (Navigation::Stellarium, KeyCode::ArrowLeft, true) => Some(Motion::Left),
            (Navigation::Stellarium, KeyCode::ArrowRight, true) => Some(Motion::Right),
            (Navigation::Stellarium, KeyCode::PageUp, true) => Some(Motion::Up),
            (Navigation::Stellarium, KeyCode::PageDown, true) => Some(Motion::Down),
            (Navigation::Stellarium, KeyCode::ArrowUp, false) => Some(Motion::TurnUp),
            (Navigation::Stellarium, KeyCode::ArrowDown, false) => Some(Motion::TurnDown),
            (Navigation::Stellarium, KeyCode::ArrowLeft, false) => Some(Motion::TurnLeft),
            (Navigation::Stellarium, KeyCode::ArrowRight, false) => Some(Motion::TurnRight),
            (Navigation::Stellarium, KeyCode::PageUp, false) => Some(Motion::ZoomIn),
            (Navigation::Stellarium, KeyCode::PageDown, false) => Some(Motion::ZoomOut),
            _ => None,
        }
    }

    /// The walking keys of this layout, as the help panel lists them.
    pub fn keys(self) -> &'static [(&'static str, &'static str)] {
        match self {
            Navigation::Stellarium => &[
                ("W A S D, Ctrl + arrow keys", "walk forward, left, back, right"),
                ("arrow keys", "turn the view left / right, tilt it up / down"),
                ("Ctrl + Page Up / Page Down", "eye height (flying: climb / descend)"),
                ("Page Up / Page Down", "zoom in / out (field of view)"),
            ],
            Navigation::Wasd => &[
                ("W A S D, arrow keys", "walk forward, left, back, right"),
                ("Page Up / Page Down", "eye height (flying: climb / descend)"),
            ],
        }
    }
}

/// Seconds within which a second Escape quits.
pub const QUIT_CONFIRM_S: f64 = 2.0;

/// What an Escape press does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Escape {
    /// Close the topmost open panel.
    ClosePanel,
    /// Say "press Escape again to quit".
    Ask,
    /// Quit.
    Quit,
}

/// The state of the Escape rule: when the viewer last asked.
#[derive(Debug, Clone, Copy, Default)]
pub struct QuitGuard {
    asked: Option<Instant>,
}

impl QuitGuard {
    /// What Escape pressed at `now` does, with a panel open or not.
    pub fn escape(&mut self, panel_open: bool, now: Instant) -> Escape {
        if panel_open {
            self.asked = None;
            return Escape::ClosePanel;
        }
        match self.asked.take() {
            Some(t) if now.saturating_duration_since(t).as_secs_f64() <= QUIT_CONFIRM_S => Escape::Quit,
            _ => {
                self.asked = Some(now);
                Escape::Ask
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::viewer::motion::after;

    #[test]
    fn stellarium_layout_turns_with_arrows_and_walks_with_ctrl() {
        let s = Navigation::Stellarium;
        assert_eq!(s.motion(KeyCode::ArrowLeft, false), Some(Motion::TurnLeft));
        assert_eq!(s.motion(KeyCode::ArrowRight, false), Some(Motion::TurnRight));
        assert_eq!(s.motion(KeyCode::ArrowUp, false), Some(Motion::TurnUp));
        assert_eq!(s.motion(KeyCode::ArrowDown, false), Some(Motion::TurnDown));
        assert_eq!(s.motion(KeyCode::ArrowUp, true), Some(Motion::Forward));
        assert_eq!(s.motion(KeyCode::ArrowDown, true), Some(Motion::Back));
        assert_eq!(s.motion(KeyCode::ArrowLeft, true), Some(Motion::Left));
        assert_eq!(s.motion(KeyCode::ArrowRight, true), Some(Motion::Right));
        assert_eq!(s.motion(KeyCode::PageUp, true), Some(Motion::Up));
        assert_eq!(s.motion(KeyCode::PageDown, true), Some(Motion::Down));
        assert_eq!(s.motion(KeyCode::PageUp, false), Some(Motion::ZoomIn));
        assert_eq!(s.motion(KeyCode::KeyW, false), Some(Motion::Forward), "WASD walk in both layouts");
        assert_eq!(s.motion(KeyCode::KeyS, true), None, "Ctrl+S is the screenshot");
        assert_eq!(s.motion(KeyCode::KeyQ, false), None);
    }

    #[test]
    fn wasd_layout_walks_with_arrows() {
        let w = Navigation::Wasd;
        for ctrl in [false, true] {
            assert_eq!(w.motion(KeyCode::ArrowUp, ctrl), Some(Motion::Forward));
            assert_eq!(w.motion(KeyCode::ArrowLeft, ctrl), Some(Motion::Left));
            assert_eq!(w.motion(KeyCode::PageDown, ctrl), Some(Motion::Down));
        }
        assert_eq!(w.motion(KeyCode::KeyD, false), Some(Motion::Right));
        assert!(Navigation::ALL.iter().all(|(l, n, _)| Navigation::from_name(n) == Some(*l) && l.name() == *n));
        assert_eq!(Navigation::from_name("emacs"), None);
        assert_eq!(Navigation::default(), Navigation::Stellarium);
    }

    #[test]
    fn escape_closes_a_panel_first_then_asks_then_quits() {
        let t0 = Instant::now();
        let mut g = QuitGuard::default();
        assert_eq!(g.escape(true, t0), Escape::ClosePanel, "a panel open: close it, do not quit");
        assert_eq!(g.escape(false, after(t0, 1.0)), Escape::Ask);
        assert_eq!(g.escape(false, after(t0, 2.5)), Escape::Quit, "the second press within 2 s");
        // Too late a second press asks again; a panel closed in between starts over.
        assert_eq!(g.escape(false, after(t0, 10.0)), Escape::Ask);
        assert_eq!(g.escape(false, after(t0, 12.5)), Escape::Ask, "2.5 s later: asks again");
        assert_eq!(g.escape(true, after(t0, 13.0)), Escape::ClosePanel);
        assert_eq!(g.escape(false, after(t0, 13.5)), Escape::Ask, "the panel's Escape does not count");
    }
}
