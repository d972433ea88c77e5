//! The open viewer: the GPU and its surface, the scene, the walker, the clock and the panels;
//! one frame (walk, tick, sky, panels, scene pass, egui pass, present) and the screenshot.

mod shot;
mod site;
mod sky;
mod status;
mod upscale;

use super::background::{Background, Poll};
use super::bench::BenchWalk;
use super::clock::{find_event, now_jd_ut, Clock, Jump};
use super::collide::{BvhWalls, Walls};
use super::dynres::{DynRes, Quality};
use super::keys::{Escape, QuitGuard, QUIT_CONFIRM_S};
use super::lit::{self, LitQuery, LitState, LitTarget};
use super::motion::KeyClock;
use super::pick;
use super::scenes::{Loaded, SceneLoader};
use super::settings::{self, Settings};
use super::surface::{Acquired, WindowSurface};
use super::ui::{self, Action, UiState};
use super::user_views::UserViews;
use super::walk::{speed_factor, Walker};
use crate::frame::{Lighting, Look, SkyMode};
use crate::place::{instant_at, ModelArgs};
use analysis::Geometry;
use anyhow::{anyhow, Result};
use astro::events::EventOptions;
use astro::sky::{sky_at, Sky, SkyOptions};
use astro::time::format_utc;
use astro::topocentric::Observer;
use glam::DVec3;
use render::device::Gpu;
use render::gpu_scene::GpuScene;
use render::offscreen::{FrameStats, Renderer};
use render::projection::Projection;
use scene::Scene;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};
use upscale::LowRes;
use winit::keyboard::KeyCode;
use winit::window::Window;

/// Seconds of sky time after which the viewer composes its sky again (the Sun moves 0.02°).
pub const RECOMPOSE_S: f64 = 5.0;

/// Everything the open window holds.
pub struct Viewer {
    pub window: Arc<Window>,
    instance: wgpu::Instance,
    gpu: Gpu,
    surface: WindowSurface,
    sc: Arc<Scene>,
    /// The scene's ray caster (its shadow casters' BVH), once built in the background.
    geometry: Option<Arc<Geometry>>,
    geometry_job: Option<Background<Geometry>>,
    /// "When is this lit?".
    pub lit: LitState,
    /// The scenes panel's list and load.
    pub scenes: SceneLoader,
    /// The user's viewpoints of the scene.
    pub user_views: UserViews,
    gs: GpuScene,
    renderer: Renderer,
    /// The samples per pixel `renderer` was built for.
    renderer_samples: u32,
    shot_renderer: Option<Renderer>,
    obs: Observer,
    model: ModelArgs,
    /// The camera.
    pub walker: Walker,
    /// The motion keys down and how long they were held (each event stamped as it arrives).
    pub keys: KeyClock<KeyCode>,
    /// Shift held: walk ×10.
    pub shift: bool,
    /// Alt held: walk ×5.
    pub alt: bool,
    /// The view was dragged since the last frame.
    pub dragged: bool,
    /// Escape's rule (close a panel, ask, quit).
    quit_guard: QuitGuard,
    /// The resolution of the moving frames.
    dynres: DynRes,
    /// The last frame was a moving one, drawn at this quality (its frame time teaches
    /// `dynres`).
    last_moving: Option<Quality>,
    /// The software rasterizer's name (llvmpipe, lavapipe), when the adapter is one.
    software: Option<String>,
    /// The target of the reduced 3D view.
    lowres: Option<LowRes>,
    /// The scripted walk of `--bench-walk`.
    pub bench: Option<BenchWalk>,
    /// Do not write the settings (measurement runs).
    pub no_save: bool,
    /// The shown instant.
    pub clock: Clock,
    /// The kind of the last jump (`,` and `.` repeat it).
    pub last_jump: Jump,
    /// The render settings.
    pub settings: Settings,
    settings_path: Option<PathBuf>,
    saved: Settings,
    egui_ctx: egui::Context,
    /// egui's window-event state.
    pub egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    textures: egui::TexturesDelta,
    /// The panels.
    pub ui: UiState,
    sky: Sky,
    /// The composed sky and light of the shown instant (recomposed when the clock has moved
    /// [`RECOMPOSE_S`] or the sky mode changed).
    lit_sky: Option<(f64, (SkyMode, u64), Lighting)>,
    /// `renderer` holds the sky of `lit_sky` (false after a recomposition or a new renderer).
    sky_uploaded: bool,
    /// The cube faces of the non-perspective projections.
    cube: super::cube::CubeView,
    stats: FrameStats,
    last_frame: Instant,
    frame_ms: f64,
    started: Instant,
    /// The landscape and terrain around the scene.
    site: site::SiteView,
    /// `--landscape`, `--dem` and their options (a scene loaded from F8 takes its own site).
    site_args: crate::site::SiteArgs,
    /// Frames presented.
    pub frames: u64,
    /// When the first frame was presented.
    pub first_frame: Option<Instant>,
    /// egui asked for another frame.
    pub egui_repaint: bool,
}

