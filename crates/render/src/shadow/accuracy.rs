//! How far the shadow maps are from the exact answer: the `shadow` AOV of a frame compared,
//! pixel by pixel, with shadow rays cast from its `position` AOV against the scene's BVH
//! ([`scene::light_visibility::SceneOccluder`]), for the centre of the light's disc.

use crate::aov::Aovs;
use glam::Vec3;
use rayon::prelude::*;
use scene::light_visibility::SceneOccluder;

/// The comparison of one frame.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Accuracy {
    /// Surface pixels compared (facing the light).
    pub compared: usize,
    /// Lit by the ray caster but shown shadowed (shadow < 0.5).
    pub false_shadow: usize,
    /// Shadowed by the ray caster but shown lit.
    pub false_light: usize,
    /// Surface pixels left out because they face away from the light (n · l ≤ 0.01).
    pub turned_away: usize,
}

impl Accuracy {
    /// The share of compared pixels misclassified, percent.
    pub fn percent_wrong(&self) -> f64 {
        100.0 * (self.false_shadow + self.false_light) as f64 / self.compared.max(1) as f64
    }
}

/// The verdict on one pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// No surface.
    Sky,
    /// The surface faces away from the light.
    TurnedAway,
    /// Lit, and shown lit.
    Lit,
    /// In shadow, and shown in shadow.
    Shadowed,
    /// Lit but shown in shadow.
    FalseShadow,
    /// In shadow but shown lit.
    FalseLight,
}

/// The verdict on every pixel of the frame (rows top to bottom): its `shadow` AOV against the
/// ray-cast truth toward the unit vector `to_light` (world frame). Pixels are classified lit
/// where shadow ≥ 0.5. Render the frame without normal maps so the `normal` AOV is the
/// interpolated mesh normal the rays start from.
pub fn verdicts(aovs: &Aovs, occluder: &SceneOccluder, to_light: Vec3) -> Vec<Verdict> {
    aovs.surface
        .par_iter()
        .zip(aovs.normal_shadow.par_iter())
        .map(|(s, ns)| {
            let Some(p) = s else { return Verdict::Sky };
            let n = Vec3::new(ns[0], ns[1], ns[2]).normalize_or_zero();
            if n.dot(to_light) <= 0.01 {
                return Verdict::TurnedAway;
            }
            let truth = occluder.is_lit(Vec3::new(p[0], p[1], p[2]), Some(n), to_light);
            match (truth, ns[3] >= 0.5) {
                (true, true) => Verdict::Lit,
                (false, false) => Verdict::Shadowed,
                (true, false) => Verdict::FalseShadow,
                (false, true) => Verdict::FalseLight,
            }
        })
        .collect()
}

/// The counts of [`verdicts`].
pub fn compare(aovs: &Aovs, occluder: &SceneOccluder, to_light: Vec3) -> Accuracy {
    let mut a = Accuracy::default();
    for v in verdicts(aovs, occluder, to_light) {
        match v {
            Verdict::Sky => {}
            Verdict::TurnedAway => a.turned_away += 1,
            Verdict::Lit | Verdict::Shadowed => a.compared += 1,
            Verdict::FalseShadow => {
                a.compared += 1;
                a.false_shadow += 1;
            }
            Verdict::FalseLight => {
                a.compared += 1;
                a.false_light += 1;
            }
        }
    }
    a
}

/// The verdicts as an RGBA picture for a person: lit white, shadowed grey, turned away dark
/// blue, sky black, false shadow red, false light green.
pub fn verdict_image(v: &[Verdict]) -> Vec<u8> {
    v.iter()
        .flat_map(|v| match v {
            Verdict::Sky => [0, 0, 0, 255],
            Verdict::TurnedAway => [20, 20, 70, 255],
            Verdict::Lit => [230, 230, 230, 255],
            Verdict::Shadowed => [110, 110, 110, 255],
            Verdict::FalseShadow => [255, 0, 0, 255],
            Verdict::FalseLight => [0, 255, 0, 255],
        })
        .collect()
}
