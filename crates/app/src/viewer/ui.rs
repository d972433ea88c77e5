//! The viewer's egui panels: the status line, the time panel (F5), the render settings (F4),
//! the help (F1) and the debug overlay (F3). Panels only read the state and write actions;
//! the event loop carries them out.

use super::clock::Jump;
use super::keys::Navigation;
use super::lit::LitState;
use super::lit_panel;
use super::scenes::{self, SceneLoader};
use super::settings::Settings;
use render::offscreen::FrameStats;
use render::shadow::ShadowFilter;

/// What a key or a panel asks the viewer to do.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// Ctrl+Q, the window's close button: quit.
    Quit,
    /// Escape: close the topmost panel; with none open, quit on a second press.
    Escape,
    /// F12, Ctrl+S: write a PNG of the scene.
    Screenshot,
    /// F11.
    ToggleFullscreen,
    /// F: fly or walk.
    ToggleFly,
    /// C: walls stop the walker, or not.
    ToggleCollision,
    /// Set the time from a typed string (CONVENTIONS.md formats).
    SetTime(String),
    /// Jump to the previous (false) or next (true) event.
    Jump(Jump, bool),
    /// J.
    Slower,
    /// L.
    Faster,
    /// K.
    RealTime,
    /// 7.
    Stop,
    /// 8.
    Now,
    /// `-`, `=`, `[`, `]`: move by days.
    StepDays(f64),
    /// "Reset to defaults" in the settings panel.
    ResetSettings,
    /// Go to the scene's viewpoint with this index (viewpoints.ini order).
    GoToViewpoint(usize),
    /// I: switch the pick mode (a click picks a target instead of turning the view).
    TogglePickMode,
    /// Pick the surface under this window pixel (physical pixels from the top-left corner) as
    /// the light panel's target.
    Pick(f64, f64),
    /// Start the light analysis of the picked target.
    ComputeLit,
    /// Set the clock to this Julian date (UT) and stop it.
    SetJd(f64),
    /// List the scenes of the search path again.
    RescanScenes,
    /// Load the scene (name, path or `builtin:ID`) in the background.
    LoadScene(String, String),
    /// Save the current view under this label among the user's viewpoints, with the clock's
    /// date and time when the flag is set.
    SaveView(String, bool),
    /// Go to the user's viewpoint with this index.
    GoToUserView(usize),
    /// Delete the user's viewpoint with this index.
    DeleteUserView(usize),
}

/// Which panels are open and what is being typed.
#[derive(Debug, Default)]
pub struct UiState {
    /// F1.
    pub help: bool,
    /// F5.
    pub time: bool,
    /// F4.
    pub settings: bool,
    /// F6.
    pub viewpoints: bool,
    /// F7: "When is this lit?".
    pub lit: bool,
    /// F8: the scenes.
    pub scenes: bool,
    /// The label of the view to save (F6).
    pub view_label: String,
    /// Save the view with the clock's date and time.
    pub view_with_time: bool,
    /// The time being typed.
    pub time_entry: String,
    /// Why the last typed time was refused.
    pub time_error: Option<String>,
    /// A passing message (a screenshot written, an event not found) and when it goes.
    pub message: Option<(String, std::time::Instant)>,
    /// Until when the start hint "F1: keys" is shown.
    pub hint_until: Option<std::time::Instant>,
}

/// The panels Escape closes, each an egui window with its own id.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Panel {
    /// F1.
    Help,
    /// F5.
    Time,
    /// F4.
    Settings,
    /// F6.
    Viewpoints,
    /// F7.
    Lit,
    /// F8.
    Scenes,
}

impl Panel {
    /// Every panel.
    pub const ALL: [Panel; 6] =
        [Panel::Help, Panel::Time, Panel::Settings, Panel::Viewpoints, Panel::Lit, Panel::Scenes];

    /// The id of its egui window (and layer).
    pub fn id(self) -> egui::Id {
        egui::Id::unique(("scenery3d panel", self as u8))
    }
}

/// Of the `open` panels, the one egui shows on top (a panel opened since the last frame,
/// not yet in egui's order, counts as the top one).
pub fn topmost(ctx: &egui::Context, open: &[Panel]) -> Option<Panel> {
    let order: Vec<egui::Id> = ctx.memory(|m| m.layer_ids().map(|l| l.id).collect());
    open.iter().copied().max_by_key(|p| order.iter().position(|id| *id == p.id()).unwrap_or(usize::MAX))
}

