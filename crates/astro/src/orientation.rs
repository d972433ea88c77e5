//! Earth orientation: long-term precession, nutation, obliquity and sidereal time.
//!
//! - Precession: Vondrák, Capitaine & Wallace (2011), A&A 534, A22, valid for ±200 000 years
//!   (SOFA `iauLtp`, through `sofars::pnp::ltp`); the IAU 2006 polynomials are not used, since
//!   they fail outside a few millennia.
//! - Mean obliquity of date: the angle between the long-term ecliptic pole (`iauLtpecl`) and
//!   equator pole (`iauLtpequ`) of the same model.
//! - Nutation: IAU 2000B (McCarthy & Luzum 2003; `iauNut00b`), 1 mas accuracy in the modern
//!   era; its periodic terms stay bounded (±17″) over ±5000 years, while the slow drift of their
//!   arguments makes them only approximately right in the far past.
//! - Sidereal time: the Earth rotation angle (IERS 2003, `iauEra00`, from UT1) minus the
//!   equation of the origins (`iauEors`) of the long-term precession–nutation matrix, with the
//!   CIO locator s of [`cio_locator`] (from its defining integral along the long-term
//!   precession, not the IAU 2006 series `iauS06`, which holds only for a few centuries), so
//!   GAST = ERA − EO holds at every epoch of the span. s grows to −3 220″ at −2500 and
//!   −11 100″ at −4900: without it the ancient sky would be turned by up to 3°.
//!
//! Frames: vectors of the J2000 dynamical mean equator and equinox (what VSOP87/ELP give after
//! their ecliptic → equator rotation) go through [`Orientation::true_of_date`] to the true
//! equator and equinox of date.

/// A 3×3 rotation matrix, row-major (SOFA's layout).
pub type Mat3 = [[f64; 3]; 3];

/// Arcseconds in a radian.
pub const ARCSEC: f64 = std::f64::consts::PI / (180.0 * 3600.0);

/// Matrix × vector.
pub fn mxv(m: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

/// Transposed matrix × vector (the inverse rotation).
pub fn mtxv(m: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2])
}

/// Matrix product a · b.
pub fn mxm(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut r = [[0.0; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}

/// Rotation about x by `a` radians (SOFA `iauRx`: rotates the frame, i.e. a vector's
/// coordinates change as if the vector turned by −a).
pub fn rx(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]]
}

