//! Brightness and illumination: apparent visual magnitudes, phase angle, illuminated fraction
//! and angular diameter.
//!
//! - Planets: Mallama & Hilton (2018), "Computing apparent planetary magnitudes for The
//!   Astronomical Almanac", Astronomy and Computing 25, 10–24 (their eqs. for each planet;
//!   Mars without the rotation and orbital-longitude terms; Saturn's globe and rings from the
//!   Saturnicentric latitudes of the Sun and the Earth, eq. 10; Uranus with its planetographic
//!   latitude; Neptune with its 1980–2000 brightening). Outside a formula's stated phase range
//!   the nearest formula is used, so a value always comes out.
//! - Moon: Krisciunas & Schaefer (1991), PASP 103, 1033, eq. 20: V = −12.73 + 0.026|α| +
//!   4·10⁻⁹ α⁴ (α in degrees) at the mean distance 384 400 km and 1 AU from the Sun, plus
//!   5 log10 of both distance ratios. No eclipse dimming.
//! - Sun: V = −26.74 + 5 log10(Δ/1 AU) (Willmer 2018, ApJS 236, 47: M_V = 4.81).

use crate::ephem::{Apparent, Body};
use crate::orientation::ecliptic_j2000_to_equatorial;

/// Illumination of a body as seen from the Earth's centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Illumination {
    /// Apparent visual magnitude V.
    pub magnitude: f64,
    /// Phase angle Sun–body–Earth, radians (0 for the Sun).
    pub phase_angle: f64,
    /// Illuminated fraction of the disc, (1 + cos phase)/2.
    pub illuminated_fraction: f64,
    /// Angular diameter of the body's equatorial disc, radians.
    pub angular_diameter: f64,
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Saturnicentric (planetocentric) latitude, degrees, of the direction `v` (J2000 ecliptic)
/// with respect to the pole `pole` (ICRS unit vector).
fn latitude_deg(v: [f64; 3], pole: [f64; 3]) -> f64 {
    let e = ecliptic_j2000_to_equatorial(v);
    (dot(e, pole) / norm(e)).clamp(-1.0, 1.0).asin().to_degrees()
}

/// Illuminance at the observer (lux, on a surface facing the source, outside the atmosphere)
/// of a point source of apparent visual magnitude `v`: E = 10^(−0.4 (V + 13.99)) lx, i.e.
/// 2.54 × 10⁻⁶ lx for V = 0 (Allen's Astrophysical Quantities, 4th ed., §15.1; V = −26.74
/// gives the Sun's 127 klx).
pub fn illuminance_lux(v: f64) -> f64 {
    10f64.powf(-0.4 * (v + 13.99))
}

