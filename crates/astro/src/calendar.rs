//! Civil calendars and Julian day numbers.
//!
//! Dates use astronomical year numbering (year 0 = 1 BCE, −4799 = 4800 BCE). The default
//! [`Calendar::Standard`] is the Julian calendar before 1582-10-15 and the Gregorian from then
//! on (as Stellarium and the astronomical literature use); the proleptic calendars are there for
//! users who want one calendar throughout.
//!
//! The conversions are Fliegel & Van Flandern's integer algorithms (1968, Comm. ACM 11, 657; in
//! the form of Richards 2013, *Explanatory Supplement* 3rd ed., §15.11), written with floor
//! division so that they hold for every year, negative ones included.

/// Which calendar a civil date is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Calendar {
    /// Julian before 1582-10-15 (Gregorian), Gregorian from then on.
    #[default]
    Standard,
    /// The Gregorian calendar for all dates (proleptic before 1582).
    Gregorian,
    /// The Julian calendar for all dates.
    Julian,
}

impl Calendar {
    /// The name of the calendar a date at Julian day number `jdn` is written in: `Julian` or
    /// `Gregorian` (for [`Calendar::Standard`], which one depends on the date), or
    /// `proleptic Gregorian` / `proleptic Julian` where that calendar is used outside its era.
    pub fn name_at(self, jdn: i64) -> &'static str {
        match self {
            Calendar::Standard if jdn < GREGORIAN_START_JDN => "Julian",
            Calendar::Standard => "Gregorian",
            Calendar::Gregorian if jdn < GREGORIAN_START_JDN => "proleptic Gregorian",
            Calendar::Gregorian => "Gregorian",
            Calendar::Julian if jdn >= GREGORIAN_START_JDN => "proleptic Julian",
            Calendar::Julian => "Julian",
        }
    }
}

/// A year in the historians' form beside the astronomical one: `4900 BCE` for −4899, `1 BCE`
/// for 0, `2026 CE` for 2026 (there is no year 0 in that count).
pub fn era_year(year: i64) -> String {
    if year <= 0 {
        format!("{} BCE", 1 - year)
    } else {
        format!("{year} CE")
    }
}

/// A civil date.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Date {
    /// Astronomical year (0 = 1 BCE).
    pub year: i64,
    /// Month 1–12.
    pub month: u32,
    /// Day of the month, from 1.
    pub day: u32,
}

/// Julian day number of 1582-10-15 (Gregorian), the first day of the Gregorian calendar.
pub const GREGORIAN_START_JDN: i64 = 2_299_161;

#[inline]
fn fdiv(a: i64, b: i64) -> i64 {
    a.div_euclid(b)
}

/// True when `year` is a leap year in the Julian calendar.
pub fn is_julian_leap(year: i64) -> bool {
    year.rem_euclid(4) == 0
}

/// True when `year` is a leap year in the Gregorian calendar.
pub fn is_gregorian_leap(year: i64) -> bool {
    year.rem_euclid(4) == 0 && (year.rem_euclid(100) != 0 || year.rem_euclid(400) == 0)
}

fn month_length(month: u32, leap: bool) -> u32 {
    match month {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if leap => 29,
        2 => 28,
        _ => 0,
    }
}

fn jdn_gregorian(d: Date) -> i64 {
    let (y, m) = (d.year, d.month as i64);
    let a = fdiv(14 - m, 12);
    let y2 = y + 4800 - a;
    let m2 = m + 12 * a - 3;
    d.day as i64 + fdiv(153 * m2 + 2, 5) + 365 * y2 + fdiv(y2, 4) - fdiv(y2, 100) + fdiv(y2, 400) - 32045
}

fn jdn_julian(d: Date) -> i64 {
    let (y, m) = (d.year, d.month as i64);
    let a = fdiv(14 - m, 12);
    let y2 = y + 4800 - a;
    let m2 = m + 12 * a - 3;
    d.day as i64 + fdiv(153 * m2 + 2, 5) + 365 * y2 + fdiv(y2, 4) - 32083
}

