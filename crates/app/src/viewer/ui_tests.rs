//! The panels driven the way a user drives them: through egui's accessibility tree
//! (egui_kittest), finding widgets by their labels, clicking and typing, then looking at the
//! settings edited in place and the actions written.

use super::keys::Navigation;
use super::lit::{LitQuery, LitState, LitTarget};
use super::pick::Picked;
use super::scenes::{SceneCard, SceneLoader};
use super::settings::Settings;
use super::ui::{self, Action, Panels, Status, UiState, KEYS};
use analysis::{Illumination, LitInterval, TargetCheck};
use astro::ephem::Body;
use egui::accesskit::Role;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use egui_kittest::Harness;
use glam::DVec3;

/// Everything `ui::draw` reads and writes, as the viewer holds it.
struct Viewer {
    ui: UiState,
    settings: Settings,
    lit: LitState,
    scenes: SceneLoader,
    status: Status,
    actions: Vec<Action>,
}

impl Viewer {
    fn new() -> Viewer {
        Viewer {
            ui: UiState::default(),
            settings: Settings::default(),
            lit: LitState::default(),
            scenes: SceneLoader::default(),
            status: Status::example(),
            actions: Vec::new(),
        }
    }

    fn draw(&mut self, ui: &mut egui::Ui) {
        let mut p = Panels { lit: &mut self.lit, scenes: &self.scenes };
        ui::draw(ui, &mut self.ui, &mut self.settings, &mut p, &self.status, &mut self.actions);
    }

    /// The actions written so far, emptied.
    fn take(&mut self) -> Vec<Action> {
        std::mem::take(&mut self.actions)
    }
}

/// A window-sized harness around the viewer's panels; `open` opens the panels under test.
fn harness<'a>(open: impl FnOnce(&mut Viewer)) -> Harness<'a, Viewer> {
    let mut v = Viewer::new();
    open(&mut v);
    Harness::builder().with_size([1400.0, 1000.0]).build_ui_state(|ui, v: &mut Viewer| v.draw(ui), v)
}

/// The text of every label node (egui keeps a label's text in its value), in tree order.
fn texts(h: &Harness<'_, Viewer>) -> Vec<String> {
    h.get_all_by_role(Role::Label).filter_map(|n| n.value()).collect()
}

// --- Render settings (F4) -------------------------------------------------------------

#[test]
fn settings_shadows_checkbox_turns_shadows_off_and_on() {
    let mut h = harness(|v| v.ui.settings = true);
    assert!(h.state().settings.shadows);
    h.get_by_label("shadows").click();
    h.run();
    assert!(!h.state().settings.shadows, "one click on \"shadows\" turns them off");
    h.get_by_label("shadows").click();
    h.run();
    assert!(h.state().settings.shadows, "a second click turns them on again");
    assert_eq!(h.state().settings, Settings::default(), "nothing else changed");
    assert!(h.state_mut().take().is_empty(), "checkboxes edit in place, no actions");
}

#[test]
fn settings_filter_combo_box_sets_the_shadow_filter() {
    let mut h = harness(|v| v.ui.settings = true);
    assert_eq!(h.state().settings.filter, "pcss");
    h.get_by_label("filter (pcss: soft, from the light's size)").click();
    h.run();
    h.get_by_label("poisson16").click();
    h.run();
    assert_eq!(h.state().settings.filter, "poisson16");
    // Every filter the renderer knows is offered, and each can be chosen.
    for (name, _) in render::shadow::ShadowFilter::ALL {
        h.get_by_label("filter (pcss: soft, from the light's size)").click();
        h.run();
        h.get_by_label(name).click();
        h.run();
        assert_eq!(h.state().settings.filter, name);
    }
}

