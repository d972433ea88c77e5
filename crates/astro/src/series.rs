//! The planetary and lunar theories: truncated VSOP87B (Bretagnon & Francou 1988, A&A 202, 309)
//! and ELP/MPP02 fitted to DE405/DE406 (Chapront & Francou 2003, A&A 404, 735), as converted
//! and truncated by `tools/ephemeris-data/convert.py` (its README gives the sources, the binary
//! layouts, the thresholds and the measured truncation errors).
//!
//! Time argument: TDB, taken equal to TT (the difference, < 2 ms, moves the Moon by 1 mas).

use crate::trig::sin_cos;
use std::sync::OnceLock;

/// A planet of VSOP87 (the Earth included).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Planet {
    /// Mercury.
    Mercury,
    /// Venus.
    Venus,
    /// The Earth (not the Earth–Moon barycentre).
    Earth,
    /// Mars.
    Mars,
    /// Jupiter.
    Jupiter,
    /// Saturn.
    Saturn,
    /// Uranus.
    Uranus,
    /// Neptune.
    Neptune,
}

impl Planet {
    /// All eight, in the file's order.
    pub const ALL: [Planet; 8] = [
        Planet::Mercury,
        Planet::Venus,
        Planet::Earth,
        Planet::Mars,
        Planet::Jupiter,
        Planet::Saturn,
        Planet::Uranus,
        Planet::Neptune,
    ];
}

/// One VSOP87 coordinate: per power α of τ, terms (A, B, C) of A·cos(B + C·τ).
type VsopCoord = [Vec<[f64; 3]>; 6];

/// The truncated VSOP87B series of every planet: [L, B, R] per planet.
pub struct Vsop87 {
    planets: Vec<[VsopCoord; 3]>,
}

/// ELP/MPP02: per power n of T, terms (A, c0..c4) of A·sin(c0 + c1 T + … + c4 T⁴).
pub struct Elp {
    w1: [f64; 5],
    coords: [[Vec<[f64; 6]>; 4]; 3],
}

/// Why a series file could not be read (only if the compiled-in file were damaged).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("series file: {0}")]
pub struct SeriesError(String);

struct Reader<'a> {
    b: &'a [u8],
    off: usize,
}

impl Reader<'_> {
    fn u32(&mut self) -> Result<u32, SeriesError> {
        let s = self.b.get(self.off..self.off + 4).ok_or_else(|| SeriesError("truncated".into()))?;
        self.off += 4;
        Ok(u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
    }
    fn f64(&mut self) -> Result<f64, SeriesError> {
        let s = self.b.get(self.off..self.off + 8).ok_or_else(|| SeriesError("truncated".into()))?;
        self.off += 8;
        let mut a = [0u8; 8];
        a.copy_from_slice(s);
        Ok(f64::from_le_bytes(a))
    }
    fn terms<const N: usize>(&mut self) -> Result<Vec<[f64; N]>, SeriesError> {
        let n = self.u32()? as usize;
        if n > 200_000 {
            return Err(SeriesError(format!("{n} terms")));
        }
        let mut v = Vec::with_capacity(n);
        for _ in 0..n {
            let mut t = [0.0; N];
            for x in &mut t {
                *x = self.f64()?;
            }
            v.push(t);
        }
        Ok(v)
    }
}

impl Vsop87 {
    /// Parses the `S3DVSOP1` layout.
    pub fn parse(bytes: &[u8]) -> Result<Vsop87, SeriesError> {
        if bytes.get(..8) != Some(b"S3DVSOP1".as_slice()) {
            return Err(SeriesError("not an S3DVSOP1 file".into()));
        }
        let mut r = Reader { b: bytes, off: 8 };
        let mut planets = Vec::with_capacity(8);
        for _ in 0..8 {
            let mut coord = || -> Result<VsopCoord, SeriesError> {
                Ok([r.terms()?, r.terms()?, r.terms()?, r.terms()?, r.terms()?, r.terms()?])
            };
            planets.push([coord()?, coord()?, coord()?]);
        }
        if r.off != bytes.len() {
            return Err(SeriesError("trailing bytes".into()));
        }
        Ok(Vsop87 { planets })
    }