/// What [`Viewer::new`] needs besides the window.
pub struct Init {
    /// The loaded scene.
    pub scene: Scene,
    /// The loading options it was loaded with (kept for the scenes loaded from F8).
    pub load: scene::LoadOptions,
    /// Its observer.
    pub obs: Observer,
    /// The first instant, JD UT.
    pub jd_ut: f64,
    /// Time scale and atmosphere.
    pub model: ModelArgs,
    /// `--adapter`.
    pub adapter: Option<String>,
    /// When the command started.
    pub started: Instant,
    /// The site around the scene, loaded.
    pub site: crate::site::Site,
    /// The options it was loaded with.
    pub site_args: crate::site::SiteArgs,
}

impl Viewer {
    /// Opens the GPU on `window`'s surface and uploads the scene.
    pub fn new(window: Arc<Window>, instance: wgpu::Instance, init: Init) -> Result<Viewer> {
        let surface = instance.create_surface(window.clone()).map_err(|e| anyhow!("window surface: {e}"))?;
        let gpu = Gpu::open_for_surface(&instance, &surface, init.adapter.as_deref())?;
        eprintln!("adapter: {}", gpu.summary);
        let info = gpu.adapter.get_info();
        let software = (info.device_type == wgpu::DeviceType::Cpu).then(|| info.name.clone());
        let settings_path = settings::default_path();
        let (settings, warning) = match &settings_path {
            Some(p) => settings::load(p),
            None => (Settings::default(), None),
        };
        if let Some(w) = warning {
            eprintln!("warning: {w}");
        }
        let mut surface = WindowSurface::new(surface, window.clone(), &gpu, settings.vsync)?;
        if software.is_some() {
            // The rasterizer runs on the same cores: queueing a second frame only delays what a
            // key press shows.
            surface.set_frame_latency(&gpu, 1);
        }
        let sc = init.scene;
        let gs = GpuScene::upload(&gpu, &sc, init.jd_ut);
        for t in &gs.downscaled {
            eprintln!("warning: {t}: larger than the device allows; scaled down");
        }
        let renderer_samples = gpu.msaa_samples(surface.config.format, settings.msaa);
        let renderer = Renderer::with_format(&gpu, &gs, renderer_samples, surface.config.format);
        let ground = |x: f64, y: f64| sc.heightmap.height(x as f32, y as f32) as f64;
        let [fx, fy, fz] = sc.start.feet_world;
        let walker = Walker::new(DVec3::new(fx, fy, fz), sc.start.eye_height, sc.start.az_alt_fov, ground);
        let egui_ctx = egui::Context::default();
        let max_side = gpu.device.limits().max_texture_dimension_2d as usize;
        let egui_state = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(max_side),
        );
        let egui_renderer = egui_wgpu::Renderer::new(&gpu.device, surface.config.format, Default::default());
        let sky = sky_at(&init.obs, init.jd_ut, &sky_options(&init.model))?;
        let sc = Arc::new(sc);
        let user_views = user_views_of(&sc.id);
        let geometry_job = geometry_job(&sc, init.jd_ut, &window);
        Ok(Viewer {
            geometry: None,
            geometry_job,
            lit: LitState::default(),
            scenes: SceneLoader::with_options(init.load.clone()),
            user_views,
            window,
            instance,
            gpu,
            surface,
            gs,
            renderer,
            renderer_samples,
            shot_renderer: None,
            obs: init.obs,
            walker,
            keys: KeyClock::new(),
            shift: false,
            alt: false,
            dragged: false,
            quit_guard: QuitGuard::default(),
            dynres: DynRes::new(software.is_some()),
            last_moving: None,
            software,
            lowres: None,
            bench: None,
            no_save: false,
            clock: Clock::new(init.jd_ut),
            last_jump: Jump::Sunrise,
            saved: settings.clone(),
            settings,
            settings_path,
            egui_ctx,
            egui_state,
            egui_renderer,
            textures: egui::TexturesDelta::default(),
            ui: UiState { time_entry: format_utc(init.jd_ut, init.model.calendar()), ..UiState::default() },
            sky,
            lit_sky: None,
            sky_uploaded: false,
            cube: Default::default(),
            stats: FrameStats::default(),
            last_frame: Instant::now(),
            frame_ms: 0.0,
            started: init.started,
            frames: 0,
            site: site::SiteView::new(init.site),
            site_args: init.site_args,
            first_frame: None,
            egui_repaint: true,
            model: init.model,
            sc,
        })
    }

    /// The ground height (world z, metres) at world (x, y).
    fn ground(&self) -> impl Fn(f64, f64) -> f64 + '_ {
        |x, y| self.sc.heightmap.height(x as f32, y as f32) as f64
    }

    /// Rebuilds the renderer when the MSAA setting changed (once: an unsupported count falls
    /// back to 1 and the setting says so).
    fn follow_msaa(&mut self) {
        let want = self.gpu.msaa_samples(self.surface.config.format, self.settings.msaa);
        if want != self.settings.msaa {
            self.ui.say(format!("{}× MSAA is not supported here", self.settings.msaa));
            self.settings.msaa = want;
        }
        if want != self.renderer_samples {
            self.renderer = Renderer::with_format(&self.gpu, &self.gs, want, self.surface.config.format);
            self.sky_uploaded = false;
            self.site.forget_upload();
            self.renderer_samples = want;
            self.shot_renderer = None;
            self.cube.clear();
        }
    }

    /// Takes in what the background jobs finished.
    fn poll_jobs(&mut self) {
        if let Some(j) = &self.geometry_job {
            match j.poll() {
                Poll::Pending => {}
                Poll::Ready(g) => {
                    eprintln!("ray caster built in {:.0} ms", j.elapsed_s() * 1e3);
                    self.geometry = Some(Arc::new(g));
                    self.geometry_job = None;
                }
                Poll::Lost => {
                    self.ui.say("building the ray caster failed: picking is off");
                    self.geometry_job = None;
                }
            }
        }
        if let Some(l) = self.scenes.poll() {
            self.replace_scene(l);
        }
        self.lit.poll();
        let day = lit::day_start(self.clock.jd_ut, lit::lmt_offset_days(&self.obs));
        if self.lit.needs_day(day) {
            self.compute_lit();
        }
    }

    /// Shows a scene loaded in the background in place of the current one: uploads it, stands
    /// at its start view and forgets the light panel's target; the clock is kept.
    fn replace_scene(&mut self, l: Loaded) {
        for w in l.scene.warnings.to_strings() {
            eprintln!("warning: {w}");
        }
        let sc = Arc::new(l.scene);
        self.gs = GpuScene::upload(&self.gpu, &sc, self.clock.jd_ut);
        for t in &self.gs.downscaled {
            eprintln!("warning: {t}: larger than the device allows; scaled down");
        }
        self.renderer = Renderer::with_format(&self.gpu, &self.gs, self.renderer_samples, self.surface.config.format);
        self.sky_uploaded = false;
        self.cube.clear();
        match crate::site::Site::load(&self.site_args, Some(&sc)) {
            Ok(site) => self.site = site::SiteView::new(site),
            Err(e) => {
                self.ui.say(format!("the scene's landscape or terrain: {e:#}"));
                self.site = site::SiteView::new(crate::site::Site::none());
            }
        }
        self.shot_renderer = None;
        let ground = |x: f64, y: f64| sc.heightmap.height(x as f32, y as f32) as f64;
        let [fx, fy, fz] = sc.start.feet_world;
        self.walker = Walker::new(DVec3::new(fx, fy, fz), sc.start.eye_height, sc.start.az_alt_fov, ground);
        self.obs = l.obs;
        match sky_at(&self.obs, self.clock.jd_ut, &sky_options(&self.model)) {
            Ok(sky) => self.sky = sky,
            Err(e) => self.ui.say(format!("the sky of the new scene: {e:#}")),
        }
        self.geometry = Some(Arc::new(l.geometry));
        self.geometry_job = None;
        self.lit =
            LitState { body: self.lit.body, span: self.lit.span, time_bar: self.lit.time_bar, ..LitState::default() };
        self.window.set_title(&format!("scenery3d: {}", sc.info.name));
        self.user_views = user_views_of(&sc.id);
        let n = sc.warnings.to_strings().len();
        self.ui.say(format!(
            "{} loaded{}",
            sc.info.name,
            if n > 0 { format!(" with {n} warnings (see the terminal)") } else { String::new() }
        ));
        eprintln!("loaded {} ({})", sc.info.name, sc.path);
        self.sc = sc;
    }

    /// Picks the surface under window pixel (`px`, `py`) as the light panel's target and
    /// starts its analysis.
    fn pick(&mut self, px: f64, py: f64) {
        let Some(g) = &self.geometry else {
            self.ui.say("the ray caster is still being built; try again in a moment");
            return;
        };
        let (w, h) = self.surface.size();
        let cam = self.walker.camera(self.sc.info.cam_near_z, self.sc.info.cam_far_z);
        match pick::pick(&cam, px, py, w, h, g.occluder().bvh(), &self.sc.mesh) {
            None => self.ui.say("nothing there to pick (the sky, or a surface that casts no shadow)"),
            Some(p) => {
                let grid = self.sc.info.grid_frame().world_to_grid(p.world);
                self.lit.target = Some(LitTarget { picked: p, grid });
                self.ui.lit = true;
                self.compute_lit();
            }
        }
    }

    /// Starts the light analysis of the target from the local midnight of the clock's day.
    fn compute_lit(&mut self) {
        let (Some(target), Some(g)) = (self.lit.target, &self.geometry) else { return };
        let q = LitQuery {
            target,
            body: self.lit.body,
            from_jd_ut: lit::day_start(self.clock.jd_ut, lit::lmt_offset_days(&self.obs)),
            days: lit::SPANS.get(self.lit.span).map_or(1.0, |s| s.1),
        };
        let m = lit::Model { atmosphere: self.model.atmosphere(), delta_t: self.model.delta_t() };
        self.lit.start(q, g.clone(), self.obs, m, Some(self.window.clone()));
    }

    /// Whether the picture changes by itself: moving, or time running faster than real time.
    pub fn animating(&self) -> bool {
        self.keys.pending() || self.clock.rate.abs() > 1.0 || self.egui_repaint
    }

    /// When the next frame is due without input: the full-quality frame after a reduced one,
    /// the scripted walk's next key.
    pub fn wake_at(&self) -> Option<Instant> {
        let refine = self.dynres.refine_in(self.uptime_s()).map(|s| Instant::now() + Duration::from_secs_f64(s));
        let script = self.bench.as_ref().and_then(|b| b.wake_at());
        match (refine, script) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// Follows a new window size (physical pixels).
    pub fn resize(&mut self, w: u32, h: u32) {
        self.surface.resize(&self.gpu, w, h);
    }

    /// Switches fly mode.
    pub fn toggle_fly(&mut self) {
        let fly = !self.walker.fly;
        let mut w = self.walker;
        w.set_fly(fly, self.ground());
        self.walker = w;
    }

    /// Saves the settings if they changed since the last save.
    pub fn save_settings(&mut self) {
        if self.settings == self.saved || self.no_save {
            return;
        }
        if let Some(p) = &self.settings_path {
            match settings::save(p, &self.settings) {
                Ok(()) => self.saved = self.settings.clone(),
                Err(e) => {
                    eprintln!("warning: saving the settings: {e:#}");
                    // Do not try again every frame.
                    self.saved = self.settings.clone();
                }
            }
        }
    }

    /// Carries out `a`; returns false for Quit.
    pub fn apply(&mut self, a: Action) -> bool {
        match a {
            Action::Quit => return false,
            Action::Escape => {
                let open = self.ui.open_panels();
                match self.quit_guard.escape(!open.is_empty(), Instant::now()) {
                    Escape::ClosePanel => {
                        if let Some(p) = ui::topmost(&self.egui_ctx, &open) {
                            self.ui.close(p);
                        }
                    }
                    Escape::Ask => self.ui.say_for("press Escape again to quit (or Ctrl+Q)", QUIT_CONFIRM_S),
                    Escape::Quit => return false,
                }
            }
            Action::Screenshot => match self.screenshot() {
                Ok(p) => {
                    eprintln!("wrote {}", p.display());
                    self.ui.say(format!("wrote {}", p.display()));
                }
                Err(e) => {
                    eprintln!("error: screenshot: {e:#}");
                    self.ui.say(format!("screenshot failed: {e:#}"));
                }
            },
            Action::ToggleFullscreen => {
                let full = self.window.fullscreen().is_some();
                self.window.set_fullscreen((!full).then_some(winit::window::Fullscreen::Borderless(None)));
            }
            Action::ToggleFly => self.toggle_fly(),
            Action::ToggleCollision => {
                self.settings.collision ^= true;
                self.ui.say(if self.settings.collision { "walls stop you" } else { "walking through walls" });
            }
            Action::SetTime(s) => match instant_at(&s, &self.obs, &self.model) {
                Ok(jd) => {
                    self.clock.set(jd);
                    self.ui.time_error = None;
                }
                Err(e) => self.ui.time_error = Some(format!("{e:#}")),
            },
            Action::Jump(j, forward) => {
                self.last_jump = j;
                let opts = EventOptions { atmosphere: self.model.atmosphere(), delta_t: self.model.delta_t() };
                // Over the landscape's and terrain's horizon when they are shown.
                let horizon = self.site.light_horizon().filter(|_| self.settings.landscape);
                match find_event(&self.obs, self.clock.jd_ut, j, forward, &opts, horizon) {
                    Some(t) => {
                        self.clock.set(t);
                        self.clock.stop();
                    }
                    None => self.ui.say(format!(
                        "no {} {} within 400 days",
                        if forward { "next" } else { "previous" },
                        j.name()
                    )),
                }
            }
            Action::Slower => self.clock.slower(),
            Action::Faster => self.clock.faster(),
            Action::RealTime => self.clock.toggle_real_time(),
            Action::Stop => self.clock.stop(),
            Action::Now => self.clock.now(now_jd_ut()),
            Action::StepDays(d) => self.clock.step_days(d),
            Action::ResetSettings => self.settings = Settings::default(),
            Action::GoToViewpoint(k) => {
                if let Some(label) = self.go_to_viewpoint(k) {
                    self.ui.say(format!("at viewpoint {label}"));
                }
            }
            Action::TogglePickMode => {
                self.lit.pick_mode ^= true;
                self.ui.say(if self.lit.pick_mode {
                    "pick mode: click a surface (I ends it)"
                } else {
                    "pick mode off: dragging turns the view"
                });
            }
            Action::Pick(x, y) => self.pick(x, y),
            Action::ComputeLit => self.compute_lit(),
            Action::SetJd(jd) => {
                self.clock.set(jd);
                self.clock.stop();
            }
            Action::SaveView(label, with_time) => self.save_view(label, with_time),
            Action::GoToUserView(k) => {
                if let Some(label) = self.go_to_user_view(k) {
                    self.ui.say(format!("at your viewpoint {label}"));
                }
            }
            Action::DeleteUserView(k) => {
                if let Err(e) = self.user_views.delete(k) {
                    eprintln!("error: deleting a viewpoint: {e:#}");
                    self.ui.say(format!("deleting failed: {e:#}"));
                }
            }
            Action::RescanScenes => self.scenes.rescan(Some(self.window.clone())),
            Action::LoadScene(name, path) => {
                self.scenes.start(&name, &path, self.clock.jd_ut, Some(self.window.clone()))
            }
        }
        self.egui_repaint = true;
        true
    }

    fn look(&self) -> Look {
        Look {
            normal_maps: self.settings.normal_maps,
            parallax: self.settings.parallax,
            torch: self.settings.torch(),
            culling: true,
        }
    }

    /// Stands at the scene's viewpoint `k`: its grid position on the ground, its eye height and
    /// view (walking; the clock is left alone).
    pub fn go_to_viewpoint(&mut self, k: usize) -> Option<String> {
        let vp = self.sc.viewpoints.get(k)?;
        let feet = self.sc.info.grid_frame().grid_to_world(DVec3::from_array(vp.grid_position));
        self.walker = Walker::new(feet, vp.eye_height, vp.az_alt_fov, self.ground());
        Some(vp.label.clone())
    }

    /// Saves the current view (feet in grid coordinates, eye height, view, and the clock's
    /// instant when `with_time`) among the user's viewpoints.
    fn save_view(&mut self, label: String, with_time: bool) {
        let w = &self.walker;
        let feet = self.sc.info.grid_frame().world_to_grid(w.eye - DVec3::Z * w.eye_height);
        let v = scene::viewpoints::Viewpoint {
            label: label.clone(),
            description: String::new(),
            grid_position: feet.to_array(),
            eye_height: w.eye_height,
            az_alt_fov: [w.azimuth_deg, w.altitude_deg, w.fov_deg],
            jd: with_time.then_some(self.clock.jd_ut),
        };
        match self.user_views.add(v) {
            Ok(()) => self.ui.say(format!("saved the view {label}")),
            Err(e) => {
                eprintln!("error: saving a viewpoint: {e:#}");
                self.ui.say(format!("saving failed: {e:#}"));
            }
        }
    }

    /// Stands at the user's viewpoint `k` exactly as saved: walking when its feet are on the
    /// ground, else flying with the eye where it was; its date and time when it has one.
    pub fn go_to_user_view(&mut self, k: usize) -> Option<String> {
        let vp = self.user_views.views.get(k)?.clone();
        let feet = self.sc.info.grid_frame().grid_to_world(DVec3::from_array(vp.grid_position));
        let mut w = Walker::new(feet, vp.eye_height, vp.az_alt_fov, self.ground());
        let ground_z = (self.ground())(feet.x, feet.y);
        if (feet.z - ground_z).abs() > 0.05 {
            w.fly = true;
            w.eye = feet + DVec3::Z * w.eye_height;
        }
        self.walker = w;
        if let Some(jd) = vp.jd {
            self.clock.set(jd);
            self.clock.stop();
        }
        Some(vp.label)
    }

    /// Draws and presents one frame; false when the user asked to quit.
    pub fn frame(&mut self) -> Result<bool> {
        let now = Instant::now();
        let dt = (now - self.last_frame).as_secs_f64();
        self.last_frame = now;
        self.frame_ms = if self.frame_ms == 0.0 { dt * 1e3 } else { 0.9 * self.frame_ms + 0.1 * dt * 1e3 };
        if let Some(b) = &mut self.bench {
            b.drive(&mut self.keys, now);
        }
        let steps = self.keys.take(now);
        // Time faster than real time moves the shadows: drawn like a walk (reduced where slow).
        let moving =
            steps.any() || self.keys.any_down() || std::mem::take(&mut self.dragged) || self.clock.rate.abs() > 1.0;
        if let (true, Some(q)) = (moving, self.last_moving) {
            self.dynres.record_moving_frame(q, dt);
        }
        self.dynres.enabled = self.settings.dynamic_resolution;
        let quality = self.dynres.quality(self.uptime_s(), moving);
        self.last_moving = moving.then_some(quality);
        let mut w = self.walker;
        let walls = match (&self.geometry, self.settings.collision) {
            (Some(g), true) => Some(BvhWalls { bvh: g.occluder().bvh(), mesh: &self.sc.mesh }),
            _ => None,
        };
        let speed = speed_factor(self.shift, self.alt);
        w.step_by(&steps, speed, self.ground(), walls.as_ref().map(|w| w as &dyn Walls));
        self.walker = w;
        self.clock.tick(dt);
        if self.clock.jd_ut != self.sky.jd_ut {
            self.sky = sky_at(&self.obs, self.clock.jd_ut, &sky_options(&self.model))?;
            self.gs.set_time(&self.gpu, &self.sc, self.clock.jd_ut);
        }
        self.surface.set_vsync(&self.gpu, self.settings.vsync);
        self.follow_msaa();
        self.poll_jobs();

        // Panels.
        if self.frames == 0 && !self.settings.keys_seen {
            self.ui.hint_until = Some(now + Duration::from_secs(8));
        }
        let status = self.status(quality);
        let raw = self.egui_state.take_egui_input(&self.window);
        let mut actions = Vec::new();
        let (ui_state, settings) = (&mut self.ui, &mut self.settings);
        let mut panels = ui::Panels { lit: &mut self.lit, scenes: &self.scenes };
        let mut out =
            self.egui_ctx.run_ui(raw, |ui| ui::draw(ui, ui_state, settings, &mut panels, &status, &mut actions));
        self.egui_state.handle_platform_output(&self.window, out.platform_output);
        self.egui_repaint = out.viewport_output.get(&egui::ViewportId::ROOT).is_some_and(|v| v.repaint_delay.is_zero());
        let jobs = self.egui_ctx.tessellate(out.shapes, out.pixels_per_point);
        // Texture changes wait for a frame that is drawn.
        self.textures.append(std::mem::take(&mut out.textures_delta));
        let mut keep_going = true;
        for a in actions {
            keep_going &= self.apply(a);
        }
        self.save_settings();

        // The scene, then the panels over it.
        let texture = match self.surface.acquire(&self.instance, &self.gpu)? {
            Acquired::Frame(t) => t,
            Acquired::Skip => return Ok(keep_going),
        };
        self.follow_sky();
        let full = self.surface.size();
        let fs = self.frame_settings_at(quality);
        let reduced = (fs.width, fs.height) != full;
        if !self.sky_uploaded {
            let sky_frame = self.lit_sky.as_ref().and_then(|(_, _, l)| l.sky.as_ref());
            self.renderer.set_sky(&self.gpu, sky_frame);
            self.sky_uploaded = true;
        }
        self.renderer.set_lod(self.settings.lod);
        self.follow_site();
        let projection = self.projection();
        let view = texture.texture.create_view(&wgpu::TextureViewDescriptor::default());
        let lowres = reduced
            .then(|| LowRes::target(&mut self.lowres, &self.gpu, self.surface.config.format, (fs.width, fs.height)));
        let target = lowres.map_or(&view, |l| l.view());
        if projection == Projection::Perspective {
            self.stats = self.renderer.render_into_view(&self.gpu, &self.gs, &self.sc, &fs, target)?;
        } else {
            let p = (projection, self.settings.projection_fov, self.settings.cube_interval_s);
            if let Some(st) = self.cube.draw(&self.gpu, &mut self.renderer, &self.gs, &self.sc, &fs, p, target)? {
                self.stats = st;
            }
        }
        let (device, queue) = (&self.gpu.device, &self.gpu.queue);
        let screen =
            egui_wgpu::ScreenDescriptor { size_in_pixels: [full.0, full.1], pixels_per_point: out.pixels_per_point };
        for (id, deltas) in self.textures.set.drain() {
            for delta in &deltas {
                self.egui_renderer.update_texture(device, queue, id, delta);
            }
        }
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("egui") });
        if let Some(l) = lowres {
            l.upscale(&self.gpu, &mut encoder, &view);
        }
        let mut buffers = self.egui_renderer.update_buffers(device, queue, &mut encoder, &jobs, &screen);
        {
            let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store },
                })],
                ..Default::default()
            });
            self.egui_renderer.render(&mut pass.forget_lifetime(), &jobs, &screen);
        }
        buffers.push(encoder.finish());
        queue.submit(buffers);
        for id in self.textures.free.drain() {
            self.egui_renderer.free_texture(&id);
        }
        self.window.pre_present_notify();
        self.gpu.queue.present(texture);
        self.surface.after_present(&self.gpu);
        if let Some(b) = &mut self.bench {
            b.presented(Instant::now(), quality, moving, (fs.width, fs.height));
        }
        self.frames += 1;
        if self.first_frame.is_none() {
            let t = Instant::now();
            self.first_frame = Some(t);
            eprintln!("first frame after {:.0} ms", (t - self.started).as_secs_f64() * 1e3);
        }
        Ok(keep_going)
    }

    /// Frames per second since the first frame.
    pub fn fps(&self) -> Option<f64> {
        let t = self.first_frame?.elapsed().as_secs_f64();
        (self.frames > 1 && t > 0.0).then(|| (self.frames - 1) as f64 / t)
    }

    /// The adapter as the terminal says it.
    pub fn adapter_name(&self) -> String {
        self.gpu.summary.to_string()
    }

    /// Seconds since the command started.
    pub fn uptime_s(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }
}

/// The user's viewpoints of scene `id`; problems go to the terminal.
fn user_views_of(id: &str) -> UserViews {
    let (u, warnings) = UserViews::for_scene(id);
    for w in warnings {
        eprintln!("warning: {w}");
    }
    u
}

/// Builds the ray caster of `sc` at `jd_ut` in the background (None, with a message, if no
/// thread could be started).
fn geometry_job(sc: &Arc<Scene>, jd_ut: f64, window: &Arc<Window>) -> Option<Background<Geometry>> {
    let s = sc.clone();
    Background::spawn("ray caster", Some(window.clone()), move || Geometry::from_scene(&s, jd_ut))
        .map_err(|e| eprintln!("warning: {e:#}; picking is off"))
        .ok()
}

/// The sky options of the model arguments.
fn sky_options(m: &ModelArgs) -> SkyOptions {
    SkyOptions { atmosphere: m.atmosphere(), delta_t: m.delta_t() }
}

impl Drop for Viewer {
    fn drop(&mut self) {
        // egui texture changes never drawn are dropped on purpose at exit.
        self.textures.clear();
    }
}
