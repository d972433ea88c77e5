//! The WGS 84 ellipsoid as the terrain horizon needs it: the radius of curvature of the normal
//! section in an azimuth (Euler's theorem) and points along that normal section, found in
//! Earth-centred, Earth-fixed coordinates (B. Hofmann-Wellenhof, H. Lichtenegger, E. Wasle,
//! *GNSS*, Springer 2008, §10.2.1 for ECEF and geodetic coordinates; W. Torge, J. Müller,
//! *Geodesy*, 4th ed., de Gruyter 2012, §4.1.2 for M, N and Euler's formula).
//!
//! Angles in radians, lengths in metres.

use scene::dem::utm::{WGS84_A, WGS84_F};

/// First eccentricity squared of WGS 84.
pub const E2: f64 = WGS84_F * (2.0 - WGS84_F);

/// Radius of curvature (metres) of the normal section at geodetic latitude `lat` in azimuth
/// `az` (radians): 1/R = cos²α/M + sin²α/N with the meridian radius M = a(1−e²)/W³ and the
/// prime-vertical radius N = a/W, W = √(1 − e² sin² φ).
pub fn radius_in_azimuth(lat: f64, az: f64) -> f64 {
    let w = (1.0 - E2 * lat.sin().powi(2)).sqrt();
    let n = WGS84_A / w;
    let m = WGS84_A * (1.0 - E2) / (w * w * w);
    1.0 / (az.cos().powi(2) / m + az.sin().powi(2) / n)
}

/// ECEF position (metres) of the point at geodetic latitude/longitude (radians) on the
/// ellipsoid's surface.
fn surface_ecef(lat: f64, lon: f64) -> [f64; 3] {
    let n = WGS84_A / (1.0 - E2 * lat.sin().powi(2)).sqrt();
    [n * lat.cos() * lon.cos(), n * lat.cos() * lon.sin(), n * (1.0 - E2) * lat.sin()]
}

/// The normal section of the ellipsoid at an observer's foot point in one azimuth: the curve
/// where the plane through the point's normal and the azimuth meets the surface.
#[derive(Debug, Clone, Copy)]
pub struct NormalSection {
    p0: [f64; 3],
    t: [f64; 3],
    u: [f64; 3],
}

impl NormalSection {
    /// The section at geodetic latitude/longitude `lat`, `lon` in azimuth `az` (radians).
    pub fn new(lat: f64, lon: f64, az: f64) -> NormalSection {
        let (sp, cp, sl, cl) = (lat.sin(), lat.cos(), lon.sin(), lon.cos());
        let e = [-sl, cl, 0.0];
        let n = [-sp * cl, -sp * sl, cp];
        let u = [cp * cl, cp * sl, sp];
        let (sa, ca) = (az.sin(), az.cos());
        let t = [sa * e[0] + ca * n[0], sa * e[1] + ca * n[1], sa * e[2] + ca * n[2]];
        NormalSection { p0: surface_ecef(lat, lon), t, u }
    }

    /// The surface point of the section whose projection on the tangent plane lies `x` metres
    /// from the foot point, as geodetic latitude and longitude (radians) and ECEF position.
    /// The depth below the tangent plane solves the ellipsoid's quadratic (stable root).
    pub fn point(&self, x: f64) -> (f64, f64, [f64; 3]) {
        let a2 = WGS84_A * WGS84_A;
        let b2 = a2 * (1.0 - E2);
        let p = [self.p0[0] + x * self.t[0], self.p0[1] + x * self.t[1], self.p0[2] + x * self.t[2]];
        let q = [-self.u[0], -self.u[1], -self.u[2]];
        let qa = (q[0] * q[0] + q[1] * q[1]) / a2 + q[2] * q[2] / b2;
        let qb = 2.0 * ((p[0] * q[0] + p[1] * q[1]) / a2 + p[2] * q[2] / b2);
        let qc = (p[0] * p[0] + p[1] * p[1]) / a2 + p[2] * p[2] / b2 - 1.0;
        let disc = (qb * qb - 4.0 * qa * qc).max(0.0).sqrt();
        let z1 = (-qb - qb.signum() * disc) / (2.0 * qa);
        let z2 = if z1 != 0.0 { qc / (qa * z1) } else { 0.0 };
        let z = if z1.abs() < z2.abs() { z1 } else { z2 };
        let s = [p[0] + z * q[0], p[1] + z * q[1], p[2] + z * q[2]];
        let lat = s[2].atan2((1.0 - E2) * s[0].hypot(s[1]));
        (lat, s[1].atan2(s[0]), s)
    }
}

/// Distance between two ECEF points, metres.
pub fn chord(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn section_points_lie_on_the_ellipsoid_in_the_azimuth() {
        let s = NormalSection::new(46f64.to_radians(), 7f64.to_radians(), 0.0);
        let (lat, lon, _) = s.point(100_000.0);
        // Due north: same longitude, about 0.9° further north (111 km per degree).
        assert!((lon.to_degrees() - 7.0).abs() < 1e-9, "{}", lon.to_degrees());
        assert!((lat.to_degrees() - 46.0 - 0.8996).abs() < 2e-3, "{}", lat.to_degrees());
        // Radii: M at the equator is a(1 − e²), N = a.
        assert!((radius_in_azimuth(0.0, 0.0) - WGS84_A * (1.0 - E2)).abs() < 1e-6);
        assert!((radius_in_azimuth(0.0, std::f64::consts::FRAC_PI_2) - WGS84_A).abs() < 1e-6);
    }
}
