//! Radiance of the clear sky: single scattering of the light by air and aerosols, shadowed by
//! the Earth, plus the multiple-scattering term of Hillaire (2020, §5.5: the second order with
//! an isotropic phase, summed as the geometric series F_ms = 1/(1 − f_ms), eqs. 6–10), and the
//! light reflected by the ground when a ray meets it. Each ray is marched with Hillaire's
//! energy-conserving segment integral S·(1 − e^{−σ_t Δt})/σ_t.
//!
//! Every radiance is per unit illuminance of the light at the top of the atmosphere, sr⁻¹
//! (see [`super`] for the units and frames).

use super::medium::{mie_phase, rayleigh_phase, Medium, DEFAULT_AOD_550};
use super::transmittance::{distance_to_ground, distance_to_sphere, hits_ground, TransmittanceTable};
use std::f64::consts::PI;
use std::sync::OnceLock;

const MS_MU: usize = 32;
const MS_H: usize = 32;
const IRR_MU: usize = 64;
/// Steps of each view ray.
const VIEW_STEPS: usize = 40;

/// A sky model: the medium and its precomputed tables (transmittance, multiple scattering,
/// the sky's irradiance on the ground).
#[derive(Debug, Clone)]
pub struct SkyModel {
    /// The atmosphere.
    pub medium: Medium,
    transmittance: TransmittanceTable,
    multiple: Vec<[f64; 3]>,
    ground_irradiance: Vec<[f64; 3]>,
}

/// A point along a ray: radius, and cosine of the light's zenith angle there.
fn at(r0: f64, mu: f64, t: f64, light: [f64; 3], dir: [f64; 3]) -> (f64, f64) {
    // The observer at (0, 0, r0): x = (t dx, t dy, r0 + t dz).
    let x = [t * dir[0], t * dir[1], r0 + t * dir[2]];
    let r = (r0 * r0 + t * t + 2.0 * r0 * mu * t).sqrt();
    let mu_l = (x[0] * light[0] + x[1] * light[1] + x[2] * light[2]) / r;
    (r, mu_l.clamp(-1.0, 1.0))
}

fn add_scaled(acc: &mut [f64; 3], v: [f64; 3], s: f64) {
    for c in 0..3 {
        acc[c] += v[c] * s;
    }
}

