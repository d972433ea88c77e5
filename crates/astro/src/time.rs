//! Time strings (CONVENTIONS.md, "Time") and Julian dates.
//!
//! Accepted: ISO 8601 with astronomical years of four or more digits and an optional sign,
//! `-4799-12-21T07:45:00Z`, `2026-06-21T04:30:00+02:00`, `+12000-01-01T00:00Z`, a space for the
//! `T`, seconds optional and fractional, `Z`, `±HH:MM`, `±HHMM` or `±HH` offsets; no offset means
//! `Z`. A clock time with `Z` or an offset is civil time: UTC from 1972 on, UT1 before
//! ([`crate::utc`]). The suffixes ` LMST` and ` LAST` (local mean / apparent solar time) need a longitude, and
//! LAST the equation of time, to become UT ([`CivilTime::to_jd_ut`]).

use crate::calendar::{Calendar, Date, DateError};

/// The clock a time string is written in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Offset {
    /// Civil time (UTC from 1972, UT1 before) plus this many seconds (`Z` = 0, `+02:00` = 7200).
    Utc(i32),
    /// Local mean solar time: UT + longitude / 15°·h.
    Lmst,
    /// Local apparent solar time: LMST + the equation of time.
    Last,
}

/// A parsed time string: a civil date and time of day on some clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CivilTime {
    /// The date (astronomical year).
    pub date: Date,
    /// Seconds after midnight, [0, 86400].
    pub seconds: f64,
    /// The clock.
    pub offset: Offset,
}

/// Why a time string could not be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TimeError {
    /// The text is not in an accepted form.
    #[error("time `{input}`: {reason}; expected ISO 8601 such as `-4799-12-21T07:45:00Z` or `2026-06-21T04:30:00+02:00` (astronomical years: 0 = 1 BCE), optionally with ` LMST` or ` LAST`")]
    Malformed {
        /// The text as given.
        input: String,
        /// What is wrong.
        reason: String,
    },
    /// The date does not exist in the calendar.
    #[error("time `{input}`: {reason}")]
    Date {
        /// The text as given.
        input: String,
        /// Why (in the message; not a separate source, so that a chain prints it once).
        reason: DateError,
    },
    /// Local solar time without a place.
    #[error("time `{0}` is local solar time: it needs a location (--scene or --lat/--lon)")]
    NeedsLongitude(String),
    /// The instant is outside the supported span.
    #[error("{what} JD {} ({}) is outside the supported span, 5001 BCE … 5000 CE (Julian epochs −5000.0 … +5001.0; JD −105 205 … 3 547 660)", short_number(*jd), year_text(*jd, *year))]
    OutOfRange {
        /// What kind of JD.
        what: &'static str,
        /// The Julian date.
        jd: f64,
        /// Its Julian epoch.
        year: f64,
    },
}

/// A number for a message: three decimals, or scientific notation when it is huge.
fn short_number(x: f64) -> String {
    if x.is_finite() && x.abs() < 1e9 {
        format!("{x:.3}")
    } else {
        format!("{x:e}")
    }
}

/// The year of a Julian date for a message: the calendar year (Julian before 1582, Gregorian
/// after) where the date is representable, else the Julian epoch.
fn year_text(jd: f64, epoch: f64) -> String {
    if jd.is_finite() && jd.abs() < 1e11 {
        let d = Calendar::Standard.date((jd + 0.5).floor() as i64);
        format!("year {}", d.year)
    } else if epoch.is_finite() {
        format!("Julian epoch {epoch:e}")
    } else {
        "not a date".to_string()
    }
}

fn malformed(input: &str, reason: impl Into<String>) -> TimeError {
    TimeError::Malformed { input: input.to_string(), reason: reason.into() }
}

fn digits(s: &str, n: usize) -> Option<u32> {
    (s.len() == n && s.bytes().all(|b| b.is_ascii_digit())).then(|| s.parse().ok()).flatten()
}