/// Illumination of the body of `a`, an apparent place computed at Julian epoch `year` (TT).
pub fn illumination(a: &Apparent, year: f64) -> Illumination {
    let d_km = a.distance_km;
    let angular_diameter = 2.0 * (a.body.radius_km() / d_km).min(1.0).asin();
    let au = crate::topocentric::AU_KM;
    let delta = d_km / au;
    if a.body == Body::Sun {
        return Illumination {
            magnitude: -26.74 + 5.0 * delta.log10(),
            phase_angle: 0.0,
            illuminated_fraction: 1.0,
            angular_diameter,
        };
    }
    // Phase angle at the body between the directions to the Sun (−helio) and the Earth (−geo).
    let (h, g) = (a.helio_au, a.geo_au);
    let cosp = (dot(h, g) / (norm(h) * norm(g))).clamp(-1.0, 1.0);
    let phase = cosp.acos();
    let k = (1.0 + cosp) / 2.0;
    let r = norm(h);
    let p = phase.to_degrees();
    let dist = 5.0 * (r * delta).log10();
    let magnitude = match a.body {
        Body::Moon => -12.73 + 0.026 * p + 4e-9 * p.powi(4) + 5.0 * (d_km / 384_400.0).log10() + 5.0 * r.log10(),
        Body::Mercury => {
            -0.613 + 6.3280e-2 * p - 1.6336e-3 * p.powi(2) + 3.3644e-5 * p.powi(3) - 3.4265e-7 * p.powi(4)
                + 1.6893e-9 * p.powi(5)
                - 3.0334e-12 * p.powi(6)
                + dist
        }
        Body::Venus => {
            if p < 163.7 {
                -4.384 - 1.044e-3 * p + 3.687e-4 * p * p - 2.814e-6 * p.powi(3) + 8.938e-9 * p.powi(4) + dist
            } else {
                236.05828 - 2.81914 * p + 8.39034e-3 * p * p + dist
            }
        }
        Body::Mars => {
            if p <= 50.0 {
                -1.601 + 2.267e-2 * p - 1.302e-4 * p * p + dist
            } else {
                -0.367 - 0.02573 * p + 3.445e-4 * p * p + dist
            }
        }
        Body::Jupiter => {
            if p <= 12.0 {
                -9.395 - 3.7e-4 * p + 6.16e-4 * p * p + dist
            } else {
                let q = p / 180.0;
                let f = 1.0 - 1.507 * q - 0.363 * q * q - 0.062 * q.powi(3) + 2.809 * q.powi(4) - 1.876 * q.powi(5);
                -9.428 - 2.5 * f.max(1e-6).log10() + dist
            }
        }
        Body::Saturn => {
            const POLE: [f64; 3] = [0.08547883, 0.07323576, 0.99364475];
            let be = latitude_deg([-g[0], -g[1], -g[2]], POLE);
            let bs = latitude_deg([-h[0], -h[1], -h[2]], POLE);
            let beta = if be * bs > 0.0 { (be * bs).sqrt() } else { 0.0 };
            if p <= 6.5 && beta <= 27.0 {
                let sb = beta.to_radians().sin();
                -8.914 - 1.825 * sb + 0.026 * p - 0.378 * sb * (-2.25 * p).exp() + dist
            } else if p <= 6.0 {
                -8.95 - 3.7e-4 * p + 6.16e-4 * p * p + dist
            } else {
                -8.94 + 2.446e-4 * p + 2.672e-4 * p * p - 1.505e-6 * p.powi(3) + 4.767e-9 * p.powi(4) + dist
            }
        }
        Body::Uranus => {
            const POLE: [f64; 3] = [-0.21199958, -0.94155916, -0.26176809];
            let be = latitude_deg([-g[0], -g[1], -g[2]], POLE);
            let bs = latitude_deg([-h[0], -h[1], -h[2]], POLE);
            let mut m = -7.110 - 0.00084 * (be.abs() + bs.abs()) / 2.0 + dist;
            if p > 3.1 {
                m += 6.587e-3 * p + 1.045e-4 * p * p;
            }
            m
        }
        Body::Neptune => {
            let mut m = (-6.89 - 0.0054 * (year - 1980.0)).clamp(-7.00, -6.89) + dist;
            if p > 1.9 {
                m += 7.944e-3 * p + 9.617e-5 * p * p;
            }
            m
        }
        Body::Sun => unreachable!("handled above"),
    };
    Illumination { magnitude, phase_angle: phase, illuminated_fraction: k, angular_diameter }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ephem::{apparent, Epoch};

    #[test]
    fn against_astronomy_engine_and_skyfield() {
        // tests/data/photometry_reference.csv: phase angle, fraction and diameter from
        // astronomy-engine (geometric, no light time: allow 0.05°); magnitudes of the planets from
        // skyfield's port of Mallama & Hilton's own code, of the Sun and Moon from
        // astronomy-engine (a different lunar fit: allow 0.15 mag). Skyfield puts the Sun at the
        // solar-system barycentre, up to 0.01 AU from the Sun, so its r differs from the true
        // Sun–planet distance by up to 3 % for Mercury (0.06 mag, more where the phase curve is
        // steep near 150–170°) and 1.4 % for Venus: hence the wider bounds for those two.
        let text = include_str!("../tests/data/photometry_reference.csv");
        let mut header: Vec<String> = Vec::new();
        let mut n = 0;
        for l in text.lines().filter(|l| !l.starts_with('#')) {
            let f: Vec<&str> = l.split(',').collect();
            if header.is_empty() {
                header = f.iter().map(|s| s.to_string()).collect();
                continue;
            }
            let col = |name: &str| {
                header.iter().position(|h| h == name).and_then(|i| f.get(i)).and_then(|v| v.parse::<f64>().ok())
            };
            let Ok(body) = Body::parse(f[0]) else { continue };
            let jd = col("jd_tt").expect("jd");
            let a = apparent(body, &Epoch::at(jd));
            let il = illumination(&a, 2000.0 + (jd - 2_451_545.0) / 365.25);
            let phase = col("phase_angle_deg").expect("phase");
            assert!((il.phase_angle.to_degrees() - phase).abs() < 0.05, "{l}: phase {}", il.phase_angle.to_degrees());
            let frac = col("illuminated_fraction").expect("fraction");
            assert!((il.illuminated_fraction - frac).abs() < 0.001, "{l}");
            let diam = col("angular_diameter_deg").expect("diameter");
            assert!(
                (il.angular_diameter.to_degrees() - diam).abs() / diam < 0.002,
                "{l}: {}",
                il.angular_diameter.to_degrees()
            );
            let (want, tol) = match body {
                Body::Sun => (col("mag_ae"), 0.01),
                Body::Moon => (col("mag_ae"), 0.15),
                Body::Mercury => (col("mag_skyfield_mh2018"), 0.2),
                Body::Venus => (col("mag_skyfield_mh2018"), 0.06),
                _ => (col("mag_skyfield_mh2018"), 0.02),
            };
            if let Some(want) = want {
                assert!((il.magnitude - want).abs() < tol, "{l}: magnitude {:.3}", il.magnitude);
                n += 1;
            }
        }
        assert!(n > 300, "{n} magnitudes compared");
    }
}