/// Rotation about z by `a` radians (SOFA `iauRz`, frame rotation).
pub fn rz(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    [[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]
}

/// Mean obliquity of the J2000 ecliptic used to turn VSOP87/ELP J2000 ecliptic coordinates
/// into equatorial ones: 84381.406″ (IAU 2006, Capitaine et al. 2003), radians.
pub const EPS0: f64 = 84381.406 * ARCSEC;

/// Earth orientation at one instant (TT).
#[derive(Debug, Clone, Copy)]
pub struct Orientation {
    /// Julian date, TT.
    pub jd_tt: f64,
    /// Long-term precession matrix, J2000 mean equator → mean equator of date.
    pub precession: Mat3,
    /// Nutation matrix, mean → true equator of date.
    pub nutation: Mat3,
    /// Precession then nutation: J2000 mean equator → true equator and equinox of date.
    pub true_of_date: Mat3,
    /// Mean obliquity of date (long-term), radians.
    pub eps_mean: f64,
    /// Nutation in longitude Δψ, radians.
    pub dpsi: f64,
    /// Nutation in obliquity Δε, radians.
    pub deps: f64,
    /// Equation of the origins (ERA − GAST), radians.
    pub eo: f64,
}

/// Angle between two unit vectors, radians.
fn angle(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let c = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt().atan2(d)
}

impl Orientation {
    /// Computes precession, nutation, obliquity and the equation of the origins at `jd_tt`.
    pub fn at(jd_tt: f64) -> Orientation {
        let epj = 2000.0 + (jd_tt - 2_451_545.0) / 365.25;
        let precession = sofars::pnp::ltp(epj);
        let eps_mean = angle(sofars::pnp::ltpecl(epj), sofars::pnp::ltpequ(epj));
        let (dpsi, deps) = sofars::pnp::nut00b(2_451_545.0, jd_tt - 2_451_545.0);
        let nutation = sofars::pnp::numat(eps_mean, dpsi, deps);
        let true_of_date = mxm(&nutation, &precession);
        let eo = sofars::pnp::eors(&true_of_date, cio_locator(epj, &precession, &true_of_date));
        Orientation { jd_tt, precession, nutation, true_of_date, eps_mean, dpsi, deps, eo }
    }

    /// The orientation at `jd_tt` interpolated linearly between exact values at nodes every
    /// quarter day (TT), kept in a per-thread cache. The interpolation error is below 0.001″ (the
    /// fastest nutation term of note, 0.23″ with a 13.66-day period, bends by A·ω²h²/8 over a
    /// quarter day), and the cost, once the nodes of a span are computed, is a few multiplications.
    pub fn interpolated(jd_tt: f64) -> Orientation {
        use std::cell::RefCell;
        use std::collections::HashMap;
        const H: f64 = 0.25;
        thread_local! {
            static CACHE: RefCell<HashMap<i64, Orientation>> = RefCell::new(HashMap::new());
        }
        if !jd_tt.is_finite() {
            return Orientation::at(jd_tt);
        }
        let k = (jd_tt / H).floor();
        let f = jd_tt / H - k;
        let node = |i: i64| {
            CACHE.with(|c| {
                let mut c = c.borrow_mut();
                if c.len() > 20_000 {
                    c.clear();
                }
                *c.entry(i).or_insert_with(|| Orientation::at(i as f64 * H))
            })
        };
        let (a, b) = (node(k as i64), node(k as i64 + 1));
        let lerp = |x: f64, y: f64| x + (y - x) * f;
        let mat = |x: &Mat3, y: &Mat3| {
            let mut m = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    m[i][j] = lerp(x[i][j], y[i][j]);
                }
            }
            m
        };
        Orientation {
            jd_tt,
            precession: mat(&a.precession, &b.precession),
            nutation: mat(&a.nutation, &b.nutation),
            true_of_date: mat(&a.true_of_date, &b.true_of_date),
            eps_mean: lerp(a.eps_mean, b.eps_mean),
            dpsi: lerp(a.dpsi, b.dpsi),
            deps: lerp(a.deps, b.deps),
            eo: lerp(a.eo, b.eo),
        }
    }

    /// True obliquity of date ε = ε_mean + Δε, radians.
    pub fn eps_true(&self) -> f64 {
        self.eps_mean + self.deps
    }

    /// Greenwich apparent sidereal time (radians, [0, 2π)) at `jd_ut1` (UT1), the same instant
    /// as this orientation's TT.
    pub fn gast(&self, jd_ut1: f64) -> f64 {
        (sofars::erst::era00(2_451_545.0, jd_ut1 - 2_451_545.0) - self.eo).rem_euclid(std::f64::consts::TAU)
    }

    /// Greenwich mean sidereal time (radians) at `jd_ut1`: GAST minus the equation of the
    /// equinoxes Δψ cos ε.
    pub fn gmst(&self, jd_ut1: f64) -> f64 {
        (self.gast(jd_ut1) - self.dpsi * self.eps_true().cos()).rem_euclid(std::f64::consts::TAU)
    }
}

/// Julian epochs (TT) of the first and last node of the table of [`cio_locator`]; between them
/// lies the engine's span (−5000 … +5001) with a margin.
const CIO_TABLE_YEARS: (f64, f64) = (-6000.0, 7000.0);

/// Spacing of the nodes of the CIO locator's precession part, Julian years.
const CIO_TABLE_STEP: f64 = 10.0;