impl UiState {
    /// Shows `text` in the status line for a few seconds.
    pub fn say(&mut self, text: impl Into<String>) {
        self.say_for(text, 5.0);
    }

    /// Shows `text` in the status line for `seconds`.
    pub fn say_for(&mut self, text: impl Into<String>, seconds: f64) {
        let d = std::time::Duration::from_secs_f64(seconds.clamp(0.0, 3600.0));
        self.message = Some((text.into(), std::time::Instant::now() + d));
    }

    /// Whether panel `p` is open.
    pub fn is_open(&self, p: Panel) -> bool {
        match p {
            Panel::Help => self.help,
            Panel::Time => self.time,
            Panel::Settings => self.settings,
            Panel::Viewpoints => self.viewpoints,
            Panel::Lit => self.lit,
            Panel::Scenes => self.scenes,
        }
    }

    /// Closes panel `p`.
    pub fn close(&mut self, p: Panel) {
        *match p {
            Panel::Help => &mut self.help,
            Panel::Time => &mut self.time,
            Panel::Settings => &mut self.settings,
            Panel::Viewpoints => &mut self.viewpoints,
            Panel::Lit => &mut self.lit,
            Panel::Scenes => &mut self.scenes,
        } = false;
    }

    /// The open panels.
    pub fn open_panels(&self) -> Vec<Panel> {
        Panel::ALL.into_iter().filter(|p| self.is_open(*p)).collect()
    }
}

/// What the status line and the overlays show, already formatted or in display units.
pub struct Status {
    /// Eye in grid E, N, H, metres.
    pub grid: [f64; 3],
    /// Eye height above the ground, metres.
    pub eye_height: f64,
    /// Flying.
    pub fly: bool,
    /// View azimuth, altitude and FOV, degrees.
    pub view: [f64; 3],
    /// The light source's name, azimuth and altitude (degrees).
    pub light: (String, f64, f64),
    /// ΔT and its 1-σ uncertainty, seconds.
    pub delta_t: (f64, f64),
    /// The instant in UT (ISO 8601) with its scale, calendar and, before 1000 CE, the
    /// historians' year.
    pub utc: String,
    /// The instant in local mean solar time (` LMST`), with the calendar.
    pub lmst: String,
    /// The Julian date, UT.
    pub jd_ut: f64,
    /// The clock's rate, as text.
    pub rate: String,
    /// What the last frame drew.
    pub stats: FrameStats,
    /// Frame time, milliseconds (smoothed), and frames per second.
    pub frame_ms: f64,
    /// The scene's viewpoints (viewpoints.ini): label and description as text.
    pub viewpoints: Vec<(String, String)>,
    /// The local-mean-time offset of the scene, days (longitude / 360°).
    pub lmt_offset_days: f64,
    /// The calendar of the time strings.
    pub calendar: astro::calendar::Calendar,
    /// Where the light panel's target is drawn, window physical pixels, if it is in view.
    pub marker: Option<[f64; 2]>,
    /// The id of the scene shown.
    pub scene_id: String,
    /// The user's viewpoints of the scene: label and a line about it (date, position).
    pub user_views: Vec<(String, String)>,
    /// Where the user's viewpoints are kept, if anywhere.
    pub user_views_file: Option<String>,
    /// What the status line says about the adapter and the resolution drawn (a software
    /// adapter, a reduced view while moving), if anything.
    pub render_note: Option<String>,
}

#[cfg(test)]
impl Status {
    /// A status line's worth of plausible values (2000-01-01 12:00 UT, two viewpoints of the
    /// scene, none of the user's, no data folder), for the panel tests.
    pub fn example() -> Status {
        Status {
            grid: [100.0, 200.0, 150.0],
            eye_height: 1.7,
            fly: false,
            view: [90.0, 5.0, 60.0],
            light: ("Sun".into(), 180.0, 20.0),
            delta_t: (63.8, 0.1),
            utc: "2000-01-01T12:00:00Z UTC, Gregorian calendar".into(),
            lmst: "2000-01-01 13:00:00 LMST, Gregorian calendar".into(),
            jd_ut: 2451545.0,
            rate: "real time".into(),
            stats: FrameStats::default(),
            frame_ms: 16.7,
            viewpoints: vec![
                ("Entrance".into(), "at the gate, looking in".into()),
                ("Altar".into(), "over the altar, looking east".into()),
            ],
            lmt_offset_days: 1.0 / 24.0,
            calendar: astro::calendar::Calendar::Gregorian,
            marker: None,
            scene_id: "mini".into(),
            user_views: vec![],
            user_views_file: None,
            render_note: None,
        }
    }
}

