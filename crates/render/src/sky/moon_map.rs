//! The Moon's face: the albedo of its near side as the large maria and two bright ray craters,
//! each a soft-edged spherical cap, so the disc shows the "man in the Moon" a user knows instead
//! of a flat disc.
//!
//! Positions and diameters are the IAU's (Gazetteer of Planetary Nomenclature, selenographic
//! latitude and east longitude of each feature's centre, its diameter in km over 30.34 km per
//! degree); Oceanus Procellarum and Mare Frigoris, long and irregular, are chains of caps along
//! them. The maria's albedo is about 0.07 against the highlands' 0.12–0.13 (Lucey et al. 2006,
//! "Understanding the lunar surface and space-Moon interactions", Rev. Mineral. Geochem. 60), a
//! ratio of 0.55; the young ray craters Tycho and Copernicus are brighter than the highlands.
//!
//! The map is placed on the disc with the selenographic pole along the ecliptic's (the Moon's
//! equator is inclined 1.54° to the ecliptic, Cassini's laws) and the mean sub-Earth point at
//! the disc's centre: optical libration (up to 7.9° in longitude and 6.7° in latitude, Meeus,
//! Astronomical Algorithms, ch. 53) is left out, so a feature may sit up to about 8° of
//! selenographic arc from its true place — a fraction of a pixel on a Moon 20 pixels wide.

/// One feature: a cap of angular `radius_deg` around (`lat_deg`, `lon_deg`) (selenographic,
/// east positive, degrees) whose albedo relative to the highlands is `albedo`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Feature {
    /// Selenographic latitude of the centre, degrees.
    pub lat_deg: f32,
    /// Selenographic east longitude of the centre, degrees.
    pub lon_deg: f32,
    /// Angular radius, degrees of selenographic arc.
    pub radius_deg: f32,
    /// Albedo relative to the highlands' (1).
    pub albedo: f32,
}

const fn f(lat_deg: f32, lon_deg: f32, radius_deg: f32, albedo: f32) -> Feature {
    Feature { lat_deg, lon_deg, radius_deg, albedo }
}

/// Albedo of the maria relative to the highlands'.
pub const MARE: f32 = 0.55;

/// The near side's features.
pub const FEATURES: [Feature; 34] = [
    f(32.8, -15.6, 18.9, MARE), // Mare Imbrium, 1146 km
    f(28.0, 17.5, 11.1, MARE),  // Mare Serenitatis, 674 km
    f(8.5, 31.4, 12.0, MARE),   // Mare Tranquillitatis, 873 km (irregular: three caps)
    f(2.0, 24.0, 7.0, MARE),
    f(14.0, 36.0, 7.0, MARE),
    f(17.0, 59.1, 9.2, MARE), // Mare Crisium, 556 km
    f(-4.0, 51.0, 8.0, MARE), // Mare Fecunditatis, 909 km (long north–south: three caps)
    f(-12.0, 53.0, 7.0, MARE),
    f(3.0, 48.0, 5.0, MARE),
    f(-15.2, 35.5, 5.5, MARE),   // Mare Nectaris, 333 km
    f(-21.3, -16.6, 11.8, MARE), // Mare Nubium, 715 km
    f(-24.4, -38.6, 6.4, MARE),  // Mare Humorum, 389 km
    f(-10.0, -23.1, 6.2, MARE),  // Mare Cognitum, 376 km
    f(7.5, -30.9, 8.5, MARE),    // Mare Insularum, 513 km
    f(13.3, 3.6, 4.0, MARE),     // Mare Vaporum, 245 km
    f(2.0, 1.0, 3.5, MARE),      // Sinus Medii, 335 km
    f(10.9, -8.8, 4.5, MARE),    // Sinus Aestuum, 290 km
    f(44.8, -31.5, 4.3, MARE),   // Sinus Iridum, 260 km
    f(13.3, 86.1, 6.9, MARE),    // Mare Marginis, 420 km
    f(1.3, 87.5, 6.1, MARE),     // Mare Smythii, 373 km
    f(20.0, 40.0, 5.0, MARE),    // the strait between Serenitatis and Tranquillitatis
    // Oceanus Procellarum (centre 18.4° N 57.4° W, 2568 km): the western third of the disc
    // from 10° S to 50° N, as caps along it.
    f(42.0, -48.0, 11.0, MARE),
    f(28.0, -55.0, 14.0, MARE),
    f(14.0, -60.0, 15.0, MARE),
    f(0.0, -55.0, 13.0, MARE),
    f(-8.0, -44.0, 9.0, MARE),
    f(20.0, -42.0, 9.0, MARE),
    // Mare Frigoris (centre 56.0° N 1.4° E, 1596 km long east–west), along its length.
    f(57.0, -30.0, 5.5, MARE),
    f(57.5, -8.0, 6.0, MARE),
    f(56.0, 14.0, 5.5, MARE),
    f(54.0, 34.0, 4.5, MARE),
    f(52.0, -45.0, 5.0, MARE),
    // The bright ray craters.
    f(-43.3, -11.2, 2.5, 1.45), // Tycho, 85 km (with its rays' halo)
    f(9.6, -20.1, 1.8, 1.3),    // Copernicus, 96 km
];

