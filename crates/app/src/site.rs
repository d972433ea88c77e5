//! The site around a scene: the ground beyond the model to the horizon, a Stellarium landscape
//! and a terrain's horizon, as the renderer draws them and as the light is hidden by them.

use render::offscreen::FrameLight;
use render::sky::landscape::LandscapeLayer;
use scene::horizon_line::HorizonLine;
use scene::Scene;

/// The part of a disc of angular radius `radius` whose centre is `above` the horizon (both
/// radians) that shows over it: the area above a chord, 1 − (acos x − x√(1 − x²))/π with
/// x = above / radius; 0 or 1 for a point.
pub fn disc_fraction_above(above: f64, radius: f64) -> f64 {
    if radius <= 0.0 {
        return if above > 0.0 { 1.0 } else { 0.0 };
    }
    let x = (above / radius).clamp(-1.0, 1.0);
    1.0 - (x.acos() - x * (1.0 - x * x).sqrt()) / std::f64::consts::PI
}

/// `light` with its direct term scaled by the part of its disc above `horizon` (the light
/// set behind a ridge leaves the scene in the shade).
pub fn light_over(light: FrameLight, horizon: &HorizonLine) -> FrameLight {
    let d = light.direction.map(f64::from);
    let az = d[0].atan2(d[1]).to_degrees();
    let alt = d[2].clamp(-1.0, 1.0).asin();
    let above = alt - horizon.altitude_at(az).to_radians();
    let f = disc_fraction_above(above, light.angular_radius as f64) as f32;
    FrameLight { directional: light.directional.map(|c| c * f), ..light }
}

/// The eye's height above the ground the flat fill lies on, metres: above the scene's lowest
/// walkable ground height there (at least 0.1 m).
pub fn eye_height_over_ground(scene: &Scene, eye: glam::DVec3) -> f32 {
    let ground = scene.heightmap.height_scan(eye.x as f32, eye.y as f32) as f64;
    (eye.z - ground).max(0.1) as f32
}

/// The landscape layer of a scene without a landscape or terrain: its ground continued as a
/// plane to the horizon, in the mean colour of the model's upward-facing surfaces, so the world
/// does not end at the model's edge.
pub fn ground_layer(scene: &Scene, eye: glam::DVec3) -> LandscapeLayer {
    LandscapeLayer::flat_ground(eye_height_over_ground(scene, eye), scene::albedo::ground_albedo(scene))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disc_fraction() {
        assert_eq!(disc_fraction_above(0.0, 0.01), 0.5);
        assert_eq!(disc_fraction_above(0.02, 0.01), 1.0);
        assert_eq!(disc_fraction_above(-0.02, 0.01), 0.0);
        // Half the radius above: the segment below a chord at x = −½ is (π/3 − √3/4)/π = 19.6 %.
        let f = disc_fraction_above(0.005, 0.01);
        assert!((f - (1.0 - 0.19550)).abs() < 1e-4, "{f}");
        assert_eq!(disc_fraction_above(1e-9, 0.0), 1.0);
    }
}
