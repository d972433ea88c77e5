//! `scenery3d` / `scenery3d view [SCENE]`: the walkable viewer. A winit window with the
//! renderer of `crates/render` and egui panels; the camera ([`walk`]) and the clock ([`clock`])
//! are pure logic, the event loop here turns keys and the mouse into their inputs.

pub mod background;
pub mod bench;
pub mod clock;
pub mod collide;
pub mod cube;
pub mod dynres;
pub mod keys;
pub mod lit;
pub mod lit_panel;
pub mod motion;
pub mod pick;
pub mod scenes;
pub mod settings;
mod state;
pub mod surface;
pub mod ui;
#[cfg(test)]
mod ui_tests;
pub mod user_views;
pub mod walk;

use crate::place::{instant_at, scene_observer, ModelArgs};
use anyhow::{anyhow, Context, Result};
use astro::events::EventOptions;
use scene::discover::resolve_scene_arg;
use scene::load_scene;
use state::{Init, Viewer};
use std::sync::Arc;
use std::time::{Duration, Instant};
use ui::Action;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, KeyEvent, MouseButton, MouseScrollDelta, StartCause, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, KeyCode, ModifiersState, NamedKey, PhysicalKey};
use winit::window::{Window, WindowId};

/// Arguments of `view` (and of `scenery3d` without a subcommand).
#[derive(Debug, clap::Args)]
pub struct ViewArgs {
    /// Scene folder, scenery3d.ini, .obj file or scene id (default: the built-in scene).
    pub scene: Option<String>,
    /// The first instant (CONVENTIONS.md formats; default: for the built-in Goseck circle the
    /// winter-solstice sunrise at the end of 4900 BCE through its south-east gate, which is
    /// -4898-01-26 in the Julian calendar used before 1582 (4899 BCE); else now).
    #[arg(long, allow_hyphen_values = true)]
    pub at: Option<String>,
    /// The window's size WxH in physical pixels.
    #[arg(long, default_value = "1280x720")]
    pub size: String,
    /// Start in fullscreen (F11 switches).
    #[arg(long)]
    pub fullscreen: bool,
    /// Use the first graphics adapter whose name contains this (see `WGPU_BACKEND` too).
    #[arg(long)]
    pub adapter: Option<String>,
    /// Draw frames without pause for this many seconds, print the frame rate and quit (a
    /// measurement; the time does not run).
    #[arg(long, hide = true)]
    pub benchmark: Option<f64>,
    /// Walk a built-in route for this many seconds (3 s forward, stop until the full-quality
    /// frame, 3 s back, …) through the viewer's own input and print the frames per second while
    /// walking, the median frame time and the time from stopping to full quality (a
    /// measurement: the time does not run, vsync is off, the settings are not saved).
    #[arg(long, value_name = "SECONDS")]
    pub bench_walk: Option<f64>,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub load: crate::load_args::LoadArgs,
    #[command(flatten)]
    pub site: crate::site::SiteArgs,
}

/// Opens the viewer and runs until the window closes.
pub fn run(a: ViewArgs) -> Result<()> {
    let started = Instant::now();
    let model = a.model.clone();
    let (w, h) = crate::size::parse_size(&a.size)?;
    let load = a.load.options()?;
    let sc = load_scene(resolve_scene_arg(a.scene.as_deref())?, &load)?;
    for warn in sc.warnings.to_strings() {
        eprintln!("warning: {warn}");
    }
    let obs = scene_observer(&sc)?;
    let site = crate::site::Site::load(&a.site, Some(&sc))?;
    let jd_ut = match &a.at {
        Some(s) => instant_at(s, &obs, &model)?,
        None => crate::start::start_moment(
            &sc.id,
            &obs,
            &EventOptions { atmosphere: model.atmosphere(), delta_t: model.delta_t() },
        ),
    };
    let event_loop = EventLoop::new().map_err(|e| {
        anyhow!(
            "cannot open a window: {e} (is there a display? DISPLAY={:?})",
            std::env::var("DISPLAY").unwrap_or_default()
        )
    })?;
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
        event_loop.owned_display_handle(),
    )));
    let title = format!("scenery3d: {}", sc.info.name);
    let init = Init {
        scene: sc,
        load,
        obs,
        jd_ut,
        model,
        adapter: a.adapter.clone(),
        started,
        site,
        site_args: a.site.clone(),
    };
    let mut app = App {
        pending: Some((init, instance)),
        viewer: None,
        error: None,
        size: (w, h),
        title,
        fullscreen: a.fullscreen,
        benchmark: a.benchmark,
        bench_walk: a.bench_walk,
        cursor: None,
        drag: false,
        modifiers: ModifiersState::empty(),
        ctrl_key: false,
    };
    event_loop.run_app(&mut app).context("the event loop")?;
    if let Some(v) = &mut app.viewer {
        v.save_settings();
        if let Some(fps) = v.fps() {
            eprintln!("{} frames, {fps:.1} frames per second", v.frames);
        }
        if let Some(b) = &v.bench {
            println!("{}", b.report());
        }
    }
    app.error.map_or(Ok(()), Err)
}

