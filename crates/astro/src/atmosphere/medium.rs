//! The scattering and absorbing constituents of a clear, spherical atmosphere, per RGB channel
//! at the dominant wavelengths of the sRGB primaries (611, 549 and 464 nm; Bruneton's 680 and
//! 440 nm miss the ozone's Chappuis band, which peaks at 602 nm and turns the twilight sky
//! blue, and give a purple dusk), after Bruneton (2017) and Hillaire (2020, Table 1):
//! Rayleigh scattering of the air with an 8 km scale height, aerosols (Mie) with a 1.2 km scale
//! height and a Cornette–Shanks phase function, and ozone absorbing in a tent profile between 10
//! and 40 km. Lengths in metres, coefficients per metre.

/// Wavelengths of the R, G and B channels, nm: the dominant wavelengths of the sRGB primaries.
pub const WAVELENGTHS_NM: [f64; 3] = [611.0, 549.0, 464.0];

/// A spherical atmosphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Medium {
    /// Radius of the ground sphere, m.
    pub ground_radius: f64,
    /// Radius of the top of the atmosphere, m.
    pub top_radius: f64,
    /// Rayleigh scattering coefficient at sea level, m⁻¹: the optical depth of Hansen & Travis
    /// (1974, Space Sci. Rev. 16, 527, eq. 2.29), τ = 0.008569 λ⁻⁴ (1 + 0.0113 λ⁻² +
    /// 0.00013 λ⁻⁴) with λ in µm (0.0973 at 550 nm), over the scale height (Bruneton's
    /// 13.558 × 10⁻⁶ at 550 nm is 11 % more).
    pub rayleigh_scattering: [f64; 3],
    /// Rayleigh scale height, m.
    pub rayleigh_scale_height: f64,
    /// Aerosol scattering coefficient at sea level, m⁻¹.
    pub mie_scattering: [f64; 3],
    /// Aerosol extinction coefficient at sea level, m⁻¹.
    pub mie_extinction: [f64; 3],
    /// Aerosol scale height, m.
    pub mie_scale_height: f64,
    /// Aerosol phase-function asymmetry g.
    pub mie_g: f64,
    /// Ozone absorption coefficient at the peak of its profile, m⁻¹: Bruneton's 1.881 × 10⁻⁶
    /// at 550 nm (a column of 300 DU), scaled to the other channels by the ratio of the ozone
    /// cross sections (Serdyuchenko et al. 2014, Atmos. Meas. Tech. 7, 625, at 293 K: about
    /// 4.9, 3.3 and 0.5 × 10⁻²¹ cm² at 611, 549 and 464 nm).
    pub ozone_absorption: [f64; 3],
    /// Altitude of the ozone peak, m.
    pub ozone_center: f64,
    /// Half width of the ozone tent, m.
    pub ozone_half_width: f64,
    /// Diffuse reflectance of the ground.
    pub ground_albedo: [f64; 3],
}

/// Default aerosol optical depth at 550 nm: a clear continental sky (with the air's 0.108 and
/// ozone's 0.028 a zenith extinction of 0.26 mag in V, typical of a low site).
pub const DEFAULT_AOD_550: f64 = 0.1;

/// Ångström exponent of the aerosols' optical depth, τ ∝ λ^−α (continental aerosol, α ≈ 1.3).
pub const ANGSTROM_EXPONENT: f64 = 1.3;

impl Medium {
    /// The Earth's atmosphere with an aerosol optical depth `aod_550` at 550 nm at the zenith
    /// from sea level (single-scattering albedo 0.9, g = 0.8).
    pub fn earth(aod_550: f64) -> Medium {
        let h_m = 1_200.0;
        let aod = aod_550.max(0.0);
        let mie_extinction = super::medium::WAVELENGTHS_NM.map(|l| aod * (l / 550.0).powf(-ANGSTROM_EXPONENT) / h_m);
        Medium {
            ground_radius: 6_360_000.0,
            top_radius: 6_460_000.0,
            rayleigh_scattering: WAVELENGTHS_NM.map(|l| rayleigh_optical_depth(l) / 8_000.0),
            rayleigh_scale_height: 8_000.0,
            mie_scattering: mie_extinction.map(|e| 0.9 * e),
            mie_extinction,
            mie_scale_height: h_m,
            mie_g: 0.8,
            ozone_absorption: [2.79e-6, 1.881e-6, 0.285e-6],
            ozone_center: 25_000.0,
            ozone_half_width: 15_000.0,
            ground_albedo: [0.2, 0.2, 0.2],
        }
    }