fn from_jdn(j: i64, gregorian: bool) -> Date {
    let (b, c) = if gregorian {
        let a = j + 32044;
        let b = fdiv(4 * a + 3, 146_097);
        (b, a - fdiv(146_097 * b, 4))
    } else {
        (0, j + 32082)
    };
    let d = fdiv(4 * c + 3, 1461);
    let e = c - fdiv(1461 * d, 4);
    let m = fdiv(5 * e + 2, 153);
    Date {
        year: 100 * b + d - 4800 + fdiv(m, 10),
        month: (m + 3 - 12 * fdiv(m, 10)) as u32,
        day: (e - fdiv(153 * m + 2, 5) + 1) as u32,
    }
}

/// Why a date does not exist.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DateError {
    /// Month outside 1–12.
    #[error("month {0} does not exist (1–12)")]
    Month(u32),
    /// Day outside the month.
    #[error("day {day} does not exist in month {month} of year {year} ({calendar} calendar, {len} days)")]
    Day {
        /// Astronomical year.
        year: i64,
        /// Month.
        month: u32,
        /// Day.
        day: u32,
        /// Days in that month.
        len: u32,
        /// Which calendar applied.
        calendar: &'static str,
    },
    /// One of the ten days dropped by the Gregorian reform.
    #[error("1582-10-{0:02} does not exist: October 5–14, 1582 were skipped by the Gregorian reform (use --calendar gregorian or julian for a proleptic calendar)")]
    ReformGap(u32),
}

impl Calendar {
    /// Which calendar applies to `date` written in this calendar: true for Gregorian.
    fn is_gregorian_for(self, d: Date) -> bool {
        match self {
            Calendar::Gregorian => true,
            Calendar::Julian => false,
            Calendar::Standard => (d.year, d.month, d.day) >= (1582, 10, 15),
        }
    }

    /// Number of days in `month` of `year` (0 for a month outside 1–12). In the standard
    /// calendar, October 1582 has 31 day numbers of which 5–14 do not exist.
    pub fn days_in_month(self, year: i64, month: u32) -> u32 {
        let greg = self.is_gregorian_for(Date { year, month, day: 28 });
        month_length(month, if greg { is_gregorian_leap(year) } else { is_julian_leap(year) })
    }

    /// Julian day number (the JD of noon) of a date; an error for a date that does not exist.
    pub fn jdn(self, d: Date) -> Result<i64, DateError> {
        if !(1..=12).contains(&d.month) {
            return Err(DateError::Month(d.month));
        }
        let len = self.days_in_month(d.year, d.month);
        if d.day < 1 || d.day > len {
            let calendar = if self.is_gregorian_for(d) { "Gregorian" } else { "Julian" };
            return Err(DateError::Day { year: d.year, month: d.month, day: d.day, len, calendar });
        }
        if self == Calendar::Standard && (d.year, d.month) == (1582, 10) && (5..=14).contains(&d.day) {
            return Err(DateError::ReformGap(d.day));
        }
        Ok(if self.is_gregorian_for(d) { jdn_gregorian(d) } else { jdn_julian(d) })
    }

    /// The date of Julian day number `jdn` (the day that contains JD `jdn` at noon).
    pub fn date(self, jdn: i64) -> Date {
        let greg = match self {
            Calendar::Gregorian => true,
            Calendar::Julian => false,
            Calendar::Standard => jdn >= GREGORIAN_START_JDN,
        };
        from_jdn(jdn, greg)
    }

    /// Julian date of `date` at `seconds` after midnight (of the same time scale as the
    /// result: UT in, JD UT out).
    pub fn jd(self, d: Date, seconds: f64) -> Result<f64, DateError> {
        Ok(self.jdn(d)? as f64 - 0.5 + seconds / 86_400.0)
    }

