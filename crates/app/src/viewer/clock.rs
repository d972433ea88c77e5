//! The viewer's clock: the shown instant (a Julian date in UT), its rate as Stellarium's J, K,
//! L, 7 and 8 keys set it, and jumps to the previous or next sunrise, sunset, solar transit,
//! solstice or equinox ([`astro::events`]). Pure logic: real seconds in, an instant out.

use astro::ephem::Body;
use astro::events::{rise_set_transit, seasons, EventKind, EventOptions};
use astro::time::check_range;
use astro::topocentric::Observer;

/// Seconds per day.
const DAY_S: f64 = 86_400.0;
/// The fastest rate, simulated seconds per real second (Stellarium stops at about this too).
pub const MAX_RATE: f64 = 1e8;

/// The shown instant and how fast it runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    /// The shown instant, Julian date UT.
    pub jd_ut: f64,
    /// Simulated seconds per real second: 1 = real time, 0 = stopped, negative = backwards.
    pub rate: f64,
}

impl Clock {
    /// A clock at `jd_ut` (Julian date UT) running in real time.
    pub fn new(jd_ut: f64) -> Clock {
        Clock { jd_ut, rate: 1.0 }
    }

    /// Advances by `real_dt_s` real seconds at the rate. At either end of the supported span
    /// the clock stops there; returns whether the instant changed.
    pub fn tick(&mut self, real_dt_s: f64) -> bool {
        if self.rate == 0.0 || !real_dt_s.is_finite() || real_dt_s <= 0.0 {
            return false;
        }
        let before = self.jd_ut;
        self.set(self.jd_ut + self.rate * real_dt_s / DAY_S);
        if self.jd_ut == before {
            self.rate = 0.0;
        }
        self.jd_ut != before
    }

    /// Sets the instant (Julian date UT), kept inside the supported span.
    pub fn set(&mut self, jd_ut: f64) {
        if check_range(jd_ut, "UT").is_ok() {
            self.jd_ut = jd_ut;
        }
    }

    /// J: slower, through zero into reverse (Stellarium's decreaseTimeSpeed): above real time
    /// ÷10, from real time down to stopped, from stopped to reverse real time, then ×10 backwards.
    pub fn slower(&mut self) {
        let s = self.rate;
        self.rate = if s > 1.0 {
            s / 10.0
        } else if s <= -1.0 {
            (s * 10.0).max(-MAX_RATE)
        } else if s > -1.0 && s <= 0.0 {
            -1.0
        } else {
            0.0
        };
    }

    /// L: faster (Stellarium's increaseTimeSpeed), the mirror of [`Clock::slower`].
    pub fn faster(&mut self) {
        let s = self.rate;
        self.rate = if s >= 1.0 {
            (s * 10.0).min(MAX_RATE)
        } else if s < -1.0 {
            s / 10.0
        } else if (0.0..1.0).contains(&s) {
            1.0
        } else {
            0.0
        };
    }

    /// K: real time, or stopped when already at real time.
    pub fn toggle_real_time(&mut self) {
        self.rate = if self.rate == 1.0 { 0.0 } else { 1.0 };
    }

    /// 7: stop.
    pub fn stop(&mut self) {
        self.rate = 0.0;
    }

    /// 8: the present instant `now_jd_ut`, in real time.
    pub fn now(&mut self, now_jd_ut: f64) {
        self.set(now_jd_ut);
        self.rate = 1.0;
    }

    /// `-`/`=` (one day), `[`/`]` (one week): moves by `days` (solar days, UT).
    pub fn step_days(&mut self, days: f64) {
        self.set(self.jd_ut + days);
    }

    /// The rate as shown: "real time", "stopped", "×100", "−×10" (simulated per real second).
    pub fn rate_text(&self) -> String {
        match self.rate {
            0.0 => "stopped".into(),
            1.0 => "real time".into(),
            -1.0 => "reverse real time".into(),
            r if r < 0.0 => format!("reverse ×{}", -r),
            r => format!("×{r}"),
        }
    }
}

pub use crate::start::now_jd_ut;

/// An event the clock can jump to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Jump {
    /// The Sun's upper limb rises.
    Sunrise,
    /// The Sun's upper limb sets.
    Sunset,
    /// The Sun crosses the meridian (upper culmination).
    Transit,
    /// A June or December solstice.
    Solstice,
    /// A March or September equinox.
    Equinox,
}

impl Jump {
    /// Every jump, in the order the time panel shows them.
    pub const ALL: [Jump; 5] = [Jump::Sunrise, Jump::Sunset, Jump::Transit, Jump::Solstice, Jump::Equinox];