/// The state of the panels that is not the render settings: edited in place (choices) or read.
pub struct Panels<'a> {
    /// "When is this lit?".
    pub lit: &'a mut LitState,
    /// The scenes list and the load under way.
    pub scenes: &'a SceneLoader,
}

/// The keys of both layouts, as the help panel lists them after the layout's own
/// ([`Navigation::keys`](super::keys::Navigation::keys)).
pub const KEYS: &[(&str, &str)] = &[
    ("drag with the left button", "look around"),
    ("mouse wheel", "field of view"),
    ("Shift / Alt / both", "walk ×10 / ×5 / ×50"),
    ("F", "fly (leave the ground) / walk"),
    ("C", "walls stop you (collision) on / off"),
    ("J / K / L", "time slower (into reverse) / real time or stop / faster"),
    ("7 / 8", "stop time / now"),
    ("- / =   [ / ]", "one day back / on, one week back / on"),
    (", / .", "previous / next event of the kind last jumped to (first: sunrise)"),
    ("T", "torch on / off"),
    ("G", "landscape, terrain and the ground beyond the model on / off"),
    ("I", "pick mode: a click picks the point for \"When is this lit?\""),
    ("Ctrl+click", "pick the point under the pointer (any mode)"),
    ("F1", "this help"),
    ("F3", "debug overlay"),
    ("F4", "render settings"),
    ("F5", "date and time"),
    ("F6", "viewpoints: the scene's and your own (save, go to, delete)"),
    ("F7", "When is this lit? (the picked point's lit intervals, time bar)"),
    ("F8", "scenes: choose one to load"),
    ("F11", "fullscreen"),
    ("F12 or Ctrl+S", "screenshot (PNG in $XDG_PICTURES_DIR, else the current folder)"),
    ("Escape", "close the topmost panel; with none open, press twice to quit"),
    ("Ctrl+Q", "quit at once"),
];