#[test]
fn settings_without_shadows_their_controls_are_disabled() {
    let mut h = harness(|v| {
        v.ui.settings = true;
        v.settings.shadows = false;
    });
    let combo = h.get_by_label("filter (pcss: soft, from the light's size)");
    assert!(combo.accesskit_node().is_disabled(), "the filter is greyed out without shadows");
    combo.click();
    h.run();
    assert!(h.query_by_label("poisson16").is_none(), "a disabled combo box does not open");
    assert_eq!(h.state().settings.filter, "pcss");
}

#[test]
fn settings_map_size_combo_and_msaa_choice() {
    let mut h = harness(|v| v.ui.settings = true);
    h.get_by_label("map size").click();
    h.run();
    h.get_by_label("4096").click();
    h.run();
    assert_eq!(h.state().settings.map_size, 4096);
    h.get_by_label("anti-aliasing (MSAA)").click();
    h.run();
    h.get_by_label("4×").click();
    h.run();
    assert_eq!(h.state().settings.msaa, 4);
}

#[test]
fn settings_physical_sky_checkbox_switches_atmosphere_and_stellarium() {
    const SKY: &str = "physical sky (atmosphere, stars; off: Stellarium's light model)";
    let mut h = harness(|v| v.ui.settings = true);
    assert_eq!(h.state().settings.sky, "atmosphere");
    h.get_by_label(SKY).click();
    h.run();
    assert_eq!(h.state().settings.sky, "stellarium");
    h.get_by_label(SKY).click();
    h.run();
    assert_eq!(h.state().settings.sky, "atmosphere");

    // A settings file with Stellarium's model shows the box unticked.
    let h = harness(|v| {
        v.ui.settings = true;
        v.settings.sky = "stellarium".into();
    });
    let ticked = h.get_by_label(SKY).accesskit_node().toggled();
    assert_eq!(ticked, Some(egui::accesskit::Toggled::False));
}

#[test]
fn settings_reset_button_asks_for_the_defaults() {
    let mut h = harness(|v| {
        v.ui.settings = true;
        v.settings.torch = true;
        v.settings.splits = 2;
    });
    h.get_by_label("Reset to defaults").click();
    h.run();
    // The panel asks; the event loop resets (state.rs: `self.settings = Settings::default()`).
    assert_eq!(h.state_mut().take(), vec![Action::ResetSettings]);
    assert!(h.state().settings.torch, "the panel itself leaves the settings to the event loop");
}

#[test]
fn settings_torch_checkbox_enables_its_sliders() {
    let mut h = harness(|v| v.ui.settings = true);
    let strength =
        |h: &Harness<'_, Viewer>| h.get_by_role_and_label(Role::Slider, "strength").accesskit_node().is_disabled();
    assert!(strength(&h), "torch off: its strength is greyed out");
    h.get_by_label("torch (T)").click();
    h.run();
    assert!(h.state().settings.torch);
    assert!(!strength(&h));
    // The slider takes a value as a screen reader sets it.
    h.get_by_role_and_label(Role::Slider, "strength").set_value_accesskit(1.5);
    h.run();
    assert!((h.state().settings.torch_brightness - 1.5).abs() < 1e-6, "{}", h.state().settings.torch_brightness);
}

#[test]
fn the_debug_overlay_shows_the_frame_statistics() {
    let mut h = harness(|v| {
        v.ui.settings = true;
        v.status.stats.triangles = 123_456;
    });
    assert!(!texts(&h).iter().any(|t| t.contains("123456")), "overlay off: no statistics");
    h.get_by_label("debug overlay (F3)").click();
    h.run();
    assert!(h.state().settings.debug_overlay);
    assert!(texts(&h).iter().any(|t| t.starts_with("triangles") && t.contains("123456")), "{:?}", texts(&h));
}

// --- Date and time (F5) ---------------------------------------------------------------

fn time_entry<'t>(h: &'t Harness<'_, Viewer>) -> egui_kittest::Node<'t> {
    h.get_by_role(Role::TextInput)
}