/// Parses a time string (see the module documentation) in `calendar`.
pub fn parse_time(input: &str, calendar: Calendar) -> Result<CivilTime, TimeError> {
    let s = input.trim();
    let (s, solar) = if let Some(r) = s.strip_suffix("LMST") {
        (r.trim_end(), Some(Offset::Lmst))
    } else if let Some(r) = s.strip_suffix("LAST") {
        (r.trim_end(), Some(Offset::Last))
    } else {
        (s, None)
    };
    let (date_part, time_part) = match s.find(['T', 't', ' ']) {
        Some(i) => (&s[..i], s[i + 1..].trim()),
        None => (s, ""),
    };
    // Date: [sign]YYYY…-MM-DD.
    let (sign, body) = match date_part.as_bytes().first() {
        Some(b'-') => (-1, &date_part[1..]),
        Some(b'+') => (1, &date_part[1..]),
        _ => (1, date_part),
    };
    let parts: Vec<&str> = body.split('-').collect();
    if parts.len() != 3 {
        return Err(malformed(input, "the date must be YEAR-MM-DD"));
    }
    if parts[0].len() < 4 || parts[0].len() > 6 || !parts[0].bytes().all(|b| b.is_ascii_digit()) {
        return Err(malformed(input, format!("year `{}` must have 4 to 6 digits", parts[0])));
    }
    let year: i64 = sign * parts[0].parse::<i64>().map_err(|_| malformed(input, "bad year"))?;
    let month =
        digits(parts[1], 2).ok_or_else(|| malformed(input, format!("month `{}` must be two digits", parts[1])))?;
    let day = digits(parts[2], 2).ok_or_else(|| malformed(input, format!("day `{}` must be two digits", parts[2])))?;
    // Time of day and offset.
    let (clock, offset) = if solar.is_some() {
        (time_part, solar)
    } else if let Some(c) = time_part.strip_suffix(['Z', 'z']) {
        (c, Some(Offset::Utc(0)))
    } else if let Some(i) = time_part.rfind(['+', '-']) {
        let off = &time_part[i..];
        let sign = if off.starts_with('-') { -1 } else { 1 };
        let o = off[1..].replace(':', "");
        let (h, m) = match o.len() {
            2 => (digits(&o, 2), Some(0)),
            4 => (digits(&o[..2], 2), digits(&o[2..], 2)),
            _ => (None, None),
        };
        match (h, m) {
            (Some(h), Some(m)) if h <= 18 && m < 60 => {
                (&time_part[..i], Some(Offset::Utc(sign * (h * 3600 + m * 60) as i32)))
            }
            _ => return Err(malformed(input, format!("offset `{off}` must be ±HH:MM"))),
        }
    } else {
        (time_part, None)
    };
    let mut seconds = 0.0;
    if !clock.is_empty() {
        let f: Vec<&str> = clock.split(':').collect();
        if f.len() < 2 || f.len() > 3 {
            return Err(malformed(input, format!("time of day `{clock}` must be HH:MM or HH:MM:SS")));
        }
        let h = digits(f[0], 2).ok_or_else(|| malformed(input, format!("hour `{}` must be two digits", f[0])))?;
        let m = digits(f[1], 2).ok_or_else(|| malformed(input, format!("minute `{}` must be two digits", f[1])))?;
        let sec: f64 = match f.get(2) {
            None => 0.0,
            Some(x) => {
                let ok = x.len() >= 2
                    && x[..2].bytes().all(|b| b.is_ascii_digit())
                    && (x.len() == 2 || x[2..].starts_with('.'));
                let v: Option<f64> = if ok { x.parse().ok() } else { None };
                v.filter(|v| v.is_finite())
                    .ok_or_else(|| malformed(input, format!("seconds `{x}` must be SS or SS.sss")))?
            }
        };
        if h > 24 || m > 59 || sec >= 61.0 || (h == 24 && (m > 0 || sec > 0.0)) {
            return Err(malformed(input, format!("time of day `{clock}` is out of range")));
        }
        seconds = h as f64 * 3600.0 + m as f64 * 60.0 + sec;
    }
    let date = Date { year, month, day };
    calendar.jdn(date).map_err(|reason| TimeError::Date { input: input.to_string(), reason })?;
    Ok(CivilTime { date, seconds, offset: offset.unwrap_or(Offset::Utc(0)) })
}

