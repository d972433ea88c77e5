//! Corrections of the truncated VSOP87B outer planets (Jupiter, Saturn, Uranus, Neptune)
//! fitted to JPL DE406 over DE406's span, JD 625 360.5 … 2 816 848.5 TDB (−3000 Feb 23 …
//! +3000 May 6), read from the compiled-in `data/vsop87b_de406_correction.bin`.
//!
//! Far from J2000 VSOP87 itself (complete or truncated) misses DE406 by up to 194″ (Jupiter),
//! 372″ (Saturn), 95″ (Uranus) and 135″ (Neptune) in geocentric direction: slow errors of the
//! mean longitudes and errors of the orbital elements that show with the planet's own period.
//! Per planet and heliocentric coordinate X ∈ (L, B, R) of VSOP87B (mean dynamical ecliptic and
//! equinox J2000; L, B in rad, R in au) the correction is
//!
//! dX(t) = S₀(t) + Σₖ [Cₖ(t) cos kL + Sₖ(t) sin kL],
//!
//! L the planet's truncated VSOP87B longitude at t, S₀, Cₖ, Sₖ uniform cubic B-splines in TDB
//! (knots every 10–50 years for the slow part, 20–400 years for the harmonics), fitted by
//! least squares to DE406 (via the PyPI package `de406` and jplephem, planet-system barycentre
//! minus the Sun, rotated from the ICRS by ERFA `eraLtecm(2000)`) every 4 days over the span by
//! `tools/ephemeris-data/fit_de406.py`, whose README gives the layout and the measured errors:
//! geometric geocentric direction error at 200 000 random instants, worst, −3000…+3000, from
//! 194″ to 2.6″ (Jupiter), 372″ to 3.3″ (Saturn), 95″ to 1.4″ (Uranus), 135″ to 0.9″
//! (Neptune), and within 0.64″ of DE421 over 1900–2050 (Neptune; the others 0.2–0.3″).
//!
//! Outside the span the correction is the constant (dL, dB, dR) it has at the span's end
//! (stored in the file), fading out with a smootherstep weight over 100 years; from −3100 and
//! +3100 on the planets are VSOP87B alone (its error against DE406 at the span's ends is the
//! size of the correction there and grows further out, see the README). The splines are not
//! evaluated outside the span: near the ends the fit sees L over only part of an orbit, so the
//! edge coefficients are determined along the planet's path only, not for other L.
//!
//! Time argument: TDB (TT is used; the 1.7 ms difference is far below the fit's error).

use crate::series::Planet;
use std::sync::OnceLock;

/// Magic of the `S3DVCOR1` layout.
const MAGIC: &[u8; 8] = b"S3DVCOR1";
/// Highest harmonic of L the reader accepts.
const MAX_HARMONIC: usize = 8;

/// Why the correction file could not be read (only if the compiled-in file were damaged).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CorrectionError {
    /// The file ends early.
    #[error("correction file: truncated at byte {0}")]
    Truncated(usize),
    /// The file is not in the `S3DVCOR1` layout.
    #[error("correction file: not an S3DVCOR1 file")]
    Magic,
    /// A field is out of its range.
    #[error("correction file: {0}")]
    Invalid(String),
}

/// One B-spline group of a coordinate: the slow part (k = 0, `cos` holds its coefficients) or
/// the cos kL and sin kL parts of harmonic k.
#[derive(Debug, Clone)]
struct Group {
    k: usize,
    m: usize,
    cos: Vec<f64>,
    sin: Vec<f64>,
}

/// The correction of one planet.
#[derive(Debug, Clone)]
struct PlanetCorrection {
    /// (dL, dB, dR) at the span's start and end (rad, rad, au).
    ends: [[f64; 3]; 2],
    /// The groups of L, B, R.
    coords: [Vec<Group>; 3],
}

/// The DE406-fitted corrections of the VSOP87B planets that have one.
#[derive(Debug, Clone)]
pub struct VsopCorrection {
    /// Start of the fitted span, JD TDB.
    jd_start: f64,
    /// End of the fitted span, JD TDB.
    jd_end: f64,
    /// Length of the fade-out beyond either end, days.
    fade_days: f64,
    /// Per planet (vsop87b.bin order).
    planets: [Option<PlanetCorrection>; 8],
}