/// Draws every panel into `ui` and adds what the user asked for to `actions`; the render
/// settings are edited in place.
pub fn draw(
    ui: &mut egui::Ui,
    st: &mut UiState,
    s: &mut Settings,
    p: &mut Panels,
    status: &Status,
    actions: &mut Vec<Action>,
) {
    let lit = &mut *p.lit;
    status_line(ui, st, status);
    if st.hint_until.is_some_and(|t| std::time::Instant::now() < t) {
        start_hint(ui.ctx());
    }
    if lit.time_bar {
        lit_panel::time_bar(ui, lit, status, actions);
    }
    let ctx = ui.ctx().clone();
    lit_panel::marker(&ctx, status.marker, lit.current().and_then(|r| super::lit::lit_at(r, status.jd_ut)));
    if st.lit {
        let mut open = true;
        egui::Window::new("When is this lit?")
            .id(Panel::Lit.id())
            .open(&mut open)
            .default_pos([700.0, 10.0])
            .resizable(false)
            .show(&ctx, |ui| lit_panel::lit_panel(ui, lit, status, actions));
        st.lit &= open;
    }
    if st.scenes {
        let mut open = true;
        let mut choose = None;
        egui::Window::new("Scenes")
            .id(Panel::Scenes.id())
            .open(&mut open)
            .default_pos([700.0, 330.0])
            .default_width(360.0)
            .show(&ctx, |ui| {
                if scenes::scenes_panel(ui, p.scenes, &status.scene_id, &mut choose) {
                    actions.push(Action::RescanScenes);
                }
            });
        if let Some((name, path)) = choose {
            actions.push(Action::LoadScene(name, path));
        }
        st.scenes &= open;
    }
    if st.time {
        let mut open = true;
        egui::Window::new("Date and time")
            .id(Panel::Time.id())
            .open(&mut open)
            .default_pos([10.0, 10.0])
            .resizable(false)
            .show(&ctx, |ui| time_panel(ui, st, status, actions));
        st.time &= open;
    }
    if st.settings {
        let mut open = true;
        egui::Window::new("Render settings")
            .id(Panel::Settings.id())
            .open(&mut open)
            .default_pos([10.0, 330.0])
            .resizable(false)
            .show(&ctx, |ui| settings_panel(ui, s, actions));
        st.settings &= open;
    }
    if st.viewpoints {
        let mut open = true;
        egui::Window::new("Viewpoints")
            .id(Panel::Viewpoints.id())
            .open(&mut open)
            .default_pos([380.0, 330.0])
            .resizable(false)
            .show(&ctx, |ui| {
                ui.strong("The scene's");
                if status.viewpoints.is_empty() {
                    ui.label("This scene has no viewpoints.ini.");
                }
                for (k, (label, text)) in status.viewpoints.iter().enumerate() {
                    if ui.button(format!("{} {label}", k + 1)).on_hover_text(text.as_str()).clicked() {
                        actions.push(Action::GoToViewpoint(k));
                    }
                }
                ui.separator();
                user_views_panel(ui, st, status, actions);
            });
        st.viewpoints &= open;
    }
    if st.help {
        let mut open = true;
        egui::Window::new("Keys")
            .id(Panel::Help.id())
            .open(&mut open)
            .default_pos([380.0, 10.0])
            .resizable(false)
            .show(&ctx, |ui| help_panel(ui, s.navigation()));
        st.help &= open;
    }
    if s.debug_overlay {
        egui::Area::new(egui::Id::unique("scenery3d debug overlay")).anchor(egui::Align2::RIGHT_TOP, [-8.0, 8.0]).show(
            &ctx,
            |ui| {
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    let f = &status.stats;
                    ui.monospace(format!(
                        "frame    {:7.1} ms ({:.1} fps)",
                        status.frame_ms,
                        1000.0 / status.frame_ms.max(1e-3)
                    ));
                    ui.monospace(format!("triangles {:>10}", f.triangles));
                    ui.monospace(format!("groups   {} drawn, {} culled", f.groups_drawn, f.groups_culled));
                    ui.monospace(format!(
                        "shadows  {} splits, {} casters drawn, {} culled, {} triangles",
                        f.shadow.splits, f.shadow.casters_drawn, f.shadow.casters_culled, f.shadow.triangles
                    ));
                });
            },
        );
    }
}

/// The keys: the layout's walking keys and the common ones in one table, then the other
/// layout's; scrolled when the window is shorter than the list.
fn help_panel(ui: &mut egui::Ui, nav: Navigation) {
    let name = |n: Navigation| match n {
        Navigation::Stellarium => "Stellarium's",
        Navigation::Wasd => "WASD",
    };
    let rows = |ui: &mut egui::Ui, keys: &[(&str, &str)]| {
        for (k, what) in keys {
            ui.monospace(*k);
            ui.label(*what);
            ui.end_row();
        }
    };
    let other = if nav == Navigation::Stellarium { Navigation::Wasd } else { Navigation::Stellarium };
    let height = (ui.ctx().content_rect().height() - 120.0).max(200.0);
    egui::ScrollArea::vertical().max_height(height).show(ui, |ui| {
        ui.strong(format!("Walking: {} layout (F4 switches)", name(nav)));
        egui::Grid::new("keys").num_columns(2).striped(true).show(ui, |ui| {
            rows(ui, nav.keys());
            rows(ui, KEYS);
        });
        ui.separator();
        ui.strong(format!("The {} layout instead", name(other)));
        egui::Grid::new("other layout keys").num_columns(2).striped(true).show(ui, |ui| rows(ui, other.keys()));
    });
}

/// The start hint: "F1: keys" in large type at the top of the view.
fn start_hint(ctx: &egui::Context) {
    egui::Area::new(egui::Id::unique("scenery3d start hint"))
        .anchor(egui::Align2::CENTER_TOP, [0.0, 24.0])
        .interactable(false)
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.label(egui::RichText::new("F1: keys").size(28.0).strong());
            });
        });
}

