//! ΔT = TT − UT1, with its 1-σ uncertainty.
//!
//! - 1973 to the end of the IERS table (2027): the observed values (IERS finals2000A daily
//!   series, sampled monthly and interpolated linearly; its last months are IERS predictions).
//! - −720 to 1973: the cubic spline of Table S15.2020, Morrison, Stephenson, Hohenkerk &
//!   Zawilski (2021), Proc. R. Soc. A 477, 20200776 — the update of Stephenson, Morrison &
//!   Hohenkerk (2016), Proc. R. Soc. A 472, 20160404 (SMH 2016).
//! - Before −1520 and after the IERS table + 800 years: the SMH 2016 long-term parabola
//!   ΔT = −320 s + 32.5 s·u², u = (year − 1825)/100.
//! - Between them: cubic Hermite patches 800 years wide that match value and slope at both
//!   ends. They are not in the papers; skyfield 1.55 joins its curve the same way, so both agree.
//!
//! The uncertainty follows the table of 1-σ values that HM Nautical Almanac Office publishes with
//! SMH 2016 / Morrison et al. 2021 (astro.ukho.gov.uk/nao/lvm/, −2000 … +2500; as transcribed by
//! Y.-T. Liu's `DeltaT` package), interpolated linearly; outside it the quadratics
//! σ = 0.74 s·t² (before −2000) and 2.2 s·t² (after 2500), t = (year − 1825)/100, which continue
//! the table. In the observed era σ is 1 ms (the monthly interpolation). For dates before the
//! telescope the uncertainty of ΔT dominates the error of any clock time computed here: at
//! −4800, σ ≈ 0.74·66.25² s ≈ 3250 s ≈ 54 minutes (the Earth turns 13.5° in that time).

use std::sync::OnceLock;

/// Where a value of ΔT comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeltaTSource {
    /// IERS observations (or their short-term prediction at the table's end).
    Observed,
    /// The Table S15.2020 spline.
    Spline,
    /// A join between the spline or the observations and the long-term parabola.
    Join,
    /// The SMH 2016 long-term parabola.
    Parabola,
    /// Set by the user.
    User,
}

/// ΔT at an instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeltaT {
    /// TT − UT1 in seconds.
    pub seconds: f64,
    /// 1-σ uncertainty in seconds (0 for a user-set value).
    pub sigma_s: f64,
    /// Which part of the model gave it.
    pub source: DeltaTSource,
}

/// How ΔT is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum DeltaTModel {
    /// The model of this module.
    #[default]
    Smh2016,
    /// A fixed value in seconds set by the user (`--delta-t`).
    Fixed(f64),
}

impl DeltaTModel {
    /// ΔT at Julian date `jd_tt` (TT).
    pub fn at_tt(self, jd_tt: f64) -> DeltaT {
        match self {
            DeltaTModel::Smh2016 => delta_t(jd_tt),
            DeltaTModel::Fixed(s) => DeltaT { seconds: s, sigma_s: 0.0, source: DeltaTSource::User },
        }
    }

    /// ΔT at Julian date `jd_ut` (UT1): solved for the TT instant, TT = UT1 + ΔT(TT).
    pub fn at_ut(self, jd_ut: f64) -> DeltaT {
        let mut d = self.at_tt(jd_ut);
        for _ in 0..3 {
            d = self.at_tt(jd_ut + d.seconds / 86_400.0);
        }
        d
    }
}

struct Tables {
    /// (k_i, k_i+1, a0, a1, a2, a3).
    spline: Vec<[f64; 6]>,
    /// (year, ΔT) monthly.
    observed: Vec<(f64, f64)>,
}