impl CivilTime {
    /// The Julian date in UT1 (a clock time with `Z` or an offset is first read as UTC from 1972
    /// on, [`crate::utc::civil_to_ut1`]; solar times are UT1-based). `longitude_deg` (east positive) is needed for LMST and LAST;
    /// `equation_of_time_s(jd_ut)` (apparent minus mean solar time, seconds) for LAST.
    pub fn to_jd_ut(
        &self,
        calendar: Calendar,
        input: &str,
        longitude_deg: Option<f64>,
        equation_of_time_s: impl Fn(f64) -> f64,
    ) -> Result<f64, TimeError> {
        let local = calendar
            .jd(self.date, self.seconds)
            .map_err(|reason| TimeError::Date { input: input.to_string(), reason })?;
        let lon = || longitude_deg.ok_or_else(|| TimeError::NeedsLongitude(input.to_string()));
        Ok(match self.offset {
            Offset::Utc(s) => crate::utc::civil_to_ut1(local - s as f64 / 86_400.0),
            Offset::Lmst => local - lon()? / 360.0,
            Offset::Last => {
                // LAST = UT + λ/15h + EoT(UT): solve by iteration (EoT changes by < 30 s/day).
                let lmst_jd = local - lon()? / 360.0;
                let mut ut = lmst_jd;
                for _ in 0..3 {
                    ut = lmst_jd - equation_of_time_s(ut) / 86_400.0;
                }
                ut
            }
        })
    }
}

/// Julian epoch (years) of a Julian date: 2000.0 + (JD − 2451545.0) / 365.25.
pub fn julian_epoch(jd: f64) -> f64 {
    2000.0 + (jd - 2_451_545.0) / 365.25
}

/// The span the engine supports, as Julian epochs: −5000.0 … +5001.0, i.e. from the start of
/// 5001 BCE to the end of 5000 CE, which holds the 5000 BCE – 5000 CE of the design.
pub const SUPPORTED_YEARS: (f64, f64) = (-5000.0, 5001.0);

/// Checks that `jd` lies within [`SUPPORTED_YEARS`].
pub fn check_range(jd: f64, what: &'static str) -> Result<f64, TimeError> {
    let year = julian_epoch(jd);
    if jd.is_finite() && (SUPPORTED_YEARS.0..=SUPPORTED_YEARS.1).contains(&year) {
        Ok(jd)
    } else {
        Err(TimeError::OutOfRange { what, jd, year })
    }
}

/// Formats a Julian date (UT1) as civil time `YYYY-MM-DDTHH:MM:SSZ` (UTC from 1972 on, UT1
/// before: [`crate::utc::ut1_to_civil`]; the string parses back to the same instant), rounded to
/// the second: four-digit astronomical years with a `-` sign before year 0 and a `+` after 9999
/// (ISO 8601 expanded).
pub fn format_utc(jd_ut: f64, calendar: Calendar) -> String {
    format_clock(crate::utc::ut1_to_civil(jd_ut).0, calendar)
}

/// A civil time for people: [`format_utc`] with its scale, the calendar and, before 1 CE or for
/// any year before 1000, the historians' year: `-4898-01-26T07:52:00Z UT1, Julian calendar,
/// 4899 BCE`; `2026-06-21T04:30:00Z UTC, Gregorian calendar`.
pub fn format_readable(jd_ut: f64, calendar: Calendar) -> String {
    let (civil, scale) = crate::utc::ut1_to_civil(jd_ut);
    let iso = format_clock(civil, calendar);
    format!("{iso} {}", date_note(civil, calendar, scale.name()))
}