/// The CIO locator s (radians) at Julian epoch `epj` (TT), given the long-term precession
/// matrix `precession` and the precession–nutation matrix `true_of_date` of that instant
/// (J2000 mean equator → mean / true equator of date).
///
/// s is defined by Capitaine, Chapront, Lambert & Wallace (2003, A&A 400, 1145, eq. 4; IERS
/// Conventions 2010, eq. 5.12) as s(t) = −∫ (X dY/dt − Y dX/dt) / (1 + Z) dt from J2000, with
/// (X, Y, Z) the celestial intermediate pole in the J2000 frame (the third row of
/// `true_of_date`). Its IAU 2006 series (`iauS06`) is a polynomial fitted over a few centuries;
/// it drifts by minutes of arc in the far past. Here the pole is split into its precession part
/// (Xp, Yp, Zp; Vondrák et al. 2011) and the nutation δX, δY:
/// - the precession part sp(t) = −∫ (Xp Ẏp − Yp Ẋp) / (1 + Zp) dt is integrated once
///   (five-point Gauss–Legendre over 10-year steps from J2000, rates by central differences)
///   into a table with values and rates at every node, read by cubic Hermite interpolation
///   (error < 1 µas against a 1-year step);
/// - the nutation adds, integrating by parts, −(Xp δY − Yp δX) / (1 + Zp) (up to ±10″ in the
///   far past, where Xp, Yp reach 0.5) plus terms that stay below 0.01″ (products of the slow
///   precession rate and the periodic nutation) and a secular nutation-by-nutation term of
///   about 5 mas per century (below 0.4″ over the whole span), both neglected;
/// - plus the constant 94 µas of IAU 2006 (Capitaine et al. 2003, eq. 36), the value at J2000.
///
/// Accuracy against ERFA `iauS06a`, where that series holds (1000 … 3000): see
/// docs/ASTRONOMY.md; the long-term values agree with an independent integration of the full
/// pole (tools/astro-reference/make_earth_rotation.py).
pub fn cio_locator(epj: f64, precession: &Mat3, true_of_date: &Mat3) -> f64 {
    let (xp, yp, zp) = (precession[2][0], precession[2][1], precession[2][2]);
    let (dx, dy) = (true_of_date[2][0] - xp, true_of_date[2][1] - yp);
    0.000_094 * ARCSEC + cio_precession_part(epj) - (xp * dy - yp * dx) / (1.0 + zp)
}

/// The rate ds/dt (radians per Julian year) of the precession part of the CIO locator at `epj`.
fn cio_precession_rate(epj: f64) -> f64 {
    const H: f64 = 0.5;
    let pole = |t: f64| {
        let m = sofars::pnp::ltp(t);
        [m[2][0], m[2][1], m[2][2]]
    };
    let (a, b, c) = (pole(epj - H), pole(epj), pole(epj + H));
    let (xd, yd) = ((c[0] - a[0]) / (2.0 * H), (c[1] - a[1]) / (2.0 * H));
    -(b[0] * yd - b[1] * xd) / (1.0 + b[2])
}