    /// Date and seconds after midnight of Julian date `jd`.
    pub fn date_time(self, jd: f64) -> (Date, f64) {
        let j = (jd + 0.5).floor();
        let secs = (jd + 0.5 - j) * 86_400.0;
        (self.date(j as i64), secs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn era_years_and_calendar_names() {
        assert_eq!(era_year(-4899), "4900 BCE");
        assert_eq!(era_year(0), "1 BCE");
        assert_eq!(era_year(1), "1 CE");
        assert_eq!(Calendar::Standard.name_at(GREGORIAN_START_JDN - 1), "Julian");
        assert_eq!(Calendar::Standard.name_at(GREGORIAN_START_JDN), "Gregorian");
        assert_eq!(Calendar::Gregorian.name_at(0), "proleptic Gregorian");
        assert_eq!(Calendar::Julian.name_at(2_461_000), "proleptic Julian");
    }

    fn d(year: i64, month: u32, day: u32) -> Date {
        Date { year, month, day }
    }

    #[test]
    fn meeus_table_7a() {
        // Meeus, Astronomical Algorithms (2nd ed.), ch. 7, Table 7.a and examples 7.a, 7.b.
        let cases: [(i64, u32, f64, f64); 19] = [
            (2000, 1, 1.5, 2451545.0),
            (1999, 1, 1.0, 2451179.5),
            (1987, 1, 27.0, 2446822.5),
            (1987, 6, 19.5, 2446966.0),
            (1988, 1, 27.0, 2447187.5),
            (1988, 6, 19.5, 2447332.0),
            (1900, 1, 1.0, 2415020.5),
            (1600, 1, 1.0, 2305447.5),
            (1600, 12, 31.0, 2305812.5),
            (837, 4, 10.3, 2026871.8),
            (-123, 12, 31.0, 1676496.5),
            (-122, 1, 1.0, 1676497.5),
            (-1000, 7, 12.5, 1356001.0),
            (-1000, 2, 29.0, 1355866.5),
            (-1001, 8, 17.9, 1355671.4),
            (-4712, 1, 1.5, 0.0),
            (1957, 10, 4.81, 2436116.31),
            (333, 1, 27.5, 1842713.0),
            (-584, 5, 28.63, 1507900.13),
        ];
        for (y, m, day, jd) in cases {
            let whole = day.floor();
            let got = Calendar::Standard.jd(d(y, m, whole as u32), (day - whole) * 86400.0).expect("valid");
            assert!((got - jd).abs() < 1e-6, "{y}-{m}-{day}: {got} != {jd}");
            let (back, secs) = Calendar::Standard.date_time(jd);
            assert_eq!(back, d(y, m, whole as u32), "{jd}");
            assert!((secs - (day - whole) * 86400.0).abs() < 1e-3, "{jd}: {secs}");
        }
    }

    #[test]
    fn reform_and_round_trips() {
        // The day after 1582-10-04 (Julian) is 1582-10-15 (Gregorian).
        let a = Calendar::Standard.jdn(d(1582, 10, 4)).expect("valid");
        assert_eq!(Calendar::Standard.jdn(d(1582, 10, 15)), Ok(a + 1));
        assert_eq!(Calendar::Standard.jdn(d(1582, 10, 10)), Err(DateError::ReformGap(10)));
        assert!(Calendar::Gregorian.jdn(d(1582, 10, 10)).is_ok());
        assert!(Calendar::Standard.jdn(d(1900, 2, 29)).is_err(), "1900 is not a Gregorian leap year");
        assert!(Calendar::Standard.jdn(d(1500, 2, 29)).is_ok(), "1500 is a Julian leap year");
        assert!(Calendar::Standard.jdn(d(-4800, 2, 29)).is_ok(), "−4800 ≡ 0 mod 4");
        assert_eq!(Calendar::Standard.jdn(d(2026, 13, 1)), Err(DateError::Month(13)));
        // Every day over ±7000 years converts back to itself, in all three calendars, and
        // consecutive day numbers are consecutive dates.
        for cal in [Calendar::Standard, Calendar::Gregorian, Calendar::Julian] {
            let mut prev = cal.date(-900_000);
            for j in -899_999..5_000_000i64 {
                let date = cal.date(j);
                assert_eq!(cal.jdn(date), Ok(j), "{cal:?} {date:?}");
                let next_ok = date.day == prev.day + 1
                    || (date.day == 1 && (date.month == prev.month % 12 + 1))
                    || (cal == Calendar::Standard && j == GREGORIAN_START_JDN);
                assert!(next_ok, "{cal:?}: {prev:?} → {date:?}");
                prev = date;
            }
        }
    }
}
