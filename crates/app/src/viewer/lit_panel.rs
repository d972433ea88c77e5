//! The "When is this lit?" panel (F7), the time bar of the target's light over the clock's
//! day, and the marker of the picked point in the view. They read [`LitState`] and the
//! status, edit the panel's choices in place and write actions.

use super::lit::{day_segments, day_start, lit_at, LitState, BODIES, SPANS};
use super::ui::{Action, Status};
use astro::calendar::Calendar;
use astro::time::format_clock;

/// A JD UT as local mean time, `YYYY-MM-DD HH:MM:SS`.
pub fn lmt_text(jd_ut: f64, offset_days: f64, cal: Calendar) -> String {
    format_clock(jd_ut + offset_days, cal).trim_end_matches('Z').replacen('T', " ", 1)
}

/// The calendar of a local-mean-time date (and, before 1000 CE, the historians' year):
/// `Julian calendar, 4899 BCE`.
pub fn lmt_calendar(jd_ut: f64, offset_days: f64, cal: Calendar) -> String {
    astro::time::date_note(jd_ut + offset_days, cal, "")
}

/// Seconds as `3 h 04 min 05 s` (no hours under one hour).
pub fn duration_text(s: f64) -> String {
    let t = s.max(0.0).round() as u64;
    let (h, m, sec) = (t / 3600, (t / 60) % 60, t % 60);
    if h > 0 {
        format!("{h} h {m:02} min {sec:02} s")
    } else {
        format!("{m} min {sec:02} s")
    }
}

/// Azimuth (from north through east) and altitude, degrees, of a unit vector (world frame).
fn az_alt(v: glam::DVec3) -> (f64, f64) {
    (v.x.atan2(v.y).to_degrees().rem_euclid(360.0), v.z.clamp(-1.0, 1.0).asin().to_degrees())
}

const LIT: egui::Color32 = egui::Color32::from_rgb(250, 205, 60);
const UNLIT: egui::Color32 = egui::Color32::from_rgb(45, 50, 70);

/// The panel's contents.
pub fn lit_panel(ui: &mut egui::Ui, st: &mut LitState, s: &Status, actions: &mut Vec<Action>) {
    ui.checkbox(&mut st.pick_mode, "pick mode (I): a click picks a surface point (Ctrl+click always does)");
    match &st.target {
        None => {
            ui.label("No point picked yet: press I and click a surface, or Ctrl+click it.");
        }
        Some(t) => {
            let g = t.grid;
            ui.monospace(format!("target  E {:.3}  N {:.3}  H {:.3} m", g.x, g.y, g.z));
            let (naz, nalt) = az_alt(t.picked.normal);
            ui.monospace(format!("surface faces az {naz:.1}° alt {nalt:.1}°, {:.1} m from the eye", t.picked.distance));
        }
    }
    ui.horizontal(|ui| {
        ui.label("light");
        for b in BODIES {
            let name = match b.name() {
                "sun" => "Sun",
                "moon" => "Moon",
                _ => "Venus",
            };
            ui.selectable_value(&mut st.body, b, name);
        }
        ui.separator();
        for (k, (label, _)) in SPANS.iter().enumerate() {
            ui.selectable_value(&mut st.span, k, *label);
        }
    });
    ui.horizontal(|ui| {
        let can = st.target.is_some() && st.job.is_none();
        if ui
            .add_enabled(can, egui::Button::new("Compute"))
            .on_hover_text("from local midnight of the clock's day")
            .clicked()
        {
            actions.push(Action::ComputeLit);
        }
        ui.checkbox(&mut st.time_bar, "time bar of the day");
    });
    if let Some(j) = &st.job {
        ui.horizontal(|ui| {
            // No spinner: its repaints every frame would take the CPU from the analysis.
            ui.label("computing");
            ui.add(egui::ProgressBar::new(j.fraction()).desired_width(220.0).text(format!(
                "{:.0} of {:.0} days, {:.1} s",
                j.fraction() * j.query.days as f32,
                j.query.days,
                j.elapsed_s()
            )));
        });
    }
    if let Some(e) = &st.error {
        ui.colored_label(egui::Color32::LIGHT_RED, e.as_str());
    }
    let Some(r) = st.current() else { return };
    ui.separator();
    let off = s.lmt_offset_days;
    ui.label(format!(
        "{} intervals from {} to {} (local mean time, {}), times ± {:.0} s (ΔT {:.0} ± {:.0} s)",
        r.intervals.len(),
        lmt_text(r.from_jd_ut, off, s.calendar),
        lmt_text(r.to_jd_ut, off, s.calendar),
        lmt_calendar(r.from_jd_ut, off, s.calendar),
        r.time_uncertainty_s,
        r.delta_t_s,
        r.delta_t_sigma_s
    ));
    for w in &r.warnings {
        ui.colored_label(egui::Color32::YELLOW, w.as_str());
    }
    if r.intervals.is_empty() {
        ui.label("Never lit in this span.");
        return;
    }
    egui::ScrollArea::vertical().max_height(220.0).show(ui, |ui| {
        egui::Grid::new("lit intervals").num_columns(6).striped(true).show(ui, |ui| {
            for h in ["start (LMT)", "end (LMT)", "duration", "az / alt at start", "az at end", ""] {
                ui.strong(h);
            }
            ui.end_row();
            for iv in &r.intervals {
                let past = iv.end_jd_ut < s.jd_ut;
                let start = lmt_text(iv.start_jd_ut, off, s.calendar);
                let start = if iv.starts_at_span_start { format!("≤ {start}") } else { start };
                let end = lmt_text(iv.end_jd_ut, off, s.calendar);
                let end = if iv.ends_at_span_end { format!("≥ {end}") } else { end };
                let cells = [
                    start,
                    end,
                    duration_text(iv.duration_s),
                    format!("{:.2}° / {:.2}°", iv.start_azimuth_deg, iv.start_altitude_deg),
                    format!("{:.2}°", iv.end_azimuth_deg),
                ];
                for c in cells {
                    if past {
                        ui.weak(c);
                    } else {
                        ui.monospace(c);
                    }
                }
                if ui.button("go").on_hover_text("set the clock to the start (stopped)").clicked() {
                    actions.push(Action::SetJd(iv.start_jd_ut));
                }
                ui.end_row();
            }
        });
    });
}