fn tables() -> &'static Tables {
    static T: OnceLock<Tables> = OnceLock::new();
    T.get_or_init(|| {
        let rows = |text: &'static str| {
            text.lines()
                .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
                .map(|l| l.split(',').map(|x| x.trim().parse::<f64>().unwrap_or(f64::NAN)).collect::<Vec<f64>>())
        };
        let spline: Vec<[f64; 6]> = rows(include_str!("../data/delta_t_s15_2020.csv"))
            .filter(|r| r.len() == 6)
            .map(|r| [r[0], r[1], r[5], r[4], r[3], r[2]])
            .collect();
        let observed: Vec<(f64, f64)> = rows(include_str!("../data/delta_t_iers_monthly.csv"))
            .filter(|r| r.len() == 2)
            .map(|r| (julian_year(r[0]), r[1]))
            .collect();
        let mut spline: Vec<[f64; 6]> = spline;
        // The spline segment in which the observations start is bent (its linear term changed)
        // to end exactly on the first observed value, as skyfield does; otherwise a 0.25 s step
        // would show in 1973.
        if let Some(&(y0, v0)) = observed.first() {
            if let Some(seg) = spline.iter_mut().find(|s| s[0] <= y0 && y0 < s[1]) {
                let t = (y0 - seg[0]) / (seg[1] - seg[0]);
                if t > 0.0 {
                    let (v, _) = spline_eval(seg, y0);
                    seg[3] += (v0 - v) / t;
                }
            }
        }
        Tables { spline, observed }
    })
}

/// The TT Julian date of the last observed (IERS) value of ΔT in the table: after it, ΔT is
/// the join toward the long-term parabola.
pub fn observed_end_jd_tt() -> f64 {
    tables().observed.last().map_or(2_441_714.5, |&(year, _)| 2_451_545.0 + (year - 2000.0) * 365.25)
}

/// Julian epoch of a TT Julian date.
fn julian_year(jd_tt: f64) -> f64 {
    2000.0 + (jd_tt - 2_451_545.0) / 365.25
}

/// The SMH 2016 long-term parabola and its slope (s, s/yr) at `year`.
fn parabola(year: f64) -> (f64, f64) {
    let u = (year - 1825.0) / 100.0;
    (-320.0 + 32.5 * u * u, 2.0 * 32.5 * u / 100.0)
}

/// Cubic Hermite interpolation between (x0, y0, slope d0) and (x1, y1, d1).
fn hermite(x: f64, x0: f64, y0: f64, d0: f64, x1: f64, y1: f64, d1: f64) -> f64 {
    let h = x1 - x0;
    let t = (x - x0) / h;
    let (t2, t3) = (t * t, t * t * t);
    (2.0 * t3 - 3.0 * t2 + 1.0) * y0 + (t3 - 2.0 * t2 + t) * h * d0 + (-2.0 * t3 + 3.0 * t2) * y1 + (t3 - t2) * h * d1
}

const JOIN_YEARS: f64 = 800.0;

/// Value and slope (s, s/yr) of the spline segment `s` at `year`.
fn spline_eval(s: &[f64; 6], year: f64) -> (f64, f64) {
    let w = s[1] - s[0];
    let t = (year - s[0]) / w;
    let v = s[2] + t * (s[3] + t * (s[4] + t * s[5]));
    let d = (s[3] + t * (2.0 * s[4] + 3.0 * t * s[5])) / w;
    (v, d)
}

