//! Universal Transverse Mercator on the WGS 84 ellipsoid: the Krüger series to sixth order in
//! the third flattening n, as given by C. F. F. Karney, "Transverse Mercator with an accuracy
//! of a few nanometers", J. Geodesy 85 (2011) 475–485, eqs. (7)–(11) (conformal latitude),
//! (35) (the α series, forward) and (36) (the β series, inverse), with the Newton iteration of
//! its eqs. (19)–(21) for the latitude from the conformal latitude. Within the 6° zones UTM
//! uses, the truncation error is below 1 mm.
//!
//! Latitudes and longitudes in degrees in the interface, radians inside; eastings and
//! northings in metres with UTM's false easting 500 000 m and, south of the equator, false
//! northing 10 000 000 m; scale on the central meridian k0 = 0.9996.

/// WGS 84 semi-major axis, metres (NIMA TR8350.2, table 3.1).
pub const WGS84_A: f64 = 6_378_137.0;
/// WGS 84 flattening (NIMA TR8350.2, table 3.1).
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;
/// UTM's scale factor on the central meridian.
pub const UTM_K0: f64 = 0.9996;
const FALSE_EASTING: f64 = 500_000.0;
const FALSE_NORTHING_SOUTH: f64 = 10_000_000.0;

/// A UTM zone (1 … 60) and hemisphere.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UtmZone {
    /// Zone number, 1 … 60; central meridian −183° + 6° · zone.
    pub zone: u8,
    /// Northern hemisphere (no false northing) or southern (false northing 10 000 km).
    pub north: bool,
}

impl UtmZone {
    /// Central meridian of the zone, degrees east.
    pub fn central_meridian_deg(&self) -> f64 {
        -183.0 + 6.0 * f64::from(self.zone)
    }

    /// The zone of EPSG codes 32601–32660 (WGS 84 / UTM zone N) and 32701–32760 (S), or
    /// `None` for any other code.
    pub fn from_epsg(code: u32) -> Option<UtmZone> {
        match code {
            32601..=32660 => Some(UtmZone { zone: (code - 32600) as u8, north: true }),
            32701..=32760 => Some(UtmZone { zone: (code - 32700) as u8, north: false }),
            _ => None,
        }
    }
}

/// The series' constants (Karney 2011, eqs. 14 and 35–36), computed once per call from n.
struct Series {
    e: f64,
    a_rect: f64,
    alpha: [f64; 6],
    beta: [f64; 6],
}

fn series() -> Series {
    let f = WGS84_F;
    let n = f / (2.0 - f);
    let (n2, n3) = (n * n, n * n * n);
    let (n4, n5, n6) = (n2 * n2, n2 * n3, n3 * n3);
    let e = (f * (2.0 - f)).sqrt();
    // Rectifying radius A (eq. 14).
    let a_rect = WGS84_A / (1.0 + n) * (1.0 + n2 / 4.0 + n4 / 64.0 + n6 / 256.0);
    let alpha = [
        n / 2.0 - 2.0 / 3.0 * n2 + 5.0 / 16.0 * n3 + 41.0 / 180.0 * n4 - 127.0 / 288.0 * n5 + 7891.0 / 37800.0 * n6,
        13.0 / 48.0 * n2 - 3.0 / 5.0 * n3 + 557.0 / 1440.0 * n4 + 281.0 / 630.0 * n5 - 1983433.0 / 1935360.0 * n6,
        61.0 / 240.0 * n3 - 103.0 / 140.0 * n4 + 15061.0 / 26880.0 * n5 + 167603.0 / 181440.0 * n6,
        49561.0 / 161280.0 * n4 - 179.0 / 168.0 * n5 + 6601661.0 / 7257600.0 * n6,
        34729.0 / 80640.0 * n5 - 3418889.0 / 1995840.0 * n6,
        212378941.0 / 319334400.0 * n6,
    ];
    let beta = [
        n / 2.0 - 2.0 / 3.0 * n2 + 37.0 / 96.0 * n3 - 1.0 / 360.0 * n4 - 81.0 / 512.0 * n5 + 96199.0 / 604800.0 * n6,
        1.0 / 48.0 * n2 + 1.0 / 15.0 * n3 - 437.0 / 1440.0 * n4 + 46.0 / 105.0 * n5 - 1118711.0 / 3870720.0 * n6,
        17.0 / 480.0 * n3 - 37.0 / 840.0 * n4 - 209.0 / 4480.0 * n5 + 5569.0 / 90720.0 * n6,
        4397.0 / 161280.0 * n4 - 11.0 / 504.0 * n5 - 830251.0 / 7257600.0 * n6,
        4583.0 / 161280.0 * n5 - 108847.0 / 3991680.0 * n6,
        20648693.0 / 638668800.0 * n6,
    ];
    Series { e, a_rect, alpha, beta }
}