#[test]
fn time_typed_and_enter_sets_the_time() {
    let mut h = harness(|v| v.ui.time = true);
    time_entry(&h).click();
    h.run();
    time_entry(&h).type_text("-4899-12-21T07:45:00Z");
    h.run();
    assert!(h.state_mut().take().is_empty(), "typing alone sets nothing");
    h.key_press(egui::Key::Enter);
    h.run();
    assert_eq!(h.state_mut().take(), vec![Action::SetTime("-4899-12-21T07:45:00Z".into())]);
    assert_eq!(h.state().ui.time_entry, "-4899-12-21T07:45:00Z", "the entry keeps the text");
}

#[test]
fn time_set_button_sends_the_entry() {
    let mut h = harness(|v| {
        v.ui.time = true;
        v.ui.time_entry = "2000-01-01 12:00 LMST".into();
    });
    h.get_by_label("Set").click();
    h.run();
    assert_eq!(h.state_mut().take(), vec![Action::SetTime("2000-01-01 12:00 LMST".into())]);
}

#[test]
fn time_malformed_entry_shows_an_error_naming_the_value() {
    let mut h = harness(|v| v.ui.time = true);
    time_entry(&h).click();
    h.run();
    time_entry(&h).type_text("2000-13-45");
    h.key_press(egui::Key::Enter);
    h.run();
    let typed = match h.state_mut().take().as_slice() {
        [Action::SetTime(s)] => s.clone(),
        a => panic!("expected one SetTime, got {a:?}"),
    };
    // What the event loop does with it (state.rs, Action::SetTime).
    let obs = astro::topocentric::Observer { lat: 0.9, lon: 0.2, height_m: 100.0 };
    let model = crate::place::ModelArgs {
        calendar: crate::place::CalendarArg::Standard,
        delta_t: None,
        pressure: 1010.0,
        temperature: 10.0,
        no_refraction: false,
    };
    let e = crate::place::instant_at(&typed, &obs, &model).expect_err("month 13 is refused");
    h.state_mut().ui.time_error = Some(format!("{e:#}"));
    h.run();
    let shown = texts(&h);
    assert!(shown.iter().any(|t| t.contains("2000-13-45")), "the error names the value: {shown:?}");
}

#[test]
fn time_buttons_and_jumps_write_their_actions() {
    let mut h = harness(|v| v.ui.time = true);
    for (label, a) in [
        ("<< J", Action::Slower),
        ("> K", Action::RealTime),
        (">> L", Action::Faster),
        ("stop 7", Action::Stop),
        ("now 8", Action::Now),
    ] {
        h.get_by_label(label).click();
        h.run();
        assert_eq!(h.state_mut().take(), vec![a], "{label}");
    }
    // The jump rows: one "next >" per event kind, in Jump::ALL order.
    let nexts: Vec<_> = h.get_all_by_label("next >").collect();
    assert_eq!(nexts.len(), super::clock::Jump::ALL.len());
    nexts[1].click();
    h.run();
    assert_eq!(h.state_mut().take(), vec![Action::Jump(super::clock::Jump::ALL[1], true)]);
    h.get_all_by_label("< previous").next().unwrap_or_else(|| panic!("no previous")).click();
    h.run();
    assert_eq!(h.state_mut().take(), vec![Action::Jump(super::clock::Jump::ALL[0], false)]);
}

#[test]
fn time_panel_shows_the_instant() {
    let h = harness(|v| v.ui.time = true);
    let shown = texts(&h);
    for t in [
        "2000-01-01T12:00:00Z UTC, Gregorian calendar",
        "2000-01-01 13:00:00 LMST, Gregorian calendar",
        "2451545.000000",
        "63.8 s ± 0.1 s (1σ)",
    ] {
        assert!(shown.iter().any(|s| s == t), "{t} not in {shown:?}");
    }
}

// --- Keys (F1) ------------------------------------------------------------------------