    /// Relative densities (Rayleigh, Mie, ozone) at `height` metres above the ground.
    pub fn densities(&self, height: f64) -> (f64, f64, f64) {
        let h = height.max(0.0);
        let ozone = (1.0 - (h - self.ozone_center).abs() / self.ozone_half_width).max(0.0);
        ((-h / self.rayleigh_scale_height).exp(), (-h / self.mie_scale_height).exp(), ozone)
    }

    /// Extinction coefficient at `height`, m⁻¹ per channel.
    pub fn extinction(&self, height: f64) -> [f64; 3] {
        let (r, m, o) = self.densities(height);
        [0, 1, 2].map(|c| r * self.rayleigh_scattering[c] + m * self.mie_extinction[c] + o * self.ozone_absorption[c])
    }

    /// Scattering coefficients at `height` (Rayleigh, Mie), m⁻¹ per channel.
    pub fn scattering(&self, height: f64) -> ([f64; 3], [f64; 3]) {
        let (r, m, _) = self.densities(height);
        (self.rayleigh_scattering.map(|s| s * r), self.mie_scattering.map(|s| s * m))
    }
}

/// Rayleigh optical depth of the standard atmosphere from sea level at `lambda_nm`
/// (Hansen & Travis 1974, eq. 2.29).
pub fn rayleigh_optical_depth(lambda_nm: f64) -> f64 {
    let l = lambda_nm / 1000.0;
    0.008569 * l.powi(-4) * (1.0 + 0.0113 * l.powi(-2) + 0.00013 * l.powi(-4))
}

/// Rayleigh phase function, sr⁻¹: 3(1 + cos²θ)/(16π).
pub fn rayleigh_phase(cos_theta: f64) -> f64 {
    3.0 * (1.0 + cos_theta * cos_theta) / (16.0 * std::f64::consts::PI)
}

/// Cornette–Shanks phase function, sr⁻¹ (Cornette & Shanks 1992, Appl. Opt. 31, 3152, eq. 4):
/// 3(1 − g²)(1 + cos²θ) / (8π(2 + g²)(1 + g² − 2g cosθ)^{3/2}).
pub fn mie_phase(cos_theta: f64, g: f64) -> f64 {
    let g2 = g * g;
    3.0 * (1.0 - g2) * (1.0 + cos_theta * cos_theta)
        / (8.0 * std::f64::consts::PI * (2.0 + g2) * (1.0 + g2 - 2.0 * g * cos_theta).powf(1.5))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn integrate_phase(f: impl Fn(f64) -> f64) -> f64 {
        // ∫ p dΩ = 2π ∫ p(μ) dμ, midpoint rule.
        let n = 20_000;
        (0..n).map(|k| f(-1.0 + (k as f64 + 0.5) * 2.0 / n as f64) * 2.0 / n as f64).sum::<f64>()
            * std::f64::consts::TAU
    }

    #[test]
    fn phase_functions_are_normalised() {
        assert!((integrate_phase(rayleigh_phase) - 1.0).abs() < 1e-6);
        assert!((integrate_phase(|m| mie_phase(m, 0.8)) - 1.0).abs() < 1e-3);
    }

    #[test]
    fn zenith_optical_depths() {
        // Bucholtz (1995, Appl. Opt. 34, 2765; US standard atmosphere, independent of Hansen &
        // Travis' fit): 0.0973 at 550 nm, and a wavelength dependence close to λ^−4.05 in the
        // visible.
        let m = Medium::earth(DEFAULT_AOD_550);
        let tau = m.rayleigh_scattering.map(|b| b * m.rayleigh_scale_height);
        let at_550 = tau[1] * (549.0f64 / 550.0).powf(4.05);
        assert!((at_550 - 0.0973).abs() / 0.0973 < 0.02, "{at_550}");
        for c in [0, 2] {
            let expected = tau[1] * (WAVELENGTHS_NM[1] / WAVELENGTHS_NM[c]).powf(4.05);
            assert!((tau[c] - expected).abs() / expected < 0.03, "channel {c}: {} vs {expected}", tau[c]);
        }
        // The aerosol depth is the one asked for (at 550 nm; the channel is at 549 nm).
        let aod = m.mie_extinction[1] * m.mie_scale_height * (549.0f64 / 550.0).powf(ANGSTROM_EXPONENT);
        assert!((aod - 0.1).abs() < 1e-9, "{aod}");
    }
}