fn user_views_panel(ui: &mut egui::Ui, st: &mut UiState, status: &Status, actions: &mut Vec<Action>) {
    ui.strong("Yours");
    if status.user_views.is_empty() {
        ui.label("None saved yet.");
    }
    for (k, (label, about)) in status.user_views.iter().enumerate() {
        ui.horizontal(|ui| {
            if ui.button(label.as_str()).on_hover_text(about.as_str()).clicked() {
                actions.push(Action::GoToUserView(k));
            }
            if ui.small_button("delete").on_hover_text("remove it from your viewpoints").clicked() {
                actions.push(Action::DeleteUserView(k));
            }
        });
    }
    ui.horizontal(|ui| {
        ui.add(egui::TextEdit::singleline(&mut st.view_label).hint_text("name of this view").desired_width(160.0));
        ui.checkbox(&mut st.view_with_time, "with date and time");
    });
    let save = ui.add_enabled(status.user_views_file.is_some(), egui::Button::new("Save the current view"));
    let save = match &status.user_views_file {
        Some(f) => save.on_hover_text(format!("into {f}")),
        None => save.on_disabled_hover_text("no data folder: set XDG_DATA_HOME or HOME"),
    };
    if save.clicked() {
        let label = if st.view_label.trim().is_empty() {
            format!("View {}", status.user_views.len() + 1)
        } else {
            st.view_label.trim().to_string()
        };
        actions.push(Action::SaveView(label, st.view_with_time));
        st.view_label.clear();
    }
}

fn status_line(ui: &mut egui::Ui, st: &mut UiState, s: &Status) {
    egui::Panel::bottom("status").resizable(false).show(ui, |ui| {
        ui.horizontal_wrapped(|ui| {
            let [e, n, h] = s.grid;
            ui.monospace(format!(
                "E {e:.2} N {n:.2} H {h:.2} m  eye {:.2} m{}",
                s.eye_height,
                if s.fly { " (flying)" } else { "" }
            ));
            ui.separator();
            let [az, alt, fov] = s.view;
            ui.monospace(format!("az {az:.1}° alt {alt:.1}° fov {fov:.1}°"));
            ui.separator();
            let (name, laz, lalt) = &s.light;
            ui.monospace(format!("{name} az {laz:.2}° alt {lalt:.2}°"));
            ui.separator();
            ui.monospace(format!("{}  ΔT {:.0} ± {:.0} s  {}", s.utc, s.delta_t.0, s.delta_t.1, s.rate));
            if let Some(note) = &s.render_note {
                ui.separator();
                ui.monospace(note.as_str());
            }
            if let Some((m, until)) = &st.message {
                if std::time::Instant::now() < *until {
                    ui.separator();
                    ui.label(m.as_str());
                }
            }
        });
    });
}

fn time_panel(ui: &mut egui::Ui, st: &mut UiState, s: &Status, actions: &mut Vec<Action>) {
    egui::Grid::new("time").num_columns(2).show(ui, |ui| {
        ui.label("time");
        ui.monospace(&s.utc);
        ui.end_row();
        ui.label("local mean time");
        ui.monospace(&s.lmst);
        ui.end_row();
        ui.label("JD (UT)");
        ui.monospace(format!("{:.6}", s.jd_ut));
        ui.end_row();
        ui.label("ΔT");
        ui.monospace(format!("{:.1} s ± {:.1} s (1σ)", s.delta_t.0, s.delta_t.1));
        ui.end_row();
        ui.label("rate");
        ui.monospace(&s.rate);
        ui.end_row();
    });
    ui.horizontal(|ui| {
        for (label, a, tip) in [
            ("<< J", Action::Slower, "slower, into reverse"),
            ("> K", Action::RealTime, "real time / stop"),
            (">> L", Action::Faster, "faster"),
            ("stop 7", Action::Stop, "stop"),
            ("now 8", Action::Now, "the present moment"),
        ] {
            if ui.button(label).on_hover_text(tip).clicked() {
                actions.push(a);
            }
        }
    });
    ui.separator();
    ui.label("Go to (ISO 8601 UT, ±HH:MM, or … LMST / LAST; astronomical years):");
    ui.horizontal(|ui| {
        let edit = ui.add(
            egui::TextEdit::singleline(&mut st.time_entry).hint_text("-4899-12-21T07:45:00Z").desired_width(220.0),
        );
        let enter = edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if ui.button("Set").clicked() || enter {
            actions.push(Action::SetTime(st.time_entry.clone()));
        }
    });
    if let Some(e) = &st.time_error {
        ui.colored_label(egui::Color32::LIGHT_RED, e.as_str());
    }
    ui.separator();
    egui::Grid::new("jumps").num_columns(3).show(ui, |ui| {
        for j in Jump::ALL {
            if ui.button("< previous").clicked() {
                actions.push(Action::Jump(j, false));
            }
            ui.label(j.name());
            if ui.button("next >").clicked() {
                actions.push(Action::Jump(j, true));
            }
            ui.end_row();
        }
    });
}

