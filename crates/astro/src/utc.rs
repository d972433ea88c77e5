//! Civil time: UTC from 1972 on, UT1 before (CONVENTIONS.md, "Time").
//!
//! A clock time written with `Z` (or any UTC offset) is read as **UTC from 1972-01-01 on** and
//! as **UT1 before** (UTC before 1972 had rubber seconds and steps; nobody reads an ancient sky
//! in it). The engine works in UT1 and TT; the conversions are
//!
//! - TT − UTC = 32.184 s + (TAI − UTC), the leap-second table of IERS Bulletin C ([`LEAP_SECONDS`],
//!   up to the leap second of 2016-12-31, still in force);
//! - UT1 − UTC = (TT − UTC) − ΔT, with ΔT = TT − UT1 from the built-in model
//!   ([`crate::delta_t`]; IERS observations from 1973), never from a user-set `--delta-t`, so
//!   that a clock time names the same instant whatever ΔT is chosen for the Earth's rotation;
//! - after the last observed ΔT (the IERS table's end, 2027) UT1 − UTC is held at its last value:
//!   future leap seconds are assumed to keep |UT1 − UTC| < 0.9 s as they are meant to, so that a
//!   civil time of 2500 is still near the Sun's time (a fixed TAI − UTC would put it minutes
//!   off as ΔT grows).
//!
//! Leap seconds themselves (23:59:60) are not representable as a Julian date of UTC; `:60` is
//! read as the first second of the next day.

use crate::delta_t::{observed_end_jd_tt, DeltaTModel};

/// Julian date (UTC) of 1972-01-01T00:00:00Z, where UTC with whole leap seconds begins.
pub const UTC_START_JD: f64 = 2_441_317.5;

/// TAI − UTC in seconds from each date on (Julian date of 0h UTC): IERS Bulletin C 1972–2017.
pub const LEAP_SECONDS: [(f64, f64); 28] = [
    (2_441_317.5, 10.0), // 1972-01-01
    (2_441_499.5, 11.0), // 1972-07-01
    (2_441_683.5, 12.0), // 1973-01-01
    (2_442_048.5, 13.0), // 1974-01-01
    (2_442_413.5, 14.0), // 1975-01-01
    (2_442_778.5, 15.0), // 1976-01-01
    (2_443_144.5, 16.0), // 1977-01-01
    (2_443_509.5, 17.0), // 1978-01-01
    (2_443_874.5, 18.0), // 1979-01-01
    (2_444_239.5, 19.0), // 1980-01-01
    (2_444_786.5, 20.0), // 1981-07-01
    (2_445_151.5, 21.0), // 1982-07-01
    (2_445_516.5, 22.0), // 1983-07-01
    (2_446_247.5, 23.0), // 1985-07-01
    (2_447_161.5, 24.0), // 1988-01-01
    (2_447_892.5, 25.0), // 1990-01-01
    (2_448_257.5, 26.0), // 1991-01-01
    (2_448_804.5, 27.0), // 1992-07-01
    (2_449_169.5, 28.0), // 1993-07-01
    (2_449_534.5, 29.0), // 1994-07-01
    (2_450_083.5, 30.0), // 1996-01-01
    (2_450_630.5, 31.0), // 1997-07-01
    (2_451_179.5, 32.0), // 1999-01-01
    (2_453_736.5, 33.0), // 2006-01-01
    (2_454_832.5, 34.0), // 2009-01-01
    (2_456_109.5, 35.0), // 2012-07-01
    (2_457_204.5, 36.0), // 2015-07-01
    (2_457_754.5, 37.0), // 2017-01-01
];

/// The time scale a civil clock time is in at some instant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CivilScale {
    /// Coordinated Universal Time (from 1972).
    Utc,
    /// Universal Time UT1 (before 1972).
    Ut1,
}

impl CivilScale {
    /// The name printed in JSON (`"UTC"`, `"UT1"`) and in tables.
    pub fn name(self) -> &'static str {
        match self {
            CivilScale::Utc => "UTC",
            CivilScale::Ut1 => "UT1",
        }
    }
}

/// TAI − UTC (seconds) at the UTC Julian date `jd_utc`; `None` before 1972.
pub fn tai_minus_utc(jd_utc: f64) -> Option<f64> {
    LEAP_SECONDS.iter().rev().find(|(start, _)| jd_utc >= *start).map(|&(_, s)| s)
}

/// UT1 − UTC (seconds) at the UTC Julian date `jd_utc`; `None` before 1972 (see the module
/// documentation for the rule after the IERS table).
pub fn ut1_minus_utc(jd_utc: f64) -> Option<f64> {
    let tai = tai_minus_utc(jd_utc)?;
    let end_tt = observed_end_jd_tt();
    let tt = jd_utc + (32.184 + tai) / 86_400.0;
    let model = DeltaTModel::Smh2016;
    if tt <= end_tt {
        return Some(32.184 + tai - model.at_tt(tt).seconds);
    }
    // Held at the value at the table's end (whose TAI − UTC is the last of the table).
    let last = LEAP_SECONDS[LEAP_SECONDS.len() - 1].1;
    Some(32.184 + last - model.at_tt(end_tt).seconds)
}