struct Reader<'a> {
    b: &'a [u8],
    off: usize,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], CorrectionError> {
        let s = self.b.get(self.off..self.off + N).ok_or(CorrectionError::Truncated(self.off))?;
        self.off += N;
        let mut a = [0u8; N];
        a.copy_from_slice(s);
        Ok(a)
    }
    fn u32(&mut self) -> Result<usize, CorrectionError> {
        Ok(u32::from_le_bytes(self.take()?) as usize)
    }
    fn f64(&mut self) -> Result<f64, CorrectionError> {
        Ok(f64::from_le_bytes(self.take()?))
    }
    fn f32s(&mut self, n: usize) -> Result<Vec<f64>, CorrectionError> {
        (0..n).map(|_| Ok(f32::from_le_bytes(self.take()?) as f64)).collect()
    }
}

/// The four uniform cubic B-spline weights at fraction `u` ∈ [0, 1] of an interval.
#[inline]
fn bspline_weights(u: f64) -> [f64; 4] {
    let v = 1.0 - u;
    let u2 = u * u;
    let u3 = u2 * u;
    [v * v * v / 6.0, (3.0 * u3 - 6.0 * u2 + 4.0) / 6.0, (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) / 6.0, u3 / 6.0]
}

impl VsopCorrection {
    /// Parses the `S3DVCOR1` layout (`tools/ephemeris-data/fit_de406.py`).
    pub fn parse(bytes: &[u8]) -> Result<VsopCorrection, CorrectionError> {
        if bytes.get(..8) != Some(MAGIC.as_slice()) {
            return Err(CorrectionError::Magic);
        }
        let mut r = Reader { b: bytes, off: 8 };
        let (jd_start, jd_end, fade_days) = (r.f64()?, r.f64()?, r.f64()?);
        if !(jd_start.is_finite() && jd_end.is_finite() && jd_start < jd_end && fade_days > 0.0) {
            return Err(CorrectionError::Invalid(format!("span {jd_start} … {jd_end}, fade {fade_days}")));
        }
        let mut planets: [Option<PlanetCorrection>; 8] = Default::default();
        for _ in 0..r.u32()? {
            let p = r.u32()?;
            if p >= 8 || planets[p].is_some() {
                return Err(CorrectionError::Invalid(format!("planet index {p}")));
            }
            let mut ends = [[0.0; 3]; 2];
            for x in ends.iter_mut().flatten() {
                *x = r.f64()?;
                if !x.is_finite() {
                    return Err(CorrectionError::Invalid("non-finite end value".into()));
                }
            }
            let mut coords: [Vec<Group>; 3] = Default::default();
            for groups in &mut coords {
                let n = r.u32()?;
                if n > 16 {
                    return Err(CorrectionError::Invalid(format!("{n} groups")));
                }
                for _ in 0..n {
                    let (k, m) = (r.u32()?, r.u32()?);
                    if k > MAX_HARMONIC || m == 0 || m > 100_000 {
                        return Err(CorrectionError::Invalid(format!("group k = {k}, m = {m}")));
                    }
                    let cos = r.f32s(m + 3)?;
                    let sin = if k == 0 { Vec::new() } else { r.f32s(m + 3)? };
                    if cos.iter().chain(&sin).any(|c| !c.is_finite()) {
                        return Err(CorrectionError::Invalid("non-finite coefficient".into()));
                    }
                    groups.push(Group { k, m, cos, sin });
                }
            }
            planets[p] = Some(PlanetCorrection { ends, coords });
        }
        if r.off != bytes.len() {
            return Err(CorrectionError::Invalid("trailing bytes".into()));
        }
        Ok(VsopCorrection { jd_start, jd_end, fade_days, planets })
    }