/// The time bar: the clock's local day, lit parts in yellow, the clock's time as a red mark;
/// a click sets the clock to the time under the pointer.
pub fn time_bar(ui: &mut egui::Ui, st: &LitState, s: &Status, actions: &mut Vec<Action>) {
    let Some(t) = &st.target else { return };
    let day = day_start(s.jd_ut, s.lmt_offset_days);
    let result = st.current();
    egui::Panel::bottom("time bar").resizable(false).show(ui, |ui| {
        ui.horizontal(|ui| {
            let date = lmt_text(day, s.lmt_offset_days, s.calendar);
            let date = date.split(' ').next().unwrap_or("").to_string();
            let state = match result.and_then(|r| lit_at(r, s.jd_ut)) {
                Some(true) => "lit now",
                Some(false) => "unlit now",
                None if st.job.is_some() => "computing…",
                None => "not computed for this day",
            };
            ui.monospace(format!(
                "{} on E {:.2} N {:.2} H {:.2}  {date} (LMT, {})  {state}",
                st.body.name(),
                t.grid.x,
                t.grid.y,
                t.grid.z,
                lmt_calendar(day, s.lmt_offset_days, s.calendar)
            ));
        });
        let width = ui.available_width().max(50.0);
        let (rect, resp) = ui.allocate_exact_size(egui::vec2(width, 18.0), egui::Sense::click());
        let p = ui.painter_at(rect);
        let covered = result.is_some_and(|r| r.from_jd_ut <= day + 1e-9 && r.to_jd_ut >= day + 1.0 - 1e-9);
        p.rect_filled(rect, 2.0, if covered { UNLIT } else { egui::Color32::from_gray(90) });
        let x_of = |f: f64| rect.left() + rect.width() * f.clamp(0.0, 1.0) as f32;
        if let Some(r) = result {
            for (a, b) in day_segments(&r.intervals, day) {
                let seg = egui::Rect::from_x_y_ranges(x_of(a)..=x_of(b).max(x_of(a) + 1.0), rect.y_range());
                p.rect_filled(seg, 0.0, LIT);
            }
        }
        for h in (0..=24).step_by(3) {
            let x = x_of(h as f64 / 24.0);
            p.line_segment(
                [egui::pos2(x, rect.bottom() - 5.0), egui::pos2(x, rect.bottom())],
                (1.0, egui::Color32::WHITE),
            );
            if h % 6 == 0 && h < 24 {
                p.text(
                    egui::pos2(x + 2.0, rect.top()),
                    egui::Align2::LEFT_TOP,
                    format!("{h:02}h"),
                    egui::FontId::monospace(10.0),
                    egui::Color32::WHITE,
                );
            }
        }
        let now = x_of(s.jd_ut - day);
        p.line_segment([egui::pos2(now, rect.top()), egui::pos2(now, rect.bottom())], (3.0, egui::Color32::RED));
        if resp.clicked() {
            if let Some(pos) = resp.interact_pointer_pos() {
                let f = ((pos.x - rect.left()) / rect.width()).clamp(0.0, 1.0) as f64;
                actions.push(Action::SetJd(day + f));
            }
        }
    });
}

/// The marker of the picked point over the scene: a ring at its window position (`marker`, in
/// physical pixels).
pub fn marker(ctx: &egui::Context, marker: Option<[f64; 2]>, lit: Option<bool>) {
    let Some([x, y]) = marker else { return };
    let ppp = ctx.pixels_per_point().max(0.1) as f64;
    let c = egui::pos2((x / ppp) as f32, (y / ppp) as f32);
    let painter = ctx.layer_painter(egui::LayerId::background());
    let colour = match lit {
        Some(true) => LIT,
        Some(false) => egui::Color32::from_rgb(120, 140, 255),
        None => egui::Color32::WHITE,
    };
    painter.circle_stroke(c, 7.0, (2.5, egui::Color32::BLACK));
    painter.circle_stroke(c, 7.0, (1.5, colour));
    painter.circle_filled(c, 1.5, colour);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texts() {
        assert_eq!(duration_text(3.0 * 3600.0 + 245.4), "3 h 04 min 05 s");
        assert_eq!(duration_text(59.6), "1 min 00 s");
        // 2000-01-01 12:00 UT at 15° E is 13:00 local mean time.
        assert_eq!(lmt_text(2451545.0, 1.0 / 24.0, Calendar::Gregorian), "2000-01-01 13:00:00");
        let (az, alt) = az_alt(glam::DVec3::new(1.0, 0.0, 0.0));
        assert!((az - 90.0).abs() < 1e-9 && alt.abs() < 1e-9);
    }
}