fn settings_panel(ui: &mut egui::Ui, s: &mut Settings, actions: &mut Vec<Action>) {
    ui.checkbox(&mut s.shadows, "shadows");
    ui.add_enabled_ui(s.shadows, |ui| {
        ui.add(egui::Slider::new(&mut s.splits, 1..=4).text("splits"));
        egui::ComboBox::from_label("map size").selected_text(s.map_size.to_string()).show_ui(ui, |ui| {
            for size in [256u32, 512, 1024, 2048, 4096, 8192] {
                ui.selectable_value(&mut s.map_size, size, size.to_string());
            }
        });
        egui::ComboBox::from_label("filter (pcss: soft, from the light's size)")
            .selected_text(s.filter.clone())
            .show_ui(ui, |ui| {
                for (name, _) in ShadowFilter::ALL {
                    ui.selectable_value(&mut s.filter, name.to_string(), name);
                }
            });
    });
    let mut physical = s.sky == "atmosphere";
    if ui.checkbox(&mut physical, "physical sky (atmosphere, stars; off: Stellarium's light model)").changed() {
        s.sky = if physical { "atmosphere" } else { "stellarium" }.into();
    }
    ui.add_enabled(
        physical,
        egui::Slider::new(&mut s.exposure_compensation_ev, -6.0..=6.0)
            .step_by(0.5)
            .text("exposure compensation, stops"),
    );
    egui::ComboBox::from_label("projection").selected_text(s.projection.clone()).show_ui(ui, |ui| {
        for (name, _) in render::projection::Projection::ALL {
            ui.selectable_value(&mut s.projection, name.to_string(), name);
        }
    });
    if s.projection != "perspective" {
        ui.add_enabled(
            matches!(s.projection.as_str(), "fisheye" | "stereographic" | "cylindrical"),
            egui::Slider::new(&mut s.projection_fov, 90.0..=360.0).text("projection FOV, °"),
        );
        ui.add(egui::Slider::new(&mut s.cube_interval_s, 0.0..=10.0).text("cube redraw while time runs, s"));
    }
    ui.checkbox(&mut s.normal_maps, "normal mapping");
    ui.checkbox(&mut s.parallax, "parallax mapping");
    ui.checkbox(&mut s.torch, "torch (T)");
    ui.checkbox(&mut s.landscape, "landscape, terrain and ground to the horizon (G)");
    ui.add_enabled_ui(s.torch, |ui| {
        ui.add(egui::Slider::new(&mut s.torch_brightness, 0.0..=2.0).text("strength"));
        ui.add(egui::Slider::new(&mut s.torch_range, 0.5..=50.0).logarithmic(true).text("range, m"));
    });
    egui::ComboBox::from_label("anti-aliasing (MSAA)").selected_text(format!("{}×", s.msaa)).show_ui(ui, |ui| {
        ui.selectable_value(&mut s.msaa, 1, "1× (off)");
        ui.selectable_value(&mut s.msaa, 4, "4×");
    });
    ui.checkbox(&mut s.collision, "walls stop you (C)");
    egui::ComboBox::from_label("keys").selected_text(s.navigation().name()).show_ui(ui, |ui| {
        for (_, name, what) in Navigation::ALL {
            ui.selectable_value(&mut s.navigation, name.to_string(), what);
        }
    });
    ui.checkbox(&mut s.dynamic_resolution, "lower resolution while moving when frames are slow");
    ui.checkbox(&mut s.vsync, "vsync");
    ui.checkbox(&mut s.debug_overlay, "debug overlay (F3)");
    ui.checkbox(&mut s.lod, "levels of detail (far parts of large scans coarser)");
    if ui.button("Reset to defaults").clicked() {
        actions.push(Action::ResetSettings);
    }
}