/// The application: the window is made on the first `resumed`.
struct App {
    pending: Option<(Init, wgpu::Instance)>,
    viewer: Option<Viewer>,
    error: Option<anyhow::Error>,
    size: (u32, u32),
    title: String,
    fullscreen: bool,
    benchmark: Option<f64>,
    bench_walk: Option<f64>,
    cursor: Option<(f64, f64)>,
    drag: bool,
    modifiers: ModifiersState,
    /// A Control key is down by its own key events (X11 may report the modifier state only
    /// after the next key's event: Ctrl+↑ typed quickly would turn instead of walk).
    ctrl_key: bool,
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        self.error = Some(e);
        event_loop.exit();
    }

    fn open(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let Some((init, instance)) = self.pending.take() else { return Ok(()) };
        let mut attrs = Window::default_attributes()
            .with_title(self.title.clone())
            .with_inner_size(winit::dpi::PhysicalSize::new(self.size.0, self.size.1));
        if self.fullscreen {
            attrs = attrs.with_fullscreen(Some(winit::window::Fullscreen::Borderless(None)));
        }
        let window = Arc::new(event_loop.create_window(attrs).context("creating the window")?);
        let mut v = Viewer::new(window, instance, init)?;
        if self.benchmark.is_some() || self.bench_walk.is_some() {
            v.clock.stop();
            v.settings.vsync = false;
            v.no_save = true;
        }
        if let Some(s) = self.bench_walk {
            v.bench = Some(bench::BenchWalk::new(s));
            eprintln!("bench-walk: adapter {}, window {}×{}", v.adapter_name(), self.size.0, self.size.1);
        }
        v.window.request_redraw();
        self.viewer = Some(v);
        Ok(())
    }
}