    /// The compiled-in series.
    pub fn get() -> &'static Vsop87 {
        static V: OnceLock<Vsop87> = OnceLock::new();
        V.get_or_init(|| {
            Vsop87::parse(include_bytes!("../data/vsop87b.bin"))
                .unwrap_or(Vsop87 { planets: vec![Default::default(); 8] })
        })
    }

    /// Number of terms kept for `p` (all coordinates and powers).
    pub fn term_count(&self, p: Planet) -> usize {
        self.planets[p as usize].iter().flat_map(|c| c.iter()).map(Vec::len).sum()
    }

    /// Heliocentric (L, B, R) of `p`: longitude and latitude in radians and distance in AU,
    /// mean dynamical ecliptic and equinox of J2000, at `jd_tdb`.
    pub fn lbr(&self, p: Planet, jd_tdb: f64) -> [f64; 3] {
        let tau = (jd_tdb - 2_451_545.0) / 365_250.0;
        let c = &self.planets[p as usize];
        let eval = |coord: &VsopCoord| {
            let mut total = 0.0;
            let mut tp = 1.0;
            for terms in coord {
                let s: f64 = terms.iter().map(|t| t[0] * sin_cos(t[1] + t[2] * tau).1).sum();
                total += s * tp;
                tp *= tau;
            }
            total
        };
        [eval(&c[0]).rem_euclid(std::f64::consts::TAU), eval(&c[1]), eval(&c[2])]
    }

    /// Heliocentric position (AU) and velocity (AU/day) of `p`, J2000 ecliptic, from the series
    /// and its analytic time derivative (the sines come with the cosines at no extra cost).
    pub fn xyz_and_velocity(&self, p: Planet, jd_tdb: f64) -> ([f64; 3], [f64; 3]) {
        let tau = (jd_tdb - 2_451_545.0) / 365_250.0;
        let c = &self.planets[p as usize];
        let eval = |coord: &VsopCoord| {
            let (mut total, mut rate) = (0.0, 0.0);
            let mut tp = 1.0; // τ^α
            let mut tpm1 = 0.0; // α τ^(α−1)
            for (alpha, terms) in coord.iter().enumerate() {
                let (mut s, mut ds) = (0.0, 0.0);
                for t in terms {
                    let (sn, cs) = sin_cos(t[1] + t[2] * tau);
                    s += t[0] * cs;
                    ds -= t[0] * t[2] * sn;
                }
                total += s * tp;
                rate += ds * tp + s * tpm1;
                tpm1 = (alpha + 1) as f64 * tp;
                tp *= tau;
            }
            (total, rate / 365_250.0)
        };
        let ((l, dl), (b, db), (r, dr)) = (eval(&c[0]), eval(&c[1]), eval(&c[2]));
        let (sl, cl) = l.sin_cos();
        let (sb, cb) = b.sin_cos();
        let pos = [r * cb * cl, r * cb * sl, r * sb];
        let vel = [
            dr * cb * cl - r * sb * db * cl - r * cb * sl * dl,
            dr * cb * sl - r * sb * db * sl + r * cb * cl * dl,
            dr * sb + r * cb * db,
        ];
        (pos, vel)
    }

    /// The Earth's heliocentric position (AU) and velocity (AU/day), J2000 ecliptic, from
    /// Chebyshev expansions of the series over 8-day segments (degree 13), fitted once per
    /// segment and kept per thread. The interpolation error is below 10⁻¹⁰ AU in position (15 m,
    /// 0.00002″ seen from the Sun) and 10⁻⁹ AU/day in velocity (the test measures both), far
    /// below the series' own.
    pub fn earth_cached(&self, jd_tdb: f64) -> ([f64; 3], [f64; 3]) {
        use crate::chebyshev::Segment;
        use std::cell::RefCell;
        use std::collections::HashMap;
        const W: f64 = 8.0;
        thread_local! {
            static CACHE: RefCell<HashMap<i64, Segment<14>>> = RefCell::new(HashMap::new());
        }
        if !jd_tdb.is_finite() {
            return self.xyz_and_velocity(Planet::Earth, jd_tdb);
        }
        let k = (jd_tdb / W).floor();
        CACHE.with(|c| {
            let mut c = c.borrow_mut();
            if c.len() > 50_000 {
                c.clear();
            }
            let seg =
                c.entry(k as i64).or_insert_with(|| Segment::fit(k * W, (k + 1.0) * W, |t| self.xyz(Planet::Earth, t)));
            seg.eval(jd_tdb)
        })
    }

    /// Heliocentric rectangular position of `p`, AU, J2000 ecliptic.
    pub fn xyz(&self, p: Planet, jd_tdb: f64) -> [f64; 3] {
        let [l, b, r] = self.lbr(p, jd_tdb);
        lbr_to_xyz(l, b, r)
    }

    /// As [`Vsop87::lbr`], with the DE406-fitted correction of Jupiter, Saturn, Uranus and
    /// Neptune added ([`crate::vsop_correction`]; L not reduced after it). The other planets,
    /// and every planet from 100 years beyond DE406's span (−3000 … +3000) on, are the series
    /// alone.
    pub fn lbr_corrected(&self, p: Planet, jd_tdb: f64) -> [f64; 3] {
        let [l, b, r] = self.lbr(p, jd_tdb);
        let [dl, db, dr] = crate::vsop_correction::VsopCorrection::get().delta_lbr(p, jd_tdb, l);
        [l + dl, b + db, r + dr]
    }

    /// Heliocentric rectangular position of `p`, AU, J2000 ecliptic, from
    /// [`Vsop87::lbr_corrected`]: what the apparent places use.
    pub fn xyz_corrected(&self, p: Planet, jd_tdb: f64) -> [f64; 3] {
        let [l, b, r] = self.lbr_corrected(p, jd_tdb);
        lbr_to_xyz(l, b, r)
    }
}

