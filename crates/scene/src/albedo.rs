//! The colour of a scene's ground as a whole: what the ground beyond the model is drawn with,
//! so the model's own ground blends into it at its edge.

use crate::scene::Scene;

/// Albedo (linear RGB) used when a scene has no upward-facing surface: a dry grassland's, about
/// 0.2 (the broadband albedo of grass is 0.16–0.26; Oke, *Boundary Layer Climates*, 1987,
/// table 1.1), slightly green.
pub const DEFAULT_GROUND_ALBEDO: [f32; 3] = [0.17, 0.19, 0.12];

/// sRGB-encoded 8-bit value to linear (IEC 61966-2-1).
fn srgb_to_linear(c: u8) -> f32 {
    let x = c as f32 / 255.0;
    if x <= 0.04045 {
        x / 12.92
    } else {
        ((x + 0.055) / 1.055).powf(2.4)
    }
}

/// The area-weighted mean albedo (linear RGB) of the scene's surfaces that face up (unit
/// normal z > 0.8, world frame): each triangle's material `Kd` times the mean colour of its
/// diffuse texture. [`DEFAULT_GROUND_ALBEDO`] when there are none.
pub fn ground_albedo(scene: &Scene) -> [f32; 3] {
    let mesh = &scene.mesh;
    // The mean colour of each texture, linear (sampled on a grid of at most 64×64 texels).
    let texture_mean: Vec<[f32; 3]> = scene
        .textures
        .iter()
        .map(|t| {
            let (w, h) = (t.width as usize, t.height as usize);
            if w == 0 || h == 0 || t.rgba.len() < w * h * 4 {
                return [1.0; 3];
            }
            let (sx, sy) = ((w / 64).max(1), (h / 64).max(1));
            let mut sum = [0.0f64; 3];
            let mut n = 0.0f64;
            for y in (0..h).step_by(sy) {
                for x in (0..w).step_by(sx) {
                    let p = &t.rgba[(y * w + x) * 4..(y * w + x) * 4 + 3];
                    for c in 0..3 {
                        sum[c] += srgb_to_linear(p[c]) as f64;
                    }
                    n += 1.0;
                }
            }
            sum.map(|s| (s / n.max(1.0)) as f32)
        })
        .collect();
    let mut sum = [0.0f64; 3];
    let mut area_sum = 0.0f64;
    for g in &mesh.groups {
        let Some(m) = scene.materials.get(g.material) else { continue };
        if m.traits.fully_transparent {
            continue;
        }
        let tex = m.map_kd.and_then(|t| texture_mean.get(t)).copied().unwrap_or([1.0; 3]);
        let colour = [0, 1, 2].map(|c| (m.kd[c] * tex[c]) as f64);
        let mut area = 0.0f64;
        for t in mesh.indices[g.index_range()].chunks_exact(3) {
            let p = |i: u32| mesh.vertices.get(i as usize).map(|v| v.position);
            let (Some(a), Some(b), Some(c)) = (p(t[0]), p(t[1]), p(t[2])) else { continue };
            let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
            let n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
            let len = ((n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) as f64).sqrt();
            if len > 0.0 && n[2] as f64 / len > 0.8 {
                area += 0.5 * len;
            }
        }
        for c in 0..3 {
            sum[c] += colour[c] * area;
        }
        area_sum += area;
    }
    if area_sum <= 0.0 {
        return DEFAULT_GROUND_ALBEDO;
    }
    sum.map(|s| (s / area_sum) as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_ends_and_middle() {
        assert_eq!(srgb_to_linear(0), 0.0);
        assert!((srgb_to_linear(255) - 1.0).abs() < 1e-6);
        // sRGB 188 is linear 0.5 (to 0.3 %).
        assert!((srgb_to_linear(188) - 0.5029).abs() < 1e-3);
    }
}