#[test]
fn help_lists_the_keys_a_stellarium_user_expects() {
    let h = harness(|v| v.ui.help = true);
    for (key, what) in [
        ("F11", "fullscreen"),
        ("F12 or Ctrl+S", "screenshot"),
        ("F1", "this help"),
        ("F4", "render settings"),
        ("F5", "date and time"),
        ("J / K / L", "time slower"),
        ("Escape", "close the topmost panel"),
        ("Ctrl+Q", "quit at once"),
        ("arrow keys", "turn the view"),
    ] {
        let k = h.get_by_label(key).rect();
        let w = h.get_by_label_contains(what).rect();
        assert!(
            (k.center().y - w.center().y).abs() < 4.0 && w.left() > k.right(),
            "{key} and {what} are not on one row: {k:?} {w:?}"
        );
    }
    for both in ["W A S D, Ctrl + arrow keys", "W A S D, arrow keys", "Ctrl + Page Up / Page Down"] {
        assert!(h.query_by_label(both).is_some(), "{both}: each layout's walking keys are listed");
    }
    assert!(h.query_by_label("zoom in / out (field of view)").is_some());
    let window = h.get_by_role_and_label(Role::Window, "Keys");
    let rows = KEYS.len() + Navigation::Stellarium.keys().len() + Navigation::Wasd.keys().len();
    assert_eq!(
        window.get_all_by_role(Role::Label).count(),
        2 * rows + 2,
        "every key of both layouts with its line, and the two headings"
    );
    assert!(h.query_by_label("Walking: Stellarium's layout (F4 switches)").is_some(), "the default layout first");
    assert!(h.query_by_label("The WASD layout instead").is_some());
}

#[test]
fn help_lists_the_chosen_layout_first() {
    let h = harness(|v| {
        v.ui.help = true;
        v.settings.navigation = "wasd".into();
    });
    assert!(h.query_by_label("Walking: WASD layout (F4 switches)").is_some());
    let first = h.get_by_label("W A S D, arrow keys").rect();
    let other = h.get_by_label("arrow keys").rect();
    assert!(first.top() < other.top(), "the chosen layout's keys above the other's");
}

#[test]
fn settings_keys_combo_switches_the_layout() {
    let mut h = harness(|v| v.ui.settings = true);
    h.get_by_label("keys").click();
    h.run();
    h.get_by_label("WASD: arrows walk, the mouse turns").click();
    h.run();
    assert_eq!(h.state().settings.navigation(), Navigation::Wasd);
}

#[test]
fn escape_closes_the_topmost_panel() {
    // The time panel opened first, the keys after it: the keys are on top.
    let mut h = harness(|v| v.ui.time = true);
    h.state_mut().ui.help = true;
    h.run();
    let open = h.state().ui.open_panels();
    assert_eq!(open, vec![ui::Panel::Help, ui::Panel::Time]);
    assert_eq!(ui::topmost(&h.ctx, &open), Some(ui::Panel::Help), "the panel opened last is on top");
    // A click on the time panel brings it to the front.
    h.get_by_label("local mean time").click();
    h.run();
    assert_eq!(ui::topmost(&h.ctx, &open), Some(ui::Panel::Time), "the clicked panel is on top");
    h.state_mut().ui.close(ui::Panel::Time);
    h.run();
    assert!(h.query_by_label("local mean time").is_none() && h.query_by_label("F11").is_some());
    assert_eq!(ui::topmost(&h.ctx, &h.state().ui.open_panels()), Some(ui::Panel::Help));
}

#[test]
fn start_hint_shows_f1_keys_until_its_time() {
    let mut h = harness(|v| v.ui.hint_until = Some(std::time::Instant::now() + std::time::Duration::from_secs(60)));
    assert!(h.query_by_label("F1: keys").is_some(), "the hint on the first frames");
    h.state_mut().ui.hint_until = Some(std::time::Instant::now());
    h.run();
    assert!(h.query_by_label("F1: keys").is_none(), "gone after its time");
}

#[test]
fn status_line_says_software_adapter_and_resolution() {
    let h = harness(|v| v.status.render_note = Some("software adapter (llvmpipe): 320×180 while moving".into()));
    assert!(texts(&h).iter().any(|t| t == "software adapter (llvmpipe): 320×180 while moving"), "{:?}", texts(&h));
}