/// The relative albedo at selenographic (`lat`, `lon`) (radians, east positive): 1 in the
/// highlands, [`MARE`] inside the maria. Each feature covers its cap fully inside 0.7 of its
/// radius and fades out by 1.2 of it; the maria's coverages combine as 1 − Π(1 − wₖ), so that
/// the caps of one mare merge into one dark area with a soft edge; a crater brightens where
/// it lies.
pub fn relative_albedo(lat: f32, lon: f32) -> f32 {
    let p = unit(lat, lon);
    let mut clear = 1.0f32;
    let mut bright = 1.0f32;
    for ft in FEATURES {
        let c = unit(ft.lat_deg.to_radians(), ft.lon_deg.to_radians());
        let d = (p[0] * c[0] + p[1] * c[1] + p[2] * c[2]).clamp(-1.0, 1.0).acos();
        let r = ft.radius_deg.to_radians();
        let w = 1.0 - smoothstep(0.7 * r, 1.2 * r, d);
        if ft.albedo < 1.0 {
            clear *= 1.0 - w;
        } else {
            bright = bright.max(1.0 + (ft.albedo - 1.0) * w);
        }
    }
    (1.0 + (MARE - 1.0) * (1.0 - clear)) * bright
}

/// The mean of [`relative_albedo`] over the disc of the near side as seen from the Earth
/// (uniform in the disc's area), by a 96 × 96 grid: the factor by which the map is divided so
/// that the Moon's total brightness (its magnitude) stays what photometry says (about 0.86).
pub fn mean_near_side() -> f32 {
    static MEAN: std::sync::OnceLock<f32> = std::sync::OnceLock::new();
    *MEAN.get_or_init(|| {
        let n = 96;
        let (mut sum, mut count) = (0.0f64, 0usize);
        for j in 0..n {
            for i in 0..n {
                let (y, z) = (-1.0 + (2 * i + 1) as f32 / n as f32, -1.0 + (2 * j + 1) as f32 / n as f32);
                let r2 = y * y + z * z;
                if r2 >= 1.0 {
                    continue;
                }
                let x = (1.0 - r2).sqrt();
                sum += relative_albedo(z.asin(), y.atan2(x)) as f64;
                count += 1;
            }
        }
        (sum / count.max(1) as f64) as f32
    })
}

/// The map as WGSL for sky.wgsl: `moon_face(p) -> f32`, [`relative_albedo`] at the unit
/// vector `p` of the Moon's frame (x toward the mean sub-Earth point, y east, z north), one
/// straight line per feature with its centre and radius as constants, so that no array of the
/// features is copied into a function variable to be indexed (SPIR-V declares function
/// variables at the top of the entry point, outside the Moon's branch).
pub fn wgsl() -> String {
    let mut body = String::new();
    for ft in FEATURES {
        let c = unit(ft.lat_deg.to_radians(), ft.lon_deg.to_radians());
        let cap =
            format!("moon_cap(p, vec3<f32>({:.6}, {:.6}, {:.6}), {:.6})", c[0], c[1], c[2], ft.radius_deg.to_radians());
        if ft.albedo < 1.0 {
            body += &format!("    clear *= 1.0 - {cap};\n");
        } else {
            body += &format!("    bright = max(bright, 1.0 + {:.4} * {cap});\n", ft.albedo - 1.0);
        }
    }
    format!(
        "fn moon_cap(p: vec3<f32>, c: vec3<f32>, r: f32) -> f32 {{\n    let d = acos(clamp(dot(p, c), -1.0, 1.0));\n    return 1.0 - smoothstep(0.7 * r, 1.2 * r, d);\n}}\n\nfn moon_face(p: vec3<f32>) -> f32 {{\n    var clear = 1.0;\n    var bright = 1.0;\n{body}    return (1.0 + {:.4} * (1.0 - clear)) * bright;\n}}\n",
        MARE - 1.0
    )
}

/// The unit vector of selenographic (`lat`, `lon`) in the Moon's frame (x toward longitude 0 on
/// the equator, y toward 90° E, z north).
fn unit(lat: f32, lon: f32) -> [f32; 3] {
    [lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin()]
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_maria_are_dark_and_the_highlands_bright() {
        let at = |lat: f32, lon: f32| relative_albedo(lat.to_radians(), lon.to_radians());
        // Mare Imbrium's and Mare Crisium's centres (IAU), the southern highlands near Maginus.
        assert!((at(32.8, -15.6) - MARE).abs() < 1e-3);
        assert!((at(17.0, 59.1) - MARE).abs() < 1e-3);
        assert!((at(-50.0, -6.0) - 1.0).abs() < 1e-3);
        assert!(at(-43.3, -11.2) > 1.3, "Tycho");
        // The maria cover about 31 % of the near side (Head 1976), so the disc's mean is near
        // 1 − 0.31 × 0.45 = 0.86 (the caps are an approximation: within 0.05).
        let m = mean_near_side();
        assert!((m - 0.86).abs() < 0.05, "mean {m}");
    }
}