/// Rectangular coordinates of spherical (longitude, latitude in rad; distance).
fn lbr_to_xyz(l: f64, b: f64, r: f64) -> [f64; 3] {
    let (sl, cl) = l.sin_cos();
    let (sb, cb) = b.sin_cos();
    [r * cb * cl, r * cb * sl, r * sb]
}

/// Laskar (1986) P, Q of the ecliptic of date referred to J2000, T in Julian centuries, as
/// used by ELP/MPP02 (Chapront & Francou 2003, ELPMPP02.for).
const ELP_P: [f64; 6] = [0.0, 0.10180391e-4, 0.47020439e-6, -0.5417367e-9, -0.2507948e-11, 0.463486e-14];
const ELP_Q: [f64; 6] = [0.0, -0.113469002e-3, 0.12372674e-6, 0.12654170e-8, -0.1371808e-11, -0.320334e-14];

fn horner(t: f64, c: &[f64]) -> f64 {
    c.iter().rev().fold(0.0, |s, k| s * t + k)
}

impl Elp {
    /// Parses the `S3DELPM1` layout.
    pub fn parse(bytes: &[u8]) -> Result<Elp, SeriesError> {
        if bytes.get(..8) != Some(b"S3DELPM1".as_slice()) {
            return Err(SeriesError("not an S3DELPM1 file".into()));
        }
        let mut r = Reader { b: bytes, off: 8 };
        let mut w1 = [0.0; 5];
        for w in &mut w1 {
            *w = r.f64()?;
        }
        let mut coord =
            || -> Result<[Vec<[f64; 6]>; 4], SeriesError> { Ok([r.terms()?, r.terms()?, r.terms()?, r.terms()?]) };
        let coords = [coord()?, coord()?, coord()?];
        if r.off != bytes.len() {
            return Err(SeriesError("trailing bytes".into()));
        }
        Ok(Elp { w1, coords })
    }