    /// The name shown.
    pub fn name(self) -> &'static str {
        match self {
            Jump::Sunrise => "sunrise",
            Jump::Sunset => "sunset",
            Jump::Transit => "solar transit",
            Jump::Solstice => "solstice",
            Jump::Equinox => "equinox",
        }
    }

    fn matches(self, k: EventKind) -> bool {
        match self {
            Jump::Sunrise => matches!(k, EventKind::Rise | EventKind::HorizonRise),
            Jump::Sunset => matches!(k, EventKind::Set | EventKind::HorizonSet),
            Jump::Transit => k == EventKind::Transit,
            Jump::Solstice => matches!(k, EventKind::JuneSolstice | EventKind::DecemberSolstice),
            Jump::Equinox => matches!(k, EventKind::MarchEquinox | EventKind::SeptemberEquinox),
        }
    }
}

/// Events this close to the start (days) are the one the clock stands on, not the next.
const SAME_EVENT_DAYS: f64 = 30.0 / DAY_S;

/// The Julian date (UT) of the next (`forward`) or previous `jump` event seen by `obs` from
/// `jd_ut`, searched up to 400 days away (the Sun may not rise for months near the poles);
/// `None` when there is none in that time or inside the supported span.
/// `horizon`: the landscape's or terrain's horizon the Sun rises and sets over (`None`: the
/// astronomical horizon).
pub fn find_event(
    obs: &Observer,
    jd_ut: f64,
    jump: Jump,
    forward: bool,
    opts: &EventOptions,
    horizon: Option<&scene::horizon_line::HorizonLine>,
) -> Option<f64> {
    let (window, reach) = match jump {
        Jump::Sunrise | Jump::Sunset | Jump::Transit => (2.0, 400.0),
        Jump::Solstice | Jump::Equinox => (200.0, 400.0),
    };
    let mut searched = 0.0;
    while searched < reach {
        let (a, b) = if forward {
            (jd_ut + SAME_EVENT_DAYS + searched, jd_ut + SAME_EVENT_DAYS + searched + window)
        } else {
            (jd_ut - SAME_EVENT_DAYS - searched - window, jd_ut - SAME_EVENT_DAYS - searched)
        };
        if check_range(a, "UT").is_err() || check_range(b, "UT").is_err() {
            return None;
        }
        let events = match jump {
            Jump::Solstice | Jump::Equinox => seasons(obs, a, b, opts),
            _ => match horizon {
                None => rise_set_transit(Body::Sun, obs, a, b, opts),
                Some(line) => {
                    let mut ev = astro::events::transits(Body::Sun, obs, a, b, opts);
                    ev.extend(crate::site::rise_set_over_line(Body::Sun, obs, (a, b), opts, line));
                    ev
                }
            },
        };
        let times = events.iter().filter(|e| jump.matches(e.kind)).map(|e| e.jd_ut);
        let best = if forward { times.reduce(f64::min) } else { times.reduce(f64::max) };
        if best.is_some() {
            return best;
        }
        searched += window;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use astro::calendar::Calendar;
    use astro::time::{format_utc, parse_time};

    fn jd(s: &str) -> f64 {
        let t = parse_time(s, Calendar::Standard).unwrap_or_else(|e| panic!("{e}"));
        t.to_jd_ut(Calendar::Standard, s, None, |_| 0.0).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn runs_at_its_rate() {
        let mut c = Clock::new(2_451_545.0);
        assert!(c.tick(86_400.0) && c.jd_ut == 2_451_546.0, "real time: a day a day");
        c.rate = -3600.0;
        c.tick(24.0);
        assert!((c.jd_ut - 2_451_545.0).abs() < 1e-9, "an hour a second, backwards");
        c.stop();
        assert!(!c.tick(1.0));
        // At the end of the span the clock stops instead of leaving it.
        let mut end = Clock { jd_ut: 3_547_600.0, rate: MAX_RATE };
        for _ in 0..10 {
            end.tick(1.0);
        }
        assert!(end.rate == 0.0 && check_range(end.jd_ut, "UT").is_ok());
    }

    #[test]
    fn j_k_l_as_in_stellarium() {
        let mut c = Clock::new(2_451_545.0);
        let seq = |c: &mut Clock, f: fn(&mut Clock), n: usize| -> Vec<f64> {
            (0..n)
                .map(|_| {
                    f(c);
                    c.rate
                })
                .collect()
        };
        assert_eq!(seq(&mut c, Clock::faster, 3), [10.0, 100.0, 1000.0]);
        assert_eq!(seq(&mut c, Clock::slower, 6), [100.0, 10.0, 1.0, 0.0, -1.0, -10.0]);
        assert_eq!(seq(&mut c, Clock::faster, 3), [-1.0, 0.0, 1.0]);
        c.toggle_real_time();
        assert_eq!(c.rate, 0.0, "K at real time stops");
        c.toggle_real_time();
        assert_eq!(c.rate, 1.0, "K stopped gives real time");
        c.rate = 1e7;
        c.faster();
        c.faster();
        assert_eq!(c.rate, MAX_RATE);
        c.now(2_460_000.25);
        assert!(c.jd_ut == 2_460_000.25 && c.rate == 1.0);
        c.step_days(-7.0);
        assert_eq!(c.jd_ut, 2_459_993.25);
        assert_eq!(Clock { jd_ut: 0.0, rate: -100.0 }.rate_text(), "reverse ×100");
    }

    #[test]
    fn jumps_to_sunrise_sunset_transit_and_seasons() {
        // Goseck, 2026-06-21 12:00 UT.
        let obs = Observer::from_degrees(51.198217, 11.864642, 160.0).unwrap_or_else(|e| panic!("{e}"));
        let opts = EventOptions::default();
        let t = jd("2026-06-21T12:00:00Z");
        let rise = find_event(&obs, t, Jump::Sunrise, true, &opts, None).unwrap_or(0.0);
        let text = format_utc(rise, Calendar::Standard);
        assert!(text.starts_with("2026-06-22T02:5"), "next sunrise {text}");
        let prev = find_event(&obs, t, Jump::Sunrise, false, &opts, None).unwrap_or(0.0);
        assert!((rise - prev - 1.0).abs() < 0.01, "the sunrise before is a day earlier");
        // Standing on an event, the next one is the day after, not the same.
        let again = find_event(&obs, rise, Jump::Sunrise, true, &opts, None).unwrap_or(0.0);
        assert!((again - rise - 1.0).abs() < 0.01);
        let set = find_event(&obs, t, Jump::Sunset, true, &opts, None).unwrap_or(0.0);
        assert!(
            format_utc(set, Calendar::Standard).starts_with("2026-06-21T19:"),
            "{}",
            format_utc(set, Calendar::Standard)
        );
        let transit = find_event(&obs, t, Jump::Transit, false, &opts, None).unwrap_or(0.0);
        // Local noon: 12 h − 11.86°/15°·h + EoT (≈ +1.5 min) ≈ 11:14 UT.
        assert!(format_utc(transit, Calendar::Standard).starts_with("2026-06-21T11:1"));
        let sol = find_event(&obs, t, Jump::Solstice, true, &opts, None).unwrap_or(0.0);
        assert!(
            format_utc(sol, Calendar::Standard).starts_with("2026-12-21"),
            "{}",
            format_utc(sol, Calendar::Standard)
        );
        let eq = find_event(&obs, t, Jump::Equinox, false, &opts, None).unwrap_or(0.0);
        assert!(format_utc(eq, Calendar::Standard).starts_with("2026-03-20"), "{}", format_utc(eq, Calendar::Standard));
    }

    #[test]
    fn polar_night_reaches_the_next_sunrise_and_the_span_ends() {
        // Longyearbyen in December: the Sun next rises in February.
        let obs = Observer::from_degrees(78.22, 15.65, 0.0).unwrap_or_else(|e| panic!("{e}"));
        let rise = find_event(&obs, jd("2025-12-01T00:00:00Z"), Jump::Sunrise, true, &EventOptions::default(), None);
        let text = format_utc(rise.unwrap_or(0.0), Calendar::Standard);
        assert!(text.starts_with("2026-02"), "{text}");
        // Near the end of the supported span there is no next solstice.
        assert_eq!(find_event(&obs, 3_547_600.0, Jump::Solstice, true, &EventOptions::default(), None), None);
    }

    /// With a landscape's horizon 3° high, the sunrise jump lands on the Sun's first gleam over
    /// it: later than over the astronomical horizon (at 51° N in December the Sun climbs 3°
    /// in about 30 minutes), and the sunset earlier.
    #[test]
    fn the_sunrise_jump_follows_the_real_horizon() {
        let obs = Observer::from_degrees(51.2, 11.9, 0.0).unwrap_or_else(|e| panic!("{e}"));
        let opts = EventOptions::default();
        let t = jd("2026-12-20T12:00:00Z");
        let ridge = scene::horizon_line::HorizonLine::flat(360, 3.0);
        let flat = find_event(&obs, t, Jump::Sunrise, true, &opts, None).unwrap_or(0.0);
        let over = find_event(&obs, t, Jump::Sunrise, true, &opts, Some(&ridge)).unwrap_or(0.0);
        let late = (over - flat) * 1440.0;
        assert!((20.0..45.0).contains(&late), "{late:.1} min later");
        let set_flat = find_event(&obs, t, Jump::Sunset, true, &opts, None).unwrap_or(0.0);
        let set_over = find_event(&obs, t, Jump::Sunset, true, &opts, Some(&ridge)).unwrap_or(0.0);
        assert!(set_over < set_flat - 15.0 / 1440.0, "{set_over} {set_flat}");
    }
}