/// The scale of a civil clock reading at Julian date `jd` (of that clock; UTC and UT1 differ
/// by less than a second, which does not matter for the 1972 boundary).
pub fn civil_scale(jd: f64) -> CivilScale {
    if jd >= UTC_START_JD {
        CivilScale::Utc
    } else {
        CivilScale::Ut1
    }
}

/// The UT1 Julian date of a civil clock reading `jd_civil` (UTC from 1972, else UT1).
pub fn civil_to_ut1(jd_civil: f64) -> f64 {
    match ut1_minus_utc(jd_civil) {
        Some(d) => jd_civil + d / 86_400.0,
        None => jd_civil,
    }
}

/// The civil clock reading (UTC from 1972, else UT1) of the UT1 Julian date `jd_ut1`, and its
/// scale: the inverse of [`civil_to_ut1`] (to 1 µs; across a leap second, the later side).
pub fn ut1_to_civil(jd_ut1: f64) -> (f64, CivilScale) {
    if jd_ut1 < UTC_START_JD - 2.0 / 86_400.0 {
        return (jd_ut1, CivilScale::Ut1);
    }
    let mut civil = jd_ut1;
    for _ in 0..3 {
        civil = jd_ut1 - ut1_minus_utc(civil).unwrap_or(0.0) / 86_400.0;
    }
    if civil < UTC_START_JD {
        (jd_ut1, CivilScale::Ut1)
    } else {
        (civil, CivilScale::Utc)
    }
}

/// The scale a UT1 instant is printed in ([`ut1_to_civil`]): UTC from 1972, UT1 before.
pub fn scale_of(jd_ut1: f64) -> CivilScale {
    ut1_to_civil(jd_ut1).1
}

/// The scale of the civil times printed for UT1 instants from `jd_ut1_from` to `jd_ut1_to`,
/// for a table header: `UTC`, `UT1`, or `UTC from 1972, UT1 before` for a span across 1972.
pub fn civil_scale_label(jd_ut1_from: f64, jd_ut1_to: f64) -> &'static str {
    match (scale_of(jd_ut1_from), scale_of(jd_ut1_to)) {
        (CivilScale::Utc, CivilScale::Utc) => "UTC",
        (CivilScale::Ut1, CivilScale::Ut1) => "UT1",
        _ => "UTC from 1972, UT1 before",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leap_seconds_and_ut1_minus_utc() {
        assert_eq!(tai_minus_utc(2_441_317.4), None);
        assert_eq!(tai_minus_utc(2_441_317.5), Some(10.0));
        assert_eq!(tai_minus_utc(2_457_754.499_9), Some(36.0));
        assert_eq!(tai_minus_utc(2_461_041.5), Some(37.0));
        // IERS Bulletin A/B values of UT1 − UTC (s): 2000-01-01 +0.3554, 2017-01-01 +0.5924
        // (just after the leap second), 2020-01-01 −0.1772; the model's monthly sampling
        // of ΔT keeps it within about 0.05 s.
        for (jd, want) in [(2_451_544.5, 0.3554), (2_457_754.5, 0.5924), (2_458_849.5, -0.1772)] {
            let got = ut1_minus_utc(jd).unwrap_or(f64::NAN);
            assert!((got - want).abs() < 0.05, "JD {jd}: UT1−UTC {got} vs {want}");
        }
        // Always within the 0.9 s that leap seconds guarantee, from 1972 to 2500.
        let mut jd = UTC_START_JD;
        while jd < 2_634_166.5 {
            let d = ut1_minus_utc(jd).unwrap_or(f64::NAN);
            assert!(d.abs() < 0.95, "JD {jd}: UT1−UTC {d}");
            jd += 37.3;
        }
    }

    #[test]
    fn leap_second_table_against_skyfield() {
        // tests/data/utc_leap_seconds.csv: skyfield 1.55's leap-second table (IERS), each date
        // at 0h UTC and its TAI − UTC.
        let text = include_str!("../tests/data/utc_leap_seconds.csv");
        let mut n = 0;
        for l in text.lines().filter(|l| !l.starts_with('#') && !l.starts_with("utc")) {
            let f: Vec<&str> = l.split(',').collect();
            let (Some(iso), Some(v)) = (f.first(), f.get(1).and_then(|x| x.trim().parse::<f64>().ok())) else {
                continue;
            };
            let t = crate::time::parse_time(iso, crate::calendar::Calendar::Gregorian).expect("date");
            let jd = crate::calendar::Calendar::Gregorian.jd(t.date, t.seconds).expect("date");
            assert_eq!(tai_minus_utc(jd), Some(v), "{iso}");
            assert_eq!(tai_minus_utc(jd - 1e-6), if v == 10.0 { None } else { Some(v - 1.0) }, "{iso}");
            n += 1;
        }
        assert_eq!(n, LEAP_SECONDS.len());
    }

    #[test]
    fn civil_round_trips() {
        for jd in [2_400_000.3, 2_441_317.5, 2_451_545.0, 2_457_754.5 + 1e-3, 2_461_041.7, 2_700_000.25] {
            let ut1 = civil_to_ut1(jd);
            let (back, scale) = ut1_to_civil(ut1);
            assert!((back - jd).abs() * 86_400.0 < 1e-5, "{jd}: {back}");
            assert_eq!(scale, civil_scale(jd));
        }
        assert_eq!(civil_to_ut1(2_000_000.0), 2_000_000.0, "before 1972 the clock is UT1");
    }
}