    /// The compiled-in series.
    pub fn get() -> &'static Elp {
        static E: OnceLock<Elp> = OnceLock::new();
        E.get_or_init(|| {
            Elp::parse(include_bytes!("../data/elpmpp02.bin"))
                .unwrap_or(Elp { w1: [0.0; 5], coords: Default::default() })
        })
    }

    /// Number of terms kept.
    pub fn term_count(&self) -> usize {
        self.coords.iter().flat_map(|c| c.iter()).map(Vec::len).sum()
    }

    /// Geocentric position of the Moon, km, mean ecliptic and equinox of J2000, at `jd_tdb`.
    pub fn xyz(&self, jd_tdb: f64) -> [f64; 3] {
        let t = (jd_tdb - 2_451_545.0) / 36_525.0;
        let tp = [1.0, t, t * t, t * t * t, t * t * t * t];
        let sum = |powers: &[Vec<[f64; 6]>; 4]| {
            let mut total = 0.0;
            for (n, terms) in powers.iter().enumerate() {
                let s: f64 = terms
                    .iter()
                    .map(|k| k[0] * sin_cos(k[1] + k[2] * tp[1] + k[3] * tp[2] + k[4] * tp[3] + k[5] * tp[4]).0)
                    .sum();
                total += s * tp[n];
            }
            total
        };
        let asec = std::f64::consts::PI / 648_000.0;
        let v = horner(t, &self.w1) + sum(&self.coords[0]) * asec;
        let u = sum(&self.coords[1]) * asec;
        let r = sum(&self.coords[2]);
        let (sv, cv) = v.sin_cos();
        let (su, cu) = u.sin_cos();
        let x = [r * cu * cv, r * cu * sv, r * su];
        let p = horner(t, &ELP_P);
        let q = horner(t, &ELP_Q);
        let sq = (1.0 - p * p - q * q).max(0.0).sqrt();
        let m = [
            [1.0 - 2.0 * p * p, 2.0 * p * q, 2.0 * p * sq],
            [2.0 * p * q, 1.0 - 2.0 * q * q, -2.0 * q * sq],
            [-2.0 * p * sq, 2.0 * q * sq, 1.0 - 2.0 * p * p - 2.0 * q * q],
        ];
        crate::orientation::mxv(&m, x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data_rows(text: &str) -> Vec<Vec<String>> {
        text.lines()
            .filter(|l| !l.starts_with('#'))
            .skip(1)
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect()
    }

    #[test]
    fn vsop87_matches_the_independent_evaluator() {
        // tests/data/series/vsop87b_truncated_check.csv: numpy (extended precision) evaluation of
        // the same truncated series, −5000 … +5000.
        let v = Vsop87::get();
        let mut n = 0;
        for r in data_rows(include_str!("../tests/data/series/vsop87b_truncated_check.csv")) {
            let Some(p) = Planet::ALL.iter().copied().find(|p| format!("{p:?}").eq_ignore_ascii_case(&r[0])) else {
                continue;
            };
            let jd: f64 = r[1].parse().expect("jd");
            let want: Vec<f64> = r[2..5].iter().map(|x| x.parse().expect("value")).collect();
            let got = v.lbr(p, jd);
            let dl = ((got[0] - want[0] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI)
                .abs();
            assert!(
                dl < 1e-9 && (got[1] - want[1]).abs() < 1e-10 && (got[2] - want[2]).abs() < 1e-10,
                "{r:?}: {got:?}"
            );
            n += 1;
        }
        assert!(n >= 100, "{n}");
    }

    #[test]
    fn vsop87_published_check_values() {
        // VSOP87 distribution's vsop87.chk (via tests/data/series/published_checks.csv): the FULL
        // series, so the truncation shows; its bound for the Earth is 1e-6 rad (0.2″).
        let v = Vsop87::get();
        let mut n = 0;
        for r in data_rows(include_str!("../tests/data/series/published_checks.csv")) {
            if r[0] != "vsop87b_lbr" {
                continue;
            }
            let Some(p) = Planet::ALL.iter().copied().find(|p| format!("{p:?}").eq_ignore_ascii_case(&r[1])) else {
                continue;
            };
            let jd: f64 = r[2].parse().expect("jd");
            let want: Vec<f64> = r[3..6].iter().map(|x| x.parse().expect("value")).collect();
            let got = v.lbr(p, jd);
            let dl = ((got[0] - want[0] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI)
                .abs();
            let bound = if (jd - 2_451_545.0).abs() < 36525.0 * 2.0 { 2e-6 } else { 2e-5 };
            assert!(dl < bound && (got[1] - want[1]).abs() < bound, "{r:?}: {got:?}");
            n += 1;
        }
        assert!(n > 0);
    }

    #[test]
    fn cached_earth_matches_the_series() {
        let v = Vsop87::get();
        let (mut dp, mut dv) = (0.0f64, 0.0f64);
        for i in 0..400 {
            let jd = 2_451_545.0 - 2_500_000.0 + i as f64 * 9_000.123;
            let (p, w) = v.xyz_and_velocity(Planet::Earth, jd);
            let (q, u) = v.earth_cached(jd);
            for k in 0..3 {
                dp = dp.max((p[k] - q[k]).abs());
                dv = dv.max((w[k] - u[k]).abs());
            }
        }
        assert!(dp < 1e-10 && dv < 1e-9, "{dp} AU, {dv} AU/day");
    }

    #[test]
    fn elp_matches_the_independent_evaluator() {
        let e = Elp::get();
        let mut n = 0;
        for r in data_rows(include_str!("../tests/data/series/elpmpp02_truncated_check.csv")) {
            let jd: f64 = r[0].parse().expect("jd");
            let want: Vec<f64> = r[4..7].iter().map(|x| x.parse().expect("value")).collect();
            let got = e.xyz(jd);
            let d = ((got[0] - want[0]).powi(2) + (got[1] - want[1]).powi(2) + (got[2] - want[2]).powi(2)).sqrt();
            assert!(d < 5e-4, "{r:?}: {got:?} ({d} km)");
            n += 1;
        }
        assert_eq!(n, 50);
    }
}
