//! The moment a command starts at when no time is given: the viewer, `render` and `sky` agree.

use astro::events::{rise_set_transit, seasons, EventKind, EventOptions};
use astro::topocentric::Observer;

/// The present moment, UT1 Julian date: the system clock (UTC) through the leap seconds and
/// UT1 − UTC ([`astro::utc::civil_to_ut1`]).
pub fn now_jd_ut() -> f64 {
    let s = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0.0, |d| d.as_secs_f64());
    astro::utc::civil_to_ut1(2_440_587.5 + s / 86_400.0)
}

/// The moment the viewer opens at without `--at`: for the built-in Goseck circle, 5 minutes
/// after the sunrise nearest the December solstice of −4899 (4900 BCE), when the Sun stands in
/// the south-east gate the start view looks through; for other scenes the present moment.
pub fn start_moment(scene_id: &str, obs: &Observer, opts: &EventOptions) -> f64 {
    let now = now_jd_ut();
    if scene_id != "goseck" {
        return now;
    }
    // 1 July −4899 (Julian calendar) and a span that holds the December solstice after it.
    let Ok(from) = astro::calendar::Calendar::Julian.jd(astro::calendar::Date { year: -4899, month: 7, day: 1 }, 0.0)
    else {
        return now;
    };
    let Some(sol) = seasons(obs, from, from + 300.0, opts).into_iter().find(|e| e.kind == EventKind::DecemberSolstice)
    else {
        return now;
    };
    let rises: Vec<f64> = rise_set_transit(astro::ephem::Body::Sun, obs, sol.jd_ut - 1.0, sol.jd_ut + 1.0, opts)
        .into_iter()
        .filter(|e| e.kind == EventKind::Rise)
        .map(|e| e.jd_ut)
        .collect();
    rises
        .iter()
        .copied()
        .min_by(|a, b| (a - sol.jd_ut).abs().total_cmp(&(b - sol.jd_ut).abs()))
        .map_or(now, |r| r + 5.0 / 1440.0)
}

/// Says on standard error which moment a command took when none was given.
pub fn say_default_moment(jd_ut: f64, why: &str, calendar: astro::calendar::Calendar) {
    eprintln!("time: {} ({why}; give --at to choose)", astro::time::format_readable(jd_ut, calendar));
}

/// How the dates of a table from `from` to `to` (UT1 Julian dates) are written, for its header:
/// the calendar(s) and, where years before 1000 appear, the astronomical numbering with the
/// historians' form (`Julian calendar; astronomical years: −4898 = 4899 BCE`).
pub fn dates_note(from: f64, to: f64, calendar: astro::calendar::Calendar) -> String {
    let jdn = |jd: f64| (jd + 0.5).floor() as i64;
    let (a, b) = (calendar.name_at(jdn(from)), calendar.name_at(jdn(to)));
    let cal = if a == b { format!("{a} calendar") } else { format!("{a} calendar, then {b}") };
    let year = calendar.date(jdn(from)).year;
    if year < 1000 {
        format!("{cal}; astronomical years: {year} = {}", astro::calendar::era_year(year))
    } else {
        cal
    }
}