/// Effective temperature (K) of a star of colour index `b_v` (B − V), Ballesteros (2012),
/// "New insights into black bodies", EPL 97, 34008, eq. 14:
/// T = 4600 (1/(0.92 (B−V) + 1.7) + 1/(0.92 (B−V) + 0.62)). Valid for −0.4 ≲ B−V ≲ 2.
pub fn temperature_of_bv(b_v: f64) -> f64 {
    let x = 0.92 * b_v.clamp(-0.4, 2.5);
    4600.0 * (1.0 / (x + 1.7) + 1.0 / (x + 0.62))
}

/// CIE 1931 2° colour-matching functions (x̄, ȳ, z̄) at `lambda_nm`, the multi-lobe fit of
/// Wyman, Sloan & Shirley (2013), "Simple Analytic Approximations to the CIE XYZ Color Matching
/// Functions", JCGT 2(2), eqs. 2–4.
pub fn cie_xyz_bar(lambda_nm: f64) -> [f64; 3] {
    let g = |l: f64, mu: f64, s1: f64, s2: f64| {
        let t = (l - mu) / if l < mu { s1 } else { s2 };
        (-0.5 * t * t).exp()
    };
    let l = lambda_nm;
    [
        1.056 * g(l, 599.8, 37.9, 31.0) + 0.362 * g(l, 442.0, 16.0, 26.7) - 0.065 * g(l, 501.1, 20.4, 26.2),
        0.821 * g(l, 568.8, 46.9, 40.5) + 0.286 * g(l, 530.9, 16.3, 31.1),
        1.217 * g(l, 437.0, 11.8, 36.0) + 0.681 * g(l, 459.0, 26.0, 13.8),
    ]
}

/// CIE XYZ of a black body at `kelvin`, Planck's law integrated against [`cie_xyz_bar`] from
/// 380 to 780 nm in 5 nm steps, scaled to Y = 1.
pub fn blackbody_xyz(kelvin: f64) -> [f64; 3] {
    let (c2, t) = (1.438_776_877e7, kelvin.max(500.0)); // nm·K
    let mut xyz = [0.0f64; 3];
    let mut l = 380.0f64;
    while l <= 780.0 {
        let planck = l.powi(-5) / ((c2 / (l * t)).exp() - 1.0);
        let cmf = cie_xyz_bar(l);
        for c in 0..3 {
            xyz[c] += planck * cmf[c];
        }
        l += 5.0;
    }
    let y = xyz[1].max(f64::MIN_POSITIVE);
    xyz.map(|v| v / y)
}

/// Linear sRGB (IEC 61966-2-1 primaries, D65 white) of CIE XYZ.
pub fn xyz_to_linear_srgb(xyz: [f64; 3]) -> [f64; 3] {
    let [x, y, z] = xyz;
    [3.2406 * x - 1.5372 * y - 0.4986 * z, -0.9689 * x + 1.8758 * y + 0.0415 * z, 0.0557 * x - 0.2040 * y + 1.0570 * z]
}

/// The colour of a star of index `b_v` as linear sRGB with luminance 1 (Y = 1; negative
/// channels of colours outside the sRGB gamut clipped to 0).
pub fn colour_of_bv(b_v: f64) -> [f64; 3] {
    xyz_to_linear_srgb(blackbody_xyz(temperature_of_bv(b_v))).map(|c| c.max(0.0))
}

#[cfg(test)]
mod colour_tests {
    use super::*;

    #[test]
    fn the_suns_colour_index_gives_its_temperature() {
        // B − V = 0.65 for the Sun (Ramírez et al. 2012); IAU 2015 B3 nominal T_eff = 5772 K.
        assert!((temperature_of_bv(0.65) - 5772.0).abs() < 0.02 * 5772.0, "{}", temperature_of_bv(0.65));
    }

    #[test]
    fn planckian_chromaticity_at_6500_k() {
        // Wyszecki & Stiles (1982), table 1(3.11): the Planckian locus at 6500 K is (x, y) =
        // (0.3135, 0.3236).
        let [x, y, z] = blackbody_xyz(6500.0);
        let s = x + y + z;
        assert!((x / s - 0.3135).abs() < 0.003 && (y / s - 0.3236).abs() < 0.003, "{} {}", x / s, y / s);
    }

    #[test]
    fn red_giants_are_red_and_hot_stars_blue() {
        let betelgeuse = colour_of_bv(1.85);
        let rigel = colour_of_bv(-0.03);
        assert!(betelgeuse[0] > betelgeuse[1] && betelgeuse[1] > betelgeuse[2], "{betelgeuse:?}");
        assert!(rigel[2] > rigel[0], "{rigel:?}");
    }
}