#[test]
fn help_window_closes_with_its_cross() {
    let mut h = harness(|v| v.ui.help = true);
    h.get_by_label("Close window").click();
    h.run();
    assert!(!h.state().ui.help);
    assert!(h.query_by_label("F11").is_none());
}

// --- Viewpoints (F6) ------------------------------------------------------------------

#[test]
fn viewpoints_lists_the_scene_s_and_goes_to_the_clicked_one() {
    let mut h = harness(|v| v.ui.viewpoints = true);
    assert!(h.query_by_label("1 Entrance").is_some());
    h.get_by_label("2 Altar").click();
    h.run();
    assert_eq!(h.state_mut().take(), vec![Action::GoToViewpoint(1)]);

    let h = harness(|v| {
        v.ui.viewpoints = true;
        v.status.viewpoints.clear();
    });
    assert!(texts(&h).iter().any(|t| t == "This scene has no viewpoints.ini."));
}

#[test]
fn viewpoints_of_the_user_go_to_delete_and_save() {
    let mut h = harness(|v| {
        v.ui.viewpoints = true;
        v.status.user_views = vec![("Dawn".into(), "at dawn".into()), ("Noon".into(), "at noon".into())];
        v.status.user_views_file = Some("/tmp/views.json".into());
    });
    h.get_by_label("Noon").click();
    h.run();
    assert_eq!(h.state_mut().take(), vec![Action::GoToUserView(1)]);
    let deletes: Vec<_> = h.get_all_by_label("delete").collect();
    assert_eq!(deletes.len(), 2);
    deletes[0].click();
    h.run();
    assert_eq!(h.state_mut().take(), vec![Action::DeleteUserView(0)]);

    h.get_by_role(Role::TextInput).click();
    h.run();
    h.get_by_role(Role::TextInput).type_text("  solstice sunrise ");
    h.run();
    h.get_by_label("with date and time").click();
    h.run();
    h.get_by_label("Save the current view").click();
    h.run();
    assert_eq!(h.state_mut().take(), vec![Action::SaveView("solstice sunrise".into(), true)]);
    assert!(h.state().ui.view_label.is_empty(), "the label field is cleared after saving");

    // Without a label the view gets a number after the ones there are.
    h.get_by_label("with date and time").click();
    h.run();
    h.get_by_label("Save the current view").click();
    h.run();
    assert_eq!(h.state_mut().take(), vec![Action::SaveView("View 3".into(), false)]);
}

#[test]
fn viewpoints_cannot_be_saved_without_a_data_folder() {
    let mut h = harness(|v| v.ui.viewpoints = true);
    assert!(texts(&h).iter().any(|t| t == "None saved yet."));
    let save = h.get_by_label("Save the current view");
    assert!(save.accesskit_node().is_disabled());
    save.click();
    h.run();
    assert!(h.state_mut().take().is_empty(), "a disabled save does nothing");
}

// --- When is this lit? (F7) -----------------------------------------------------------

fn target() -> LitTarget {
    let picked = Picked { world: DVec3::new(1.0, 2.0, 0.5), normal: DVec3::Z, distance: 4.0, triangle: 7 };
    LitTarget { picked, grid: DVec3::new(101.0, 202.0, 150.5) }
}

fn interval(a: f64, b: f64) -> LitInterval {
    LitInterval {
        start_jd_ut: a,
        end_jd_ut: b,
        duration_s: (b - a) * 86_400.0,
        starts_at_span_start: false,
        ends_at_span_end: false,
        start_lit_fraction: 1.0,
        end_lit_fraction: 1.0,
        start_azimuth_deg: 120.0,
        start_altitude_deg: 2.0,
        end_azimuth_deg: 240.0,
        end_altitude_deg: 1.0,
        max_altitude_deg: 30.0,
        max_altitude_jd_ut: a,
        max_altitude_azimuth_deg: 180.0,
        time_uncertainty_s: 0.0,
    }
}