/// What [`format_readable`] adds after the time: the scale (if any), the calendar and the
/// historians' year where it differs from the number written, for a clock reading `jd`.
pub fn date_note(jd: f64, calendar: Calendar, scale: &str) -> String {
    if !jd.is_finite() || jd.abs() > 1e11 {
        return String::new();
    }
    let jdn = (jd + 0.5).floor() as i64;
    let year = calendar.date(jdn).year;
    let cal = calendar.name_at(jdn);
    let sep = if scale.is_empty() { "" } else { ", " };
    if year < 1000 {
        format!("{scale}{sep}{cal} calendar, {}", crate::calendar::era_year(year))
    } else {
        format!("{scale}{sep}{cal} calendar")
    }
}

/// Formats a Julian date of any clock as `YYYY-MM-DDTHH:MM:SSZ` without converting it (for
/// local mean time and other readings already on their clock), rounded to the second.
pub fn format_clock(jd: f64, calendar: Calendar) -> String {
    let j = (jd + 0.5).floor();
    let mut secs = ((jd + 0.5 - j) * 86_400.0).round() as i64;
    let mut jdn = j as i64;
    if secs >= 86_400 {
        secs -= 86_400;
        jdn += 1;
    }
    let d = calendar.date(jdn);
    let year = if d.year < 0 {
        format!("-{:04}", -d.year)
    } else if d.year > 9999 {
        format!("+{}", d.year)
    } else {
        format!("{:04}", d.year)
    };
    format!("{year}-{:02}-{:02}T{:02}:{:02}:{:02}Z", d.month, d.day, secs / 3600, secs / 60 % 60, secs % 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn jd(s: &str) -> f64 {
        let t = parse_time(s, Calendar::Standard).unwrap_or_else(|e| panic!("{e}"));
        t.to_jd_ut(Calendar::Standard, s, Some(15.0), |_| 600.0).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn forms_and_offsets() {
        // 2000-01-01T12:00Z is UTC: UT1 − UTC was +0.3554 s then (IERS Bulletin B).
        let noon = jd("2000-01-01T12:00:00Z");
        assert!(((noon - 2_451_545.0) * 86_400.0 - 0.3554).abs() < 0.05, "{noon}");
        assert_eq!(jd("2000-01-01T12:00:00"), noon, "no offset = Z");
        assert_eq!(jd("2000-01-01 13:00+01:00"), noon);
        assert_eq!(jd("2000-01-01T07:30:00-0430"), noon);
        assert_eq!(jd("2000-01-01T14:00:00+02"), noon);
        // Before 1972 the clock is UT1.
        assert_eq!(jd("1900-01-01T12:00:00Z"), 2_415_021.0);
        assert_eq!(jd("1900-01-01"), 2_415_020.5);
        // Meeus example 7.a: 1957 October 4.81 = JD 2436116.31.
        assert!((jd("1957-10-04T19:26:24Z") - 2_436_116.31).abs() < 1e-8);
        // Meeus example 7.b: −584 May 28.63 (Julian calendar) = JD 1507900.13.
        assert!((jd("-0584-05-28T15:07:12Z") - 1_507_900.13).abs() < 1e-8);
        // 4800 BCE, Dec 21 07:45 (Julian calendar), counted by hand back from JD 0 = −4712-01-01
        // 12:00: 11 days to −4798-01-01, then 86 years with 21 leap days: 31 422 days before
        // −4712-01-01 00:00 (JD −0.5); 07:45 = 0.322917 d.
        assert!((jd("-4799-12-21T07:45:00Z") - (-31_422.5 + 7.75 / 24.0)).abs() < 1e-8);
        assert!(jd("+10000-01-01T00:00Z") > 5_000_000.0);
        // LMST at 15° E is UT1 + 1 h; LAST adds the equation of time (here 10 min).
        assert!((jd("2000-01-01T13:00:00 LMST") - 2_451_545.0).abs() < 1e-9);
        assert!((jd("2000-01-01T13:10:00 LAST") - 2_451_545.0).abs() < 1e-9);
        let t = parse_time("2000-01-01T13:00:00 LMST", Calendar::Standard).expect("parses");
        let e = t.to_jd_ut(Calendar::Standard, "x", None, |_| 0.0).expect_err("needs a place");
        assert!(e.to_string().contains("needs a location"));
    }

    #[test]
    fn formatting_round_trips() {
        for s in [
            "-4799-12-21T07:45:00Z",
            "0000-03-01T00:00:00Z",
            "1582-10-15T00:00:00Z",
            "1582-10-04T23:59:59Z",
            "2026-12-13T05:00:00Z",
            "+12000-06-01T12:00:00Z",
        ] {
            assert_eq!(format_utc(jd(s), Calendar::Standard), s);
        }
        // Rounding up to the next day.
        assert_eq!(format_clock(2_451_545.0 - 0.2e-5 + 0.5, Calendar::Standard), "2000-01-02T00:00:00Z");
        // A UT1 instant is printed in UTC from 1972 on: UT1 2000-01-01T12:00:00 is 11:59:59.64 UTC.
        assert_eq!(format_utc(2_451_545.0, Calendar::Standard), "2000-01-01T12:00:00Z");
        assert_eq!(format_utc(2_451_545.0 - 0.5 / 86_400.0, Calendar::Standard), "2000-01-01T11:59:59Z");
    }

    #[test]
    fn readable_times_say_scale_calendar_and_era() {
        assert_eq!(
            format_readable(jd("-4899-12-21T07:45:00Z"), Calendar::Standard),
            "-4899-12-21T07:45:00Z UT1, Julian calendar, 4900 BCE"
        );
        assert_eq!(
            format_readable(jd("2026-06-21T04:30:00Z"), Calendar::Standard),
            "2026-06-21T04:30:00Z UTC, Gregorian calendar"
        );
        // 1500-03-01 of the Julian calendar is 03-11 of the proleptic Gregorian.
        assert_eq!(
            format_readable(jd("1500-03-01T00:00:00Z"), Calendar::Gregorian),
            "1500-03-11T00:00:00Z UT1, proleptic Gregorian calendar"
        );
    }

    #[test]
    fn bad_strings_say_what_and_how() {
        for (s, needle) in [
            ("2026-13-01T00:00Z", "month 13 does not exist"),
            ("2026-02-30T00:00Z", "day 30 does not exist in month 2 of year 2026"),
            ("1582-10-10T00:00Z", "were skipped by the Gregorian reform"),
            ("26-01-01", "year `26` must have 4 to 6 digits"),
            ("2026-1-01", "month `1` must be two digits"),
            ("2026-01-01T25:00", "out of range"),
            ("2026-01-01T10:00+25:00", "offset `+25:00`"),
            ("2026-01-01T10:00:xx", "seconds `xx`"),
            ("yesterday", "the date must be YEAR-MM-DD"),
            ("", "the date must be YEAR-MM-DD"),
        ] {
            let e = parse_time(s, Calendar::Standard).expect_err(s).to_string();
            assert!(e.contains(needle), "{s}: {e}");
            assert!(e.starts_with(&format!("time `{s}`")), "{e}");
        }
        let e = check_range(-2.0e5, "UT").expect_err("out of range").to_string();
        assert!(e.contains("outside the supported span"), "{e}");
        assert!(check_range(jd("-4999-01-01T00:00Z"), "UT").is_ok(), "5000 BCE is supported");
        assert!(check_range(jd("5000-12-31T00:00Z"), "UT").is_ok(), "5000 CE is supported");
        assert!(check_range(jd("-5001-06-01T00:00Z"), "UT").is_err());
        assert!(check_range(jd("5001-06-01T00:00Z"), "UT").is_err());
    }
}