/// 1-σ of ΔT (seconds) from the HMNAO table, interpolated linearly.
fn sigma_table(year: f64) -> f64 {
    const T: [(f64, f64); 43] = [
        (-2000.0, 1080.0),
        (-1600.0, 720.0),
        (-900.0, 360.0),
        (-720.0, 180.0),
        (-700.0, 170.0),
        (-600.0, 160.0),
        (-500.0, 150.0),
        (-400.0, 130.0),
        (-300.0, 120.0),
        (-200.0, 110.0),
        (-100.0, 100.0),
        (0.0, 90.0),
        (100.0, 80.0),
        (200.0, 70.0),
        (300.0, 60.0),
        (400.0, 50.0),
        (500.0, 40.0),
        (700.0, 30.0),
        (800.0, 25.0),
        (900.0, 20.0),
        (1000.0, 15.0),
        (1620.0, 20.0),
        (1660.0, 15.0),
        (1670.0, 10.0),
        (1680.0, 5.0),
        (1730.0, 2.0),
        (1770.0, 1.0),
        (1800.0, 0.5),
        (1802.0, 0.4),
        (1805.0, 0.3),
        (1809.0, 0.2),
        (1831.0, 0.1),
        (1870.0, 0.05),
        (2022.0, 0.1),
        (2023.0, 1.0),
        (2030.0, 2.0),
        (2040.0, 4.0),
        (2050.0, 6.0),
        (2100.0, 10.0),
        (2200.0, 20.0),
        (2300.0, 30.0),
        (2400.0, 50.0),
        (2500.0, 100.0),
    ];
    let t = (year - 1825.0) / 100.0;
    if year <= T[0].0 {
        return 0.74 * t * t;
    }
    if year >= T[T.len() - 1].0 {
        return 2.2 * t * t;
    }
    let i = T.partition_point(|(y, _)| *y <= year);
    let (a, b) = (T[i - 1], T[i]);
    a.1 + (b.1 - a.1) * (year - a.0) / (b.0 - a.0)
}