impl SkyModel {
    /// The model of the Earth with the default aerosols, built once.
    pub fn earth() -> &'static SkyModel {
        static M: OnceLock<SkyModel> = OnceLock::new();
        M.get_or_init(|| SkyModel::new(Medium::earth(DEFAULT_AOD_550)))
    }

    /// Builds the tables for `medium` (a few hundred thousand samples).
    pub fn new(medium: Medium) -> SkyModel {
        let transmittance = TransmittanceTable::new(&medium);
        let mut m = SkyModel { medium, transmittance, multiple: Vec::new(), ground_irradiance: Vec::new() };
        m.multiple = m.multiple_scattering_table();
        m.ground_irradiance = (0..IRR_MU)
            .map(|i| {
                let mu_s = -1.0 + 2.0 * i as f64 / (IRR_MU - 1) as f64;
                let l = [(1.0 - mu_s * mu_s).max(0.0).sqrt(), 0.0, mu_s];
                m.diffuse_irradiance_with(0.0, l, false)
            })
            .collect();
        m
    }

    /// Transmittance from an observer `height` metres above the ground toward altitude `alt`
    /// (radians) to the top of the atmosphere; zero below the horizon the ground makes.
    pub fn transmittance(&self, height: f64, alt: f64) -> [f64; 3] {
        self.transmittance.to_top(self.medium.ground_radius + height.max(0.0), alt.sin())
    }

    /// Hillaire's Ψ_ms at radius `r` for the light at zenith cosine `mu_s` (bilinear).
    fn psi_ms(&self, r: f64, mu_s: f64) -> [f64; 3] {
        let m = &self.medium;
        let xh = ((r - m.ground_radius) / (m.top_radius - m.ground_radius)).clamp(0.0, 1.0).sqrt();
        let xm = ((mu_s + 1.0) / 2.0).clamp(0.0, 1.0);
        let (fi, fj) = (xm * (MS_MU - 1) as f64, xh * (MS_H - 1) as f64);
        let (i0, j0) = ((fi as usize).min(MS_MU - 2), (fj as usize).min(MS_H - 2));
        let (a, b) = (fi - i0 as f64, fj - j0 as f64);
        let v = |i: usize, j: usize| self.multiple[j * MS_MU + i];
        let (v00, v10, v01, v11) = (v(i0, j0), v(i0 + 1, j0), v(i0, j0 + 1), v(i0 + 1, j0 + 1));
        [0, 1, 2].map(|c| (1.0 - b) * ((1.0 - a) * v00[c] + a * v10[c]) + b * ((1.0 - a) * v01[c] + a * v11[c]))
    }

    fn multiple_scattering_table(&self) -> Vec<[f64; 3]> {
        let m = &self.medium;
        let mut out = Vec::with_capacity(MS_MU * MS_H);
        let p_u = 1.0 / (4.0 * PI);
        for j in 0..MS_H {
            let xh = j as f64 / (MS_H - 1) as f64;
            let r0 = m.ground_radius + xh * xh * (m.top_radius - m.ground_radius);
            for i in 0..MS_MU {
                let mu_s = -1.0 + 2.0 * i as f64 / (MS_MU - 1) as f64;
                let light = [(1.0 - mu_s * mu_s).max(0.0).sqrt(), 0.0, mu_s];
                let (mut l2, mut fms) = ([0.0; 3], [0.0; 3]);
                let n = 8;
                for a in 0..n {
                    for b in 0..n {
                        let mu = 1.0 - 2.0 * (a as f64 + 0.5) / n as f64;
                        let phi = 2.0 * PI * (b as f64 + 0.5) / n as f64;
                        let s = (1.0 - mu * mu).max(0.0).sqrt();
                        let dir = [s * phi.cos(), s * phi.sin(), mu];
                        let (l, f) = self.march_isotropic(r0, dir, light, p_u);
                        add_scaled(&mut l2, l, 1.0 / (n * n) as f64);
                        add_scaled(&mut fms, f, 1.0 / (n * n) as f64);
                    }
                }
                out.push([0, 1, 2].map(|c| l2[c] / (1.0 - fms[c]).max(1e-6)));
            }
        }
        out
    }

    /// One ray of the multiple-scattering table: (L′·P_u, L_f·P_u) of Hillaire's eqs. 7–8.
    fn march_isotropic(&self, r0: f64, dir: [f64; 3], light: [f64; 3], p_u: f64) -> ([f64; 3], [f64; 3]) {
        let m = &self.medium;
        let mu = dir[2];
        let ground = distance_to_ground(m, r0, mu);
        let t_max = ground.or_else(|| distance_to_sphere(r0, mu, m.top_radius)).unwrap_or(0.0);
        let steps = 20;
        let dt = t_max / steps as f64;
        let (mut l, mut f, mut tr) = ([0.0; 3], [0.0; 3], [1.0; 3]);
        for k in 0..steps {
            let t = (k as f64 + 0.5) * dt;
            let (r, mu_l) = at(r0, mu, t, light, dir);
            let h = r - m.ground_radius;
            let (sr, sm) = m.scattering(h);
            let ext = m.extinction(h);
            let t_sun = self.transmittance.to_top(r, mu_l);
            for c in 0..3 {
                let ss = sr[c] + sm[c];
                let seg = if ext[c] > 0.0 { (1.0 - (-ext[c] * dt).exp()) / ext[c] } else { dt };
                l[c] += tr[c] * ss * t_sun[c] * p_u * seg;
                f[c] += tr[c] * ss * p_u * seg;
                tr[c] *= (-ext[c] * dt).exp();
            }
        }
        if ground.is_some() {
            let (r, mu_l) = at(r0, mu, t_max, light, dir);
            let t_sun = self.transmittance.to_top(r, mu_l);
            for c in 0..3 {
                // The ground's reflected radiance into the isotropic second order (eq. 7).
                l[c] += tr[c] * t_sun[c] * mu_l.max(0.0) * m.ground_albedo[c] / PI;
            }
        }
        (l, f)
    }

    /// Radiance of the sky seen from `height` metres above the ground in the direction `view`
    /// (unit, east-north-up) with the light toward `light` (unit, east-north-up, geometric),
    /// per unit illuminance of the light at the top of the atmosphere, sr⁻¹ (linear sRGB). A
    /// ray below the horizon sees the ground through the air between.
    pub fn radiance(&self, height: f64, view: [f64; 3], light: [f64; 3]) -> [f64; 3] {
        self.radiance_with(height, view, light, true)
    }

    fn radiance_with(&self, height: f64, view: [f64; 3], light: [f64; 3], with_ground: bool) -> [f64; 3] {
        let m = &self.medium;
        let r0 = m.ground_radius + height.max(0.0);
        let mu = view[2].clamp(-1.0, 1.0);
        let ground = distance_to_ground(m, r0, mu);
        let Some(t_max) = ground.or_else(|| distance_to_sphere(r0, mu, m.top_radius)) else { return [0.0; 3] };
        let cos_theta = view[0] * light[0] + view[1] * light[1] + view[2] * light[2];
        let (pr, pm) = (rayleigh_phase(cos_theta), mie_phase(cos_theta, m.mie_g));
        let (mut l, mut tr) = ([0.0; 3], [1.0; 3]);
        // Quadratically spaced samples: dense near the observer where the air is thick.
        let mut t_prev = 0.0;
        for k in 0..VIEW_STEPS {
            let t1 = t_max * ((k + 1) as f64 / VIEW_STEPS as f64).powi(2);
            let dt = t1 - t_prev;
            let t = t_prev + 0.5 * dt;
            t_prev = t1;
            let (r, mu_l) = at(r0, mu, t, light, view);
            let h = r - m.ground_radius;
            let (sr, sm) = m.scattering(h);
            let ext = m.extinction(h);
            let t_sun = self.transmittance.to_top(r, mu_l);
            let ms = self.psi_ms(r, mu_l);
            for c in 0..3 {
                let s = (sr[c] * pr + sm[c] * pm) * t_sun[c] + (sr[c] + sm[c]) * ms[c];
                let seg = if ext[c] > 0.0 { (1.0 - (-ext[c] * dt).exp()) / ext[c] } else { dt };
                l[c] += tr[c] * s * seg;
                tr[c] *= (-ext[c] * dt).exp();
            }
        }
        if with_ground && ground.is_some() {
            let (r, mu_l) = at(r0, mu, t_max, light, view);
            let direct = self.transmittance.to_top(r, mu_l).map(|t| t * mu_l.max(0.0));
            let sky = self.ground_sky_irradiance(mu_l);
            for c in 0..3 {
                l[c] += tr[c] * m.ground_albedo[c] / PI * (direct[c] + sky[c]);
            }
        }
        l
    }

    /// The sky's irradiance on horizontal ground for the light at zenith cosine `mu_s`.
    fn ground_sky_irradiance(&self, mu_s: f64) -> [f64; 3] {
        if self.ground_irradiance.is_empty() {
            return [0.0; 3];
        }
        let f = ((mu_s + 1.0) / 2.0).clamp(0.0, 1.0) * (IRR_MU - 1) as f64;
        let i = (f as usize).min(IRR_MU - 2);
        let a = f - i as f64;
        let (v0, v1) = (self.ground_irradiance[i], self.ground_irradiance[i + 1]);
        [0, 1, 2].map(|c| (1.0 - a) * v0[c] + a * v1[c])
    }

    /// The sky's illuminance on a horizontal surface `height` metres above the ground (the
    /// upper hemisphere, direct light excluded), per unit illuminance of the light at the top
    /// of the atmosphere (dimensionless, linear sRGB), for the light toward `light`.
    pub fn diffuse_irradiance(&self, height: f64, light: [f64; 3]) -> [f64; 3] {
        self.diffuse_irradiance_with(height, light, true)
    }

    fn diffuse_irradiance_with(&self, height: f64, light: [f64; 3], with_ground: bool) -> [f64; 3] {
        // E = ∫ L cos θ dω = ∫₀^{2π} ∫₀¹ L μ dμ dφ: midpoint rule, 12 × 16 directions.
        let (n_mu, n_phi) = (12, 16);
        let mut e = [0.0; 3];
        for a in 0..n_mu {
            // Denser toward the horizon (μ = u²), where the sky changes fastest.
            let (u0, u1) = (a as f64 / n_mu as f64, (a + 1) as f64 / n_mu as f64);
            let (mu0, mu1) = (u0 * u0, u1 * u1);
            let mu = 0.5 * (mu0 + mu1);
            let s = (1.0 - mu * mu).max(0.0).sqrt();
            for b in 0..n_phi {
                let phi = 2.0 * PI * (b as f64 + 0.5) / n_phi as f64;
                let v = [s * phi.cos(), s * phi.sin(), mu];
                let l = self.radiance_with(height, v, light, with_ground);
                add_scaled(&mut e, l, mu * (mu1 - mu0) * 2.0 * PI / n_phi as f64);
            }
        }
        e
    }

    /// The direct light's illuminance on a surface facing it, from `height`, for the light at
    /// altitude `alt` (radians; the apparent altitude, whose air mass the bent ray has), per
    /// unit illuminance at the top of the atmosphere: the transmittance.
    pub fn direct(&self, height: f64, alt: f64) -> [f64; 3] {
        self.transmittance(height, alt)
    }

    /// Whether a view ray from `height` toward zenith cosine `mu` meets the ground.
    pub fn meets_ground(&self, height: f64, mu: f64) -> bool {
        hits_ground(&self.medium, self.medium.ground_radius + height.max(0.0), mu)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::luminance;

    /// The Sun's illuminance at the top of the atmosphere at 1 AU, lux (V = −26.74).
    const SUN_LUX: f64 = 126_700.0;

    fn toward(alt_deg: f64, az_deg: f64) -> [f64; 3] {
        let (a, z) = (alt_deg.to_radians(), az_deg.to_radians());
        [a.cos() * z.sin(), a.cos() * z.cos(), a.sin()]
    }

    /// Horizontal illuminance, lux, from the Sun at geometric altitude `alt_deg` and the sky.
    fn horizontal_lux(m: &SkyModel, alt_deg: f64) -> f64 {
        let l = toward(alt_deg, 180.0);
        let sky = luminance(m.diffuse_irradiance(0.0, l));
        let direct = luminance(m.direct(0.0, alt_deg.to_radians())) * alt_deg.to_radians().sin().max(0.0);
        SUN_LUX * (sky + direct)
    }

    #[test]
    fn twilight_illuminance_as_published() {
        // AMS Glossary of Meteorology, "civil twilight" and "astronomical twilight": on a clear
        // evening the horizontal illuminance falls from ~585–410 lx at sunset (geometric centre
        // at 0°) to ~3.5–2 lx at −6°, and is ~0.008 lx at −12°. The model gives about 855, 5.5
        // and 0.011 lx (aerosol depth 0.1; 1010, 6.7, 0.012 lx without aerosols), up to twice
        // those values: a factor of two is accepted, the spread of clear-sky measurements with
        // aerosols, ozone and ground albedo; an error in the Earth's shadow or the multiple
        // scattering is a factor of ten or more.
        let m = SkyModel::earth();
        let e0 = horizontal_lux(m, 0.0);
        let e6 = horizontal_lux(m, -6.0);
        let e12 = horizontal_lux(m, -12.0);
        eprintln!("sunset {e0:.1} lx, -6° {e6:.3} lx, -12° {e12:.5} lx");
        assert!((205.0..=1170.0).contains(&e0), "sunset {e0} lx");
        assert!((1.0..=7.0).contains(&e6), "civil twilight end {e6} lx");
        assert!((0.004..=0.016).contains(&e12), "nautical twilight end {e12} lx");
        // The fall through civil twilight, ~120–290× in the Glossary's figures.
        assert!((100.0..=300.0).contains(&(e0 / e6)), "{}", e0 / e6);
    }

    #[test]
    fn daylight_illuminance_as_published() {
        // Clear-sky horizontal illuminance with the Sun at 60°: direct ~80 klx (CIE 110-1994's
        // clear-sky direct illuminance), diffuse 10–20 klx, the total ~90–110 klx.
        let m = SkyModel::earth();
        let l = toward(60.0, 180.0);
        let sky = SUN_LUX * luminance(m.diffuse_irradiance(0.0, l));
        let total = horizontal_lux(m, 60.0);
        eprintln!("sun at 60°: sky {sky:.0} lx, total {total:.0} lx");
        assert!((8_000.0..=20_000.0).contains(&sky), "diffuse {sky}");
        assert!((80_000.0..=115_000.0).contains(&total), "total {total}");
    }

    #[test]
    fn the_noon_sky_is_blue_and_the_sunset_horizon_red() {
        let m = SkyModel::earth();
        let zenith = m.radiance(0.0, [0.0, 0.0, 1.0], toward(60.0, 180.0));
        assert!(zenith[2] > zenith[1] && zenith[1] > zenith[0], "zenith {zenith:?}");
        // Toward the setting Sun, just above the horizon.
        let glow = m.radiance(0.0, toward(2.0, 270.0), toward(0.0, 270.0));
        assert!(glow[0] > glow[2], "sunset glow {glow:?}");
        // The sky is darker 90° from the Sun than near it.
        let near = luminance(m.radiance(0.0, toward(40.0, 180.0), toward(30.0, 180.0)));
        let far = luminance(m.radiance(0.0, toward(60.0, 90.0), toward(30.0, 180.0)));
        assert!(near > 2.0 * far, "{near} vs {far}");
    }
}