    /// The compiled-in corrections (none, if the file could not be read; a test checks it).
    pub fn get() -> &'static VsopCorrection {
        static C: OnceLock<VsopCorrection> = OnceLock::new();
        C.get_or_init(|| {
            VsopCorrection::parse(include_bytes!("../data/vsop87b_de406_correction.bin")).unwrap_or(VsopCorrection {
                jd_start: 0.0,
                jd_end: 1.0,
                fade_days: 1.0,
                planets: Default::default(),
            })
        })
    }

    /// The fitted span, JD TDB (DE406's: 625 360.5 … 2 816 848.5).
    pub fn span(&self) -> (f64, f64) {
        (self.jd_start, self.jd_end)
    }

    /// Whether `p` has a correction.
    pub fn covers(&self, p: Planet) -> bool {
        self.planets[p as usize].is_some()
    }

    /// Number of stored coefficients for `p`.
    pub fn coefficient_count(&self, p: Planet) -> usize {
        self.planets[p as usize].iter().flat_map(|c| c.coords.iter().flatten()).map(|g| g.cos.len() + g.sin.len()).sum()
    }

    /// The correction (dL rad, dB rad, dR au) to add to the truncated VSOP87B (L, B, R) of `p`
    /// at `jd_tdb`, where `l` is that VSOP87B longitude (rad): the splines inside the fitted
    /// span; beyond it the value at the span's end (`l` unused) fading out over 100 years; zero
    /// from there on, for planets without a correction and for a non-finite date.
    pub fn delta_lbr(&self, p: Planet, jd_tdb: f64, l: f64) -> [f64; 3] {
        let Some(pc) = &self.planets[p as usize] else { return [0.0; 3] };
        if !jd_tdb.is_finite() {
            return [0.0; 3];
        }
        let (end, outside) = if jd_tdb < self.jd_start {
            (pc.ends[0], self.jd_start - jd_tdb)
        } else if jd_tdb > self.jd_end {
            (pc.ends[1], jd_tdb - self.jd_end)
        } else {
            return self.splines(pc, jd_tdb, l);
        };
        if outside >= self.fade_days {
            return [0.0; 3];
        }
        let x = 1.0 - outside / self.fade_days;
        let fade = x * x * x * (x * (6.0 * x - 15.0) + 10.0);
        end.map(|d| d * fade)
    }

    /// The splines at `t` in the span, `l` the planet's VSOP87B longitude there.
    fn splines(&self, pc: &PlanetCorrection, t: f64, l: f64) -> [f64; 3] {
        // cos kL, sin kL for k = 0 … MAX_HARMONIC by the angle-addition recurrence.
        let (s1, c1) = l.sin_cos();
        let mut cs = [(1.0, 0.0); MAX_HARMONIC + 1];
        for k in 1..=MAX_HARMONIC {
            let (c, s) = cs[k - 1];
            cs[k] = (c * c1 - s * s1, s * c1 + c * s1);
        }
        pc.coords.each_ref().map(|groups| {
            let mut sum = 0.0;
            for g in groups {
                let s = (t - self.jd_start) / ((self.jd_end - self.jd_start) / g.m as f64);
                let j = (s.floor().max(0.0) as usize).min(g.m - 1);
                let w = bspline_weights(s - j as f64);
                let spline = |c: &[f64]| (0..4).map(|i| c[j + i] * w[i]).sum::<f64>();
                sum += if g.k == 0 {
                    spline(&g.cos)
                } else {
                    let (ck, sk) = cs[g.k];
                    spline(&g.cos) * ck + spline(&g.sin) * sk
                };
            }
            sum
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::series::Vsop87;

    fn planet(name: &str) -> Option<Planet> {
        Planet::ALL.iter().copied().find(|p| format!("{p:?}").eq_ignore_ascii_case(name))
    }

    #[test]
    fn the_compiled_in_file_parses_and_covers_the_outer_planets() {
        let c = VsopCorrection::parse(include_bytes!("../data/vsop87b_de406_correction.bin")).expect("parses");
        assert_eq!(c.span(), (625_360.5, 2_816_848.5));
        for p in Planet::ALL {
            let outer = matches!(p, Planet::Jupiter | Planet::Saturn | Planet::Uranus | Planet::Neptune);
            assert_eq!(c.covers(p), outer, "{p:?}");
        }
        assert!(VsopCorrection::get().covers(Planet::Jupiter));
        let n: usize = Planet::ALL.iter().map(|&p| c.coefficient_count(p)).sum();
        assert!((5_000..20_000).contains(&n), "{n}");
    }

    #[test]
    fn damaged_files_are_errors() {
        let good = include_bytes!("../data/vsop87b_de406_correction.bin");
        assert_eq!(VsopCorrection::parse(b"S3DVSOP1").err(), Some(CorrectionError::Magic));
        assert!(matches!(VsopCorrection::parse(&good[..good.len() - 1]), Err(CorrectionError::Truncated(_))));
        let mut longer = good.to_vec();
        longer.push(0);
        assert!(matches!(VsopCorrection::parse(&longer), Err(CorrectionError::Invalid(_))));
    }

    /// tests/data/series/vsop87b_de406_correction_check.csv: the corrections evaluated by numpy
    /// (fit_de406.py) from the same f32 coefficients, inside the span, in the fades and beyond.
    #[test]
    fn matches_the_independent_evaluator() {
        let c = VsopCorrection::get();
        let v = Vsop87::get();
        let mut n = 0;
        for line in include_str!("../tests/data/series/vsop87b_de406_correction_check.csv")
            .lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("body"))
        {
            let f: Vec<&str> = line.split(',').collect();
            let p = planet(f[0]).expect("planet");
            let x: Vec<f64> = f[1..].iter().map(|s| s.parse().expect("number")).collect();
            let l = v.lbr(p, x[0])[0];
            assert!((l - x[1]).abs() < 1e-9, "{line}: L {l}");
            let d = c.delta_lbr(p, x[0], x[1]);
            for k in 0..3 {
                assert!((d[k] - x[2 + k]).abs() < 1e-13 + 1e-9 * x[2 + k].abs(), "{line}: {d:?}");
            }
            n += 1;
        }
        assert_eq!(n, 4 * 40);
    }

    #[test]
    fn continuous_across_the_span_ends_and_zero_beyond_the_fade() {
        let c = VsopCorrection::get();
        let v = Vsop87::get();
        let (a, b) = c.span();
        for p in [Planet::Jupiter, Planet::Saturn, Planet::Uranus, Planet::Neptune] {
            let d = |t: f64| c.delta_lbr(p, t, v.lbr(p, t)[0]);
            // The stored end values are the splines along the path there.
            for (t, o) in [(a, a - 1e-6), (b, b + 1e-6)] {
                let (inside, outside) = (d(t), c.delta_lbr(p, o, 0.0));
                for k in 0..3 {
                    assert!((inside[k] - outside[k]).abs() < 1e-12, "{p:?} at {t}: {inside:?} {outside:?}");
                }
            }
            for t in [a, b, a - 36_525.0, b + 36_525.0, a + 1234.5] {
                let (d0, d1) = (d(t - 1e-4), d(t + 1e-4));
                // Over these 2e-4 days the corrections move by up to ~1e-11 rad and ~2e-10 au;
                // a seam would be of the size of the correction itself (1e-5 … 1e-3).
                for (k, tol) in [(0, 1e-10), (1, 1e-10), (2, 1e-9)] {
                    assert!((d0[k] - d1[k]).abs() < tol, "{p:?} at {t}: {d0:?} {d1:?}");
                }
            }
            assert_eq!(c.delta_lbr(p, a - 36_526.0, 1.0), [0.0; 3]);
            assert_eq!(c.delta_lbr(p, b + 36_526.0, 1.0), [0.0; 3]);
            assert_eq!(c.delta_lbr(p, f64::NAN, 1.0), [0.0; 3]);
            assert_ne!(c.delta_lbr(p, a, 1.0), [0.0; 3]);
        }
        assert_eq!(c.delta_lbr(Planet::Mars, 1_000_000.0, 1.0), [0.0; 3]);
    }
}