/// ΔT (SMH 2016 / Morrison et al. 2021 with IERS observations) at Julian date `jd_tt` (TT).
pub fn delta_t(jd_tt: f64) -> DeltaT {
    let tab = tables();
    let year = julian_year(jd_tt);
    let (obs0, obs1) = match (tab.observed.first(), tab.observed.last()) {
        (Some(a), Some(b)) => (*a, *b),
        _ => ((1973.0, 43.4), (1973.0, 43.4)),
    };
    let first = tab.spline.first().copied().unwrap_or([-720.0, -100.0, 0.0, 0.0, 0.0, 0.0]);
    let sigma = sigma_table(year);
    if year >= obs0.0 && year <= obs1.0 {
        let i = tab.observed.partition_point(|(y, _)| *y <= year).clamp(1, tab.observed.len() - 1);
        let (a, b) = (tab.observed[i - 1], tab.observed[i]);
        let v = if b.0 > a.0 { a.1 + (b.1 - a.1) * (year - a.0) / (b.0 - a.0) } else { a.1 };
        // Observed to ~1 ms; the last months of the table are predictions.
        let s = if year > obs1.0 - 1.0 { 0.01 } else { 0.001 };
        return DeltaT { seconds: v, sigma_s: s, source: DeltaTSource::Observed };
    }
    if year > obs1.0 {
        // Join the end of the observations (value, slope over its last year) to the parabola.
        let x1 = ((obs1.0 + JOIN_YEARS) / 100.0).floor() * 100.0;
        if year < x1 {
            let back = tab.observed.iter().rev().find(|(y, _)| *y <= obs1.0 - 1.0).copied().unwrap_or(obs0);
            let slope = if obs1.0 > back.0 { (obs1.1 - back.1) / (obs1.0 - back.0) } else { 0.0 };
            let (p1, d1) = parabola(x1);
            let v = hermite(year, obs1.0, obs1.1, slope, x1, p1, d1);
            return DeltaT { seconds: v, sigma_s: sigma.max(0.01), source: DeltaTSource::Join };
        }
        return DeltaT { seconds: parabola(year).0, sigma_s: sigma, source: DeltaTSource::Parabola };
    }
    if year >= first[0] {
        let i = tab.spline.partition_point(|s| s[0] <= year).clamp(1, tab.spline.len());
        let (v, _) = spline_eval(&tab.spline[i - 1], year);
        return DeltaT { seconds: v, sigma_s: sigma, source: DeltaTSource::Spline };
    }
    let x0 = first[0] - JOIN_YEARS;
    if year >= x0 {
        let (p0, d0) = parabola(x0);
        let (s1, d1) = spline_eval(&first, first[0]);
        let v = hermite(year, x0, p0, d0, first[0], s1, d1);
        return DeltaT { seconds: v, sigma_s: sigma, source: DeltaTSource::Join };
    }
    DeltaT { seconds: parabola(year).0, sigma_s: sigma, source: DeltaTSource::Parabola }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn jd_of_year(y: f64) -> f64 {
        2_451_545.0 + (y - 2000.0) * 365.25
    }

    #[test]
    fn agrees_with_skyfield_where_both_use_the_published_curves() {
        // tests/data/delta_t_reference.csv: skyfield 1.55's ΔT (an independent implementation of
        // the same papers and IERS data).
        let text = include_str!("../tests/data/delta_t_reference.csv");
        let mut n = 0;
        for l in text.lines().filter(|l| !l.starts_with('#') && !l.starts_with("year")) {
            let f: Vec<&str> = l.split(',').collect();
            let (dt, jd, seg): (f64, f64, &str) = (f[1].parse().expect("dt"), f[3].parse().expect("jd"), f[4]);
            let ours = delta_t(jd);
            // Skyfield bends the last spline segment before 1973 to meet its daily table: allow 0.1 s there.
            let tol = match seg {
                "iers_daily" => 0.005,
                "table_s15_2020" => 0.1,
                "skyfield_patch" => 1.0,
                _ => 1e-6 * dt.abs().max(1.0),
            };
            assert!((ours.seconds - dt).abs() <= tol, "{l}: ours {ours:?}");
            n += 1;
        }
        assert!(n > 50);
    }

    #[test]
    fn published_spline_values_and_parabola() {
        // Table S15.2020's first knot (a0 of segment 1) and SMH 2016's parabola at −2000.
        assert!((delta_t(jd_of_year(-720.0)).seconds - 20371.848).abs() < 1e-6);
        assert_eq!(delta_t(jd_of_year(-720.0)).source, DeltaTSource::Spline);
        let u = (-2000.0 - 1825.0) / 100.0;
        let d = delta_t(jd_of_year(-2000.0));
        assert!((d.seconds - (-320.0 + 32.5 * u * u)).abs() < 1e-6 && d.source == DeltaTSource::Parabola);
        // J2000.0: IERS gives 63.83 s.
        let d = delta_t(2_451_545.0);
        assert!((d.seconds - 63.83).abs() < 0.01 && d.source == DeltaTSource::Observed, "{d:?}");
    }

    #[test]
    fn continuous_and_uncertainty_grows_into_the_past() {
        // A seam (a jump in value) shows as a large second difference; the curves themselves
        // bend by well under 0.1 s over a quarter year anywhere in ±5000 years.
        let v = |y: f64| delta_t(jd_of_year(y));
        let h = 0.25;
        let mut y = -5000.0;
        while y < 5000.0 {
            let d = v(y);
            assert!(d.seconds.is_finite() && d.sigma_s.is_finite() && d.sigma_s >= 0.0);
            let second = v(y + h).seconds - 2.0 * d.seconds + v(y - h).seconds;
            assert!(second.abs() < 0.1, "seam at {y}: second difference {second} s");
            y += h;
        }
        let s = |y: f64| delta_t(jd_of_year(y)).sigma_s;
        assert!(s(-4800.0) > s(-2000.0) && s(-2000.0) > s(0.0) && s(0.0) > s(1600.0) && s(1600.0) > s(1900.0));
        assert!((s(-2000.0) - 1080.0).abs() < 5.0 && (s(0.0) - 90.0).abs() < 1e-9);
        assert!(s(2000.0) <= 0.001);
    }

    #[test]
    fn user_value_and_ut_argument() {
        let d = DeltaTModel::Fixed(42.0).at_ut(2_451_545.0);
        assert_eq!((d.seconds, d.sigma_s, d.source), (42.0, 0.0, DeltaTSource::User));
        // At UT, ΔT is evaluated at TT = UT + ΔT: the difference matters only in the far past.
        let ut = jd_of_year(-3000.0);
        let d = DeltaTModel::Smh2016.at_ut(ut);
        let tt = ut + d.seconds / 86_400.0;
        assert!((delta_t(tt).seconds - d.seconds).abs() < 1e-6);
    }
}