/// τ' = tan of the conformal latitude from τ = tan φ (Karney 2011, eqs. 7–9).
fn taup(tau: f64, e: f64) -> f64 {
    let tau1 = tau.hypot(1.0);
    let sig = (e * (e * tau / tau1).atanh()).sinh();
    tau * sig.hypot(1.0) - sig * tau1
}

/// Geodetic latitude and longitude (degrees, WGS 84) → (easting, northing) in metres in `zone`
/// (which need not be the point's own zone; the series stays accurate a few degrees past the
/// zone's edge). Karney 2011, eqs. (7)–(11) and (35).
pub fn forward(zone: UtmZone, lat_deg: f64, lon_deg: f64) -> (f64, f64) {
    let s = series();
    let phi = lat_deg.to_radians();
    let lam = (lon_deg - zone.central_meridian_deg() + 540.0).rem_euclid(360.0) - 180.0;
    let lam = lam.to_radians();
    let tp = taup(phi.tan(), s.e);
    let xip = tp.atan2(lam.cos());
    let etap = (lam.sin() / tp.hypot(lam.cos())).asinh();
    let (mut xi, mut eta) = (xip, etap);
    for (j, a) in s.alpha.iter().enumerate() {
        let k = 2.0 * (j + 1) as f64;
        xi += a * (k * xip).sin() * (k * etap).cosh();
        eta += a * (k * xip).cos() * (k * etap).sinh();
    }
    let easting = FALSE_EASTING + UTM_K0 * s.a_rect * eta;
    let mut northing = UTM_K0 * s.a_rect * xi;
    if !zone.north {
        northing += FALSE_NORTHING_SOUTH;
    }
    (easting, northing)
}

/// (easting, northing) in metres in `zone` → geodetic latitude and longitude in degrees
/// (WGS 84). Karney 2011, eqs. (36) and (19)–(21) (Newton's method for τ, at most 5 steps).
pub fn inverse(zone: UtmZone, easting: f64, northing: f64) -> (f64, f64) {
    let s = series();
    let y = if zone.north { northing } else { northing - FALSE_NORTHING_SOUTH };
    let xi = y / (UTM_K0 * s.a_rect);
    let eta = (easting - FALSE_EASTING) / (UTM_K0 * s.a_rect);
    let (mut xip, mut etap) = (xi, eta);
    for (j, b) in s.beta.iter().enumerate() {
        let k = 2.0 * (j + 1) as f64;
        xip -= b * (k * xi).sin() * (k * eta).cosh();
        etap -= b * (k * xi).cos() * (k * eta).sinh();
    }
    let tp = xip.sin() / etap.sinh().hypot(xip.cos());
    let lam = etap.sinh().atan2(xip.cos());
    let e2 = s.e * s.e;
    let mut tau = tp / (1.0 - e2);
    for _ in 0..5 {
        let tpi = taup(tau, s.e);
        let dtau = (tp - tpi) * (1.0 + (1.0 - e2) * tau * tau) / ((1.0 - e2) * tpi.hypot(1.0) * tau.hypot(1.0));
        tau += dtau;
        if dtau.abs() < 1e-14 * tau.abs().max(1.0) {
            break;
        }
    }
    let lon = zone.central_meridian_deg() + lam.to_degrees();
    (tau.atan().to_degrees(), (lon + 540.0).rem_euclid(360.0) - 180.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn central_meridian_and_equator() {
        let z = UtmZone { zone: 32, north: true };
        let (e, n) = forward(z, 0.0, 9.0);
        assert!((e - 500_000.0).abs() < 1e-6 && n.abs() < 1e-6, "{e} {n}");
        // Round trip far from the centre of the zone.
        let (e, n) = forward(z, 61.3, 12.4);
        let (lat, lon) = inverse(z, e, n);
        assert!((lat - 61.3).abs() < 1e-10 && (lon - 12.4).abs() < 1e-10, "{lat} {lon}");
        assert_eq!(UtmZone::from_epsg(32733), Some(UtmZone { zone: 33, north: false }));
        assert_eq!(UtmZone::from_epsg(32661), None);
    }
}