/// The precession part of the CIO locator (radians) at Julian epoch `epj`, from the table.
/// Outside [`CIO_TABLE_YEARS`] (beyond the supported span) the end value is continued with
/// the end rate.
fn cio_precession_part(epj: f64) -> f64 {
    use std::sync::OnceLock;
    // (value, rate per year) at the nodes CIO_TABLE_YEARS.0 + i·STEP.
    static TABLE: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    let table = TABLE.get_or_init(|| {
        let n = ((CIO_TABLE_YEARS.1 - CIO_TABLE_YEARS.0) / CIO_TABLE_STEP).round() as usize;
        let year = |i: usize| CIO_TABLE_YEARS.0 + i as f64 * CIO_TABLE_STEP;
        // Five-point Gauss–Legendre nodes and weights on [−1, 1].
        const GL: [(f64, f64); 5] = [
            (0.0, 0.568_888_888_888_888_9),
            (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (0.906_179_845_938_664, 0.236_926_885_056_189_1),
            (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
        ];
        let integral = |a: f64, b: f64| {
            let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
            GL.iter().map(|&(x, w)| w * cio_precession_rate(m + h * x)).sum::<f64>() * h
        };
        let i0 = ((2000.0 - CIO_TABLE_YEARS.0) / CIO_TABLE_STEP).round() as usize;
        let mut values = vec![0.0; n + 1];
        for i in i0 + 1..=n {
            values[i] = values[i - 1] + integral(year(i - 1), year(i));
        }
        for i in (0..i0).rev() {
            values[i] = values[i + 1] - integral(year(i), year(i + 1));
        }
        values.iter().enumerate().map(|(i, &v)| (v, cio_precession_rate(year(i)))).collect()
    });
    let u = (epj - CIO_TABLE_YEARS.0) / CIO_TABLE_STEP;
    let last = table.len() - 1;
    if !u.is_finite() {
        return f64::NAN;
    }
    if u <= 0.0 {
        return table[0].0 + table[0].1 * (epj - CIO_TABLE_YEARS.0);
    }
    if u >= last as f64 {
        return table[last].0 + table[last].1 * (epj - CIO_TABLE_YEARS.1);
    }
    let i = (u.floor() as usize).min(last - 1);
    let f = u - i as f64;
    let ((p0, m0), (p1, m1)) = (table[i], table[i + 1]);
    let (m0, m1) = (m0 * CIO_TABLE_STEP, m1 * CIO_TABLE_STEP);
    // Cubic Hermite basis.
    let (f2, f3) = (f * f, f * f * f);
    (2.0 * f3 - 3.0 * f2 + 1.0) * p0 + (f3 - 2.0 * f2 + f) * m0 + (-2.0 * f3 + 3.0 * f2) * p1 + (f3 - f2) * m1
}

/// The Earth rotation angle (radians, [0, 2π)) at UT1 `jd_ut`: IERS Conventions 2010 eq. 5.15,
/// θ = 2π (0.779 057 273 264 0 + 0.002 737 811 911 354 48 Du + frac(Du)), Du = JD(UT1) − 2451545.0
/// (SOFA `iauEra00`, written out so that inner loops inline it).
#[inline]
pub fn earth_rotation_angle(jd_ut: f64) -> f64 {
    let du = jd_ut - 2_451_545.0;
    let f = du.rem_euclid(1.0);
    (std::f64::consts::TAU * (f + 0.779_057_273_264_0 + 0.002_737_811_911_354_48 * du))
        .rem_euclid(std::f64::consts::TAU)
}

/// A J2000 ecliptic vector (VSOP87B, ELP/MPP02 frame) in the J2000 mean equatorial frame.
pub fn ecliptic_j2000_to_equatorial(v: [f64; 3]) -> [f64; 3] {
    mtxv(&rx(EPS0), v)
}

/// A true-equator-of-date vector in the true ecliptic and equinox of date, given the true
/// obliquity `eps` (radians).
pub fn equatorial_to_ecliptic(v: [f64; 3], eps: f64) -> [f64; 3] {
    mxv(&rx(eps), v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::excessive_precision)] // SOFA's values as published
    fn sofa_test_values() {
        // SOFA t_sofa_c.c: iauLtp(1666.666) and iauNut00b(2400000.5, 53736.0).
        let rp = sofars::pnp::ltp(1666.666);
        assert!((rp[0][0] - 0.9967044141159213819).abs() < 1e-14);
        assert!((rp[1][2] - -0.1205768842723593346e-2).abs() < 1e-14);
        let (dpsi, deps) = sofars::pnp::nut00b(2400000.5, 53736.0);
        assert!((dpsi - -0.9632552291148362783e-5).abs() < 1e-13);
        assert!((deps - 0.4063197106621159367e-4).abs() < 1e-13);
        // iauEra00(2400000.5, 54388.0) = 0.4022837240028158102.
        assert!((sofars::erst::era00(2400000.5, 54388.0) - 0.4022837240028158102).abs() < 1e-12);
    }

    #[test]
    fn obliquity_against_laskar_1986() {
        // Laskar (1986), A&A 157, 59, eq. 35, valid ±10 000 years: an independent model.
        let laskar = |year: f64| {
            let t = (year - 2000.0) / 10_000.0;
            let c = [-4680.93, -1.55, 1999.25, -51.38, -249.67, -39.05, 7.12, 27.87, 5.79, 2.45];
            let mut s = 84381.448;
            let mut p = 1.0;
            for k in c {
                p *= t;
                s += k * p;
            }
            s
        };
        // Measured differences (Vondrák − Laskar): −17.5″ at −5000, −5.5″ at −3000, under 0.6″
        // from −1000 to +5000; the bounds leave a little room. 17″ of obliquity move a solstice
        // sunrise azimuth at 51° N by about 0.01°.
        for (year, bound) in [
            (-5000.0, 20.0),
            (-3000.0, 6.0),
            (-1000.0, 1.0),
            (0.0, 1.0),
            (1000.0, 1.0),
            (2000.0, 0.1),
            (3000.0, 1.0),
            (5000.0, 1.0),
        ] {
            let o = Orientation::at(2_451_545.0 + (year - 2000.0) * 365.25);
            let ours = o.eps_mean / ARCSEC;
            assert!((ours - laskar(year)).abs() < bound, "{year}: {ours} vs {}", laskar(year));
        }
        // At J2000 the long-term model gives IAU 2006's 84381.406″ to 0.01″.
        assert!((Orientation::at(2_451_545.0).eps_mean / ARCSEC - 84381.406).abs() < 0.01);
    }

    #[test]
    fn sidereal_time_agrees_with_iau_2006_in_the_modern_era() {
        // GMST from IAU 2006 (iauGmst06) at 2007-11-01 (SOFA's example instant) vs ours.
        let (ut, tt) = (2400000.5 + 54388.0, 2400000.5 + 54388.0 + 65.0 / 86400.0);
        let o = Orientation::at(tt);
        let iau = sofars::erst::gmst06(2400000.5, 54388.0, 2400000.5, 54388.0 + 65.0 / 86400.0);
        assert!(
            ((o.gmst(ut) - iau + 1.0).rem_euclid(std::f64::consts::TAU) - 1.0).abs() < 0.01 * ARCSEC * 15.0,
            "{} vs {iau}",
            o.gmst(ut)
        );
        let gast = sofars::erst::gst06a(2400000.5, 54388.0, 2400000.5, 54388.0 + 65.0 / 86400.0);
        assert!(((o.gast(ut) - gast + 1.0).rem_euclid(std::f64::consts::TAU) - 1.0).abs() < 0.01 * ARCSEC * 15.0);
    }

    /// The difference a − b of two angles (radians), wrapped to ±π, in arcseconds.
    fn diff_arcsec(a: f64, b: f64) -> f64 {
        ((a - b + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI) / ARCSEC
    }

    /// The numeric rows of a reference CSV (after its `#` comments and header row).
    fn rows(text: &str) -> Vec<Vec<f64>> {
        text.lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
            .skip(1)
            .map(|l| l.split(',').map(|x| x.trim().parse::<f64>().unwrap_or(f64::NAN)).collect())
            .collect()
    }

    #[test]
    fn sidereal_time_against_erfa_where_its_series_hold() {
        // ERFA's gst06a (IAU 2006/2000A, pyerfa; tools/astro-reference/make_earth_rotation.py)
        // at 40 instants from −2500 to 3000, with the ΔT of the file. Within 1″ over 1000 … 3000.
        // Further back ERFA's own polynomials drift (its s06 series is 321″ off the defining
        // integral at −2500: cio_locator_longterm.csv), so there the difference must be ERFA's
        // drift of s and of its precession polynomials (the IAU 2006 pole is 13″ off the
        // long-term one at −2500) and no more: ours − gst06a + (s_integral − s06a) within 15″.
        let longterm = rows(include_str!("../tests/data/cio_locator_longterm.csv"));
        let s_integral =
            |year: f64| longterm.iter().find(|r| (r[0] - year).abs() < 1e-9).map(|r| r[2]).unwrap_or(f64::NAN);
        let mut n = 0;
        for r in rows(include_str!("../tests/data/gast_erfa.csv")) {
            let (ut, tt, gast, s06a) = (r[0], r[1], r[2], r[5]);
            let year = crate::time::julian_epoch(ut);
            let d = diff_arcsec(Orientation::at(tt).gast(ut), gast);
            eprintln!("{year:.1}: GAST − gst06a = {d:+.4}″ (s06a {s06a:.3}″)");
            if (1000.0..=3001.0).contains(&year) {
                assert!(d.abs() < 1.0, "{year:.1}: GAST − gst06a = {d:.3}″");
            }
            // Rows of the whole years that the long-term file has.
            let whole = year.floor();
            if (-2500.0..=-1000.0).contains(&whole) && (year - whole) < 1.0 {
                let drift = s_integral(whole) - s06a;
                if drift.is_finite() {
                    // s changes by < 0.2″ within the year between the file's rows.
                    assert!((d + drift).abs() < 15.0, "{year:.1}: GAST − gst06a = {d:.1}″, s drift {drift:.1}″");
                    n += 1;
                }
            }
        }
        assert!(n >= 4, "{n} ancient rows checked");
    }

    #[test]
    fn cio_locator_and_sidereal_time_against_the_long_term_integral() {
        // An independent integration of s along the full long-term pole (Vondrák 2011 + IAU
        // 2000A nutation, 1-day steps, pyerfa), −5000 … +5000 every 250 years: s and GAST − ERA.
        let mut worst_s: f64 = 0.0;
        let mut worst_g: f64 = 0.0;
        for r in rows(include_str!("../tests/data/cio_locator_longterm.csv")) {
            let (year, tt, s_ref, gast_minus_era) = (r[0], r[1], r[2], r[3]);
            let o = Orientation::at(tt);
            let s = cio_locator(crate::time::julian_epoch(tt), &o.precession, &o.true_of_date) / ARCSEC;
            let ds = s - s_ref;
            let dg = diff_arcsec(-o.eo, gast_minus_era);
            // IAU 2000B instead of 2000A and the neglected secular nutation term: < 1″ in s.
            assert!(ds.abs() < 1.0, "{year}: s = {s:.3}″ vs {s_ref:.3}″");
            // GAST − ERA: the nutation (IAU 2000B here, 2000A there) differs by up to 2.5″ in
            // the equation of the equinoxes at −5000 (0.6″ at −2500, 0.02″ near 2000).
            let bound = if (1000.0..=3000.0).contains(&year) { 0.1 } else { 3.0 };
            assert!(dg.abs() < bound, "{year}: GAST − ERA differs by {dg:.3}″");
            worst_s = worst_s.max(ds.abs());
            worst_g = worst_g.max(dg.abs());
        }
        eprintln!("s: worst {worst_s:.3}″; GAST − ERA: worst {worst_g:.3}″");
    }

    #[test]
    fn cio_locator_matches_iau_2006_near_j2000() {
        for year in [1800.0, 1900.0, 1950.0, 2050.0, 2100.0, 2200.0] {
            let jd = 2_451_545.0 + (year - 2000.0) * 365.25;
            let o = Orientation::at(jd);
            let s = cio_locator(year, &o.precession, &o.true_of_date) / ARCSEC;
            let iau = sofars::pnp::s06a(jd, 0.0) / ARCSEC;
            assert!((s - iau).abs() < 0.01, "{year}: {s} vs s06a {iau}");
        }
    }

    #[test]
    fn earth_rotation_angle_is_sofas() {
        for jd in [-100_000.3, 2_451_545.0, 2_454_388.5, 3_500_000.77] {
            let d = earth_rotation_angle(jd) - sofars::erst::era00(2_451_545.0, jd - 2_451_545.0);
            assert!(d.abs() < 1e-9, "{jd}: {d}");
        }
    }

    #[test]
    fn interpolation_stays_within_its_stated_error() {
        let mut worst: f64 = 0.0;
        for i in 0..500 {
            let jd = 2_451_545.0 - 2_500_000.0 + i as f64 * 10_001.37;
            let (a, b) = (Orientation::at(jd), Orientation::interpolated(jd));
            let v = [0.6, -0.48, 0.64];
            let (p, q) = (mxv(&a.true_of_date, v), mxv(&b.true_of_date, v));
            let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
            worst = worst.max(d).max((a.eo - b.eo).abs()).max((a.eps_mean + a.deps - b.eps_mean - b.deps).abs());
        }
        assert!(worst / ARCSEC < 0.001, "{}″", worst / ARCSEC);
    }

    #[test]
    fn round_trips_over_the_span() {
        for year in [-5000.0, -4800.0, -2000.0, 2000.0, 5000.0] {
            let o = Orientation::at(2_451_545.0 + (year - 2000.0) * 365.25);
            let v = [0.3, -0.5, 0.8];
            let w = mtxv(&o.true_of_date, mxv(&o.true_of_date, v));
            assert!((0..3).all(|i| (w[i] - v[i]).abs() < 1e-14), "{year}");
            let e = equatorial_to_ecliptic(ecliptic_j2000_to_equatorial(v), EPS0);
            assert!((0..3).all(|i| (e[i] - v[i]).abs() < 1e-15));
        }
    }
}