/// The action of a key press that is not a motion key (`ctrl`: Control held).
fn key_action(key: &Key, ctrl: bool) -> Option<Action> {
    Some(match key {
        Key::Named(NamedKey::Escape) => Action::Escape,
        Key::Named(NamedKey::F11) => Action::ToggleFullscreen,
        Key::Named(NamedKey::F12) => Action::Screenshot,
        Key::Character(c) => match (c.to_lowercase().as_str(), ctrl) {
            ("q", true) => Action::Quit,
            ("s", true) => Action::Screenshot,
            (_, true) => return None,
            ("f", _) => Action::ToggleFly,
            ("c", _) => Action::ToggleCollision,
            ("i", _) => Action::TogglePickMode,
            ("j", _) => Action::Slower,
            ("k", _) => Action::RealTime,
            ("l", _) => Action::Faster,
            ("7", _) => Action::Stop,
            ("8", _) => Action::Now,
            ("-", _) => Action::StepDays(-1.0),
            ("=", _) | ("+", _) => Action::StepDays(1.0),
            ("[", _) => Action::StepDays(-7.0),
            ("]", _) => Action::StepDays(7.0),
            _ => return None,
        },
        _ => return None,
    })
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if let Err(e) = self.open(event_loop) {
            self.fail(event_loop, e);
        }
    }

    fn new_events(&mut self, _event_loop: &ActiveEventLoop, cause: StartCause) {
        if let (StartCause::ResumeTimeReached { .. }, Some(v)) = (cause, &self.viewer) {
            v.window.request_redraw();
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(v) = self.viewer.as_mut() else { return };
        let response = v.egui_state.on_window_event(&v.window, &event);
        if response.repaint {
            v.window.request_redraw();
        }
        let mut action = None;
        match &event {
            WindowEvent::CloseRequested => action = Some(Action::Quit),
            WindowEvent::Resized(s) => {
                v.resize(s.width, s.height);
                v.window.request_redraw();
            }
            WindowEvent::ModifiersChanged(m) => {
                self.modifiers = m.state();
                v.shift = self.modifiers.shift_key();
                v.alt = self.modifiers.alt_key();
            }
            WindowEvent::Focused(false) => {
                v.keys.release_all(Instant::now());
                self.ctrl_key = false;
            }
            WindowEvent::KeyboardInput { event: KeyEvent { physical_key, logical_key, state, repeat, .. }, .. } => {
                // Stamped as it arrives: the walk follows the time between press and release.
                let at = Instant::now();
                let down = *state == ElementState::Pressed;
                let code = match physical_key {
                    PhysicalKey::Code(c) => Some(*c),
                    PhysicalKey::Unidentified(_) => None,
                };
                if let Some(KeyCode::ControlLeft | KeyCode::ControlRight) = code {
                    self.ctrl_key = down;
                }
                let ctrl = self.ctrl_key || self.modifiers.control_key();
                let motion = code.and_then(|c| v.settings.navigation().motion(c, ctrl));
                if !down {
                    // Releases always count, so that no key sticks while a text field has focus.
                    if code.is_some_and(|c| v.keys.release(c, at)) {
                        v.window.request_redraw();
                    }
                } else if let (false, Some(c), Some(m)) = (response.consumed, code, motion) {
                    v.keys.press(c, m, at);
                    v.window.request_redraw();
                } else if !response.consumed && !repeat {
                    action = match logical_key {
                        Key::Named(NamedKey::F1) => {
                            v.ui.help ^= true;
                            v.settings.keys_seen = true;
                            v.ui.hint_until = None;
                            None
                        }
                        Key::Named(NamedKey::F3) => {
                            v.settings.debug_overlay ^= true;
                            None
                        }
                        Key::Named(NamedKey::F4) => {
                            v.ui.settings ^= true;
                            None
                        }
                        Key::Named(NamedKey::F5) => {
                            v.ui.time ^= true;
                            None
                        }
                        Key::Named(NamedKey::F6) => {
                            v.ui.viewpoints ^= true;
                            None
                        }
                        Key::Named(NamedKey::F7) => {
                            v.ui.lit ^= true;
                            None
                        }
                        Key::Named(NamedKey::F8) => {
                            v.ui.scenes ^= true;
                            v.ui.scenes.then_some(Action::RescanScenes)
                        }
                        Key::Character(c) if c.as_str() == "," || c.as_str() == "." => {
                            Some(Action::Jump(v.last_jump, c.as_str() == "."))
                        }
                        Key::Character(c) if c.eq_ignore_ascii_case("t") && !ctrl => {
                            v.settings.torch ^= true;
                            None
                        }
                        Key::Character(c) if c.eq_ignore_ascii_case("g") && !ctrl => {
                            v.settings.landscape ^= true;
                            None
                        }
                        k => key_action(k, ctrl),
                    };
                    v.window.request_redraw();
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                let p = (position.x, position.y);
                if let (true, Some(c)) = (self.drag, self.cursor) {
                    let width = v.window.inner_size().width as f64;
                    v.walker.drag(p.0 - c.0, p.1 - c.1, width);
                    v.dragged = true;
                    v.window.request_redraw();
                }
                self.cursor = Some(p);
            }
            WindowEvent::MouseInput { state, button: MouseButton::Left, .. } => {
                let press = *state == ElementState::Pressed && !response.consumed;
                let picking = v.lit.pick_mode || self.ctrl_key || self.modifiers.control_key();
                self.drag = press && !picking;
                if let (true, true, Some((x, y))) = (press, picking, self.cursor) {
                    action = Some(Action::Pick(x, y));
                }
            }
            WindowEvent::MouseWheel { delta, .. } if !response.consumed => {
                let lines = match delta {
                    MouseScrollDelta::LineDelta(_, y) => *y as f64,
                    MouseScrollDelta::PixelDelta(p) => p.y / 40.0,
                };
                v.walker.zoom(lines);
                v.window.request_redraw();
            }
            WindowEvent::RedrawRequested => match v.frame() {
                Ok(true) => {}
                Ok(false) => action = Some(Action::Quit),
                Err(e) => return self.fail(event_loop, e),
            },
            _ => {}
        }
        if let Some(a) = action {
            if !v.apply(a) {
                event_loop.exit();
            }
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let Some(v) = &self.viewer else { return };
        if v.bench.as_ref().is_some_and(|b| b.done(Instant::now())) {
            event_loop.exit();
            return;
        }
        if let Some(limit) = self.benchmark {
            if v.uptime_s() > limit && v.frames > 0 {
                event_loop.exit();
                return;
            }
            v.window.request_redraw();
            event_loop.set_control_flow(ControlFlow::Poll);
        } else if v.animating() || self.drag {
            v.window.request_redraw();
            event_loop.set_control_flow(ControlFlow::Wait);
        } else {
            // Real time and stopped time still show the clock's seconds; a reduced view is
            // refined once still, and the scripted walk presses its next key.
            let second = Instant::now() + Duration::from_secs(1);
            let wake = v.wake_at().map_or(second, |t| t.min(second));
            event_loop.set_control_flow(ControlFlow::WaitUntil(wake));
        }
    }
}