/// A finished analysis of [`target`] for the Sun over the day from 2000-01-01 00:00 LMT with two
/// lit intervals, the second after the example's clock.
fn lit_state() -> LitState {
    let from = 2451544.5 - 1.0 / 24.0;
    let q = LitQuery { target: target(), body: Body::Sun, from_jd_ut: from, days: 1.0 };
    let r = Illumination {
        body: "sun".into(),
        target_world: [1.0, 2.0, 0.5],
        normal_world: Some([0.0, 0.0, 1.0]),
        from_jd_ut: from,
        to_jd_ut: from + 1.0,
        step_s: 60.0,
        intervals: vec![interval(from + 0.30, from + 0.40), interval(from + 0.60, from + 0.70)],
        delta_t_s: 63.8,
        delta_t_sigma_s: 0.1,
        time_uncertainty_s: 0.1,
        target_check: TargetCheck { hits: 0, back_face_hits: 0, outside_bounds: false, inside_geometry: false },
        warnings: vec![],
        samples: 0,
    };
    LitState { target: Some(target()), result: Some((q, r)), ..LitState::default() }
}

#[test]
fn lit_go_button_jumps_to_the_interval_s_start() {
    let mut h = harness(|v| {
        v.ui.lit = true;
        v.lit = lit_state();
    });
    let starts: Vec<f64> =
        h.state().lit.result.as_ref().map_or(vec![], |r| r.1.intervals.iter().map(|i| i.start_jd_ut).collect());
    let gos: Vec<_> = h.get_all_by_label("go").collect();
    assert_eq!(gos.len(), 2, "one go per interval");
    gos[1].click();
    h.run();
    assert_eq!(h.state_mut().take(), vec![Action::SetJd(starts[1])]);
    assert!(texts(&h).iter().any(|t| t.starts_with("2 intervals from 2000-01-01 00:00:00")), "{:?}", texts(&h));
}

#[test]
fn lit_compute_needs_a_target_and_asks_for_the_analysis() {
    let mut h = harness(|v| v.ui.lit = true);
    assert!(h.get_by_label("Compute").accesskit_node().is_disabled(), "nothing picked yet");
    h.get_by_label("Compute").click();
    h.run();
    assert!(h.state_mut().take().is_empty());

    h.state_mut().lit.target = Some(target());
    h.run();
    h.get_by_label("Compute").click();
    h.run();
    assert_eq!(h.state_mut().take(), vec![Action::ComputeLit]);
}

#[test]
fn lit_choosing_another_light_hides_the_sun_s_intervals() {
    let mut h = harness(|v| {
        v.ui.lit = true;
        v.lit = lit_state();
    });
    h.get_by_label("Moon").click();
    h.run();
    assert_eq!(h.state().lit.body, Body::Moon);
    assert!(h.query_by_label("go").is_none(), "the Sun's result is not the Moon's");
    h.get_by_label("7 days").click();
    h.run();
    assert_eq!(h.state().lit.span, 1);
    h.get_by_label_contains("pick mode (I)").click();
    h.run();
    assert!(h.state().lit.pick_mode);
}

#[test]
fn lit_time_bar_click_sets_the_clock_to_the_time_under_the_pointer() {
    let mut h = harness(|v| v.lit = lit_state());
    let day = super::lit::day_start(h.state().status.jd_ut, h.state().status.lmt_offset_days);
    // The bar lies under its caption line, across the window.
    let caption = h.get_by_label_contains("sun on E 101.00 N 202.00 H 150.50").rect();
    let (left, right) = (h.ctx.content_rect().left(), h.ctx.content_rect().right());
    for f in [0.25, 0.75] {
        let x = left + (right - left) * f as f32;
        let at = egui::pos2(x, caption.bottom() + 12.0);
        h.hover_at(at);
        h.event(egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed: true,
            modifiers: egui::Modifiers::NONE,
        });
        h.event(egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed: false,
            modifiers: egui::Modifiers::NONE,
        });
        h.run();
        match h.state_mut().take().as_slice() {
            // The bar is inset by the panel's margins: a few pixels of 1400 off the fraction.
            [Action::SetJd(jd)] => assert!((jd - (day + f)).abs() < 0.01, "{f}: {} of the day", jd - day),
            a => panic!("{f}: expected one SetJd, got {a:?}"),
        }
    }
    assert!(
        texts(&h).iter().any(|t| t.contains("2000-01-01 (LMT, Gregorian calendar)  unlit now")),
        "the day with its calendar: {:?}",
        texts(&h)
    );
}

// --- Scenes (F8) ----------------------------------------------------------------------

fn card(id: &str, name: &str, author: &str) -> SceneCard {
    SceneCard {
        id: id.into(),
        name: name.into(),
        author: author.into(),
        path: format!("/scenes/{id}"),
        description: format!("The {id} scene."),
    }
}

#[test]
fn scenes_lists_the_names_and_loads_the_chosen_one() {
    let mut h = harness(|v| {
        v.ui.scenes = true;
        v.scenes.cards =
            Some(vec![card("mini", "Mini", "Me"), card("goseck", "Goseck circle", "Someone"), card("bare", "", "")]);
    });
    for name in ["Mini", "Goseck circle", "bare"] {
        assert!(h.query_by_label(name).is_some(), "{name} is listed (a scene without a name by its id)");
    }
    assert!(texts(&h).iter().any(|t| t == "by Someone"));
    assert!(texts(&h).iter().any(|t| t == "(shown)"));
    assert!(h.get_by_label("Mini").accesskit_node().is_disabled(), "the scene shown cannot be loaded again");
    h.get_by_label("Goseck circle").click();
    h.run();
    assert_eq!(h.state_mut().take(), vec![Action::LoadScene("Goseck circle".into(), "/scenes/goseck".into())]);
    h.get_by_label("Rescan").click();
    h.run();
    assert_eq!(h.state_mut().take(), vec![Action::RescanScenes]);
}

#[test]
fn scenes_without_any_say_so() {
    let h = harness(|v| {
        v.ui.scenes = true;
        v.scenes.cards = Some(vec![]);
    });
    assert!(texts(&h).iter().any(|t| t == "No scenes found."));
    let h = harness(|v| v.ui.scenes = true);
    assert!(texts(&h).iter().any(|t| t == "looking for scenes…"));
}

#[test]
fn scenes_failed_load_is_shown_with_its_errors() {
    let h = harness(|v| {
        v.ui.scenes = true;
        v.scenes.cards = Some(vec![card("mini", "Mini", "")]);
        v.scenes.failed = Some(("Broken".into(), vec!["scenery3d.ini:3: missing.obj".into()]));
    });
    let shown = texts(&h);
    assert!(shown.iter().any(|t| t.starts_with("Broken could not be loaded")), "{shown:?}");
    assert!(shown.iter().any(|t| t == "scenery3d.ini:3: missing.obj"));
}

// --- Status line ----------------------------------------------------------------------

#[test]
fn status_line_shows_place_view_light_time_and_messages() {
    let mut h = harness(|v| v.status.fly = true);
    let shown = texts(&h);
    for t in [
        "E 100.00 N 200.00 H 150.00 m  eye 1.70 m (flying)",
        "az 90.0° alt 5.0° fov 60.0°",
        "Sun az 180.00° alt 20.00°",
        "2000-01-01T12:00:00Z UTC, Gregorian calendar  ΔT 64 ± 0 s  real time",
    ] {
        assert!(shown.iter().any(|s| s == t), "{t} not in {shown:?}");
    }
    h.state_mut().ui.say("wrote shot.png");
    h.run();
    assert!(texts(&h).iter().any(|t| t == "wrote shot.png"));
}
