//! Where the cascades of a cascaded shadow map begin and end: the practical split scheme of
//! Zhang et al. (2006, "Parallel-split shadow maps for large-scale virtual environments"),
//! the thesis' equation 3.5, over the part of the view depth range that the scene occupies.

use glam::DVec3;

/// The view distances (metres along the camera's axis) that bound `n` splits between `near`
/// and `far`: `n + 1` values, the first `near`, the last `far`.
///
/// C_i = λ · near · (far/near)^(i/n) + (1 − λ) · (near + (far − near) · i/n) (thesis eq. 3.5),
/// `lambda` = λ in [0, 1] (1 = logarithmic, 0 = uniform; the scene's shadowSplitWeight).
pub fn practical_splits(near: f64, far: f64, n: usize, lambda: f64) -> Vec<f64> {
    let n = n.max(1);
    let near = near.max(1e-4);
    let far = far.max(near * 1.0001);
    let lambda = lambda.clamp(0.0, 1.0);
    (0..=n)
        .map(|i| {
            let f = i as f64 / n as f64;
            let log = near * (far / near).powf(f);
            let uni = near + (far - near) * f;
            lambda * log + (1.0 - lambda) * uni
        })
        .collect()
}

/// The range of view distances (metres along `dir`, a unit vector, from `eye`) that the box
/// `[min, max]` (world frame) covers, limited to `[near, far]`: splitting only this range
/// spends no shadow-map resolution on empty space (as Stellarium's Scenery3d does with the
/// scene's bounding box). `None` when the box lies wholly outside `[near, far]`.
pub fn depth_range_of_box(eye: DVec3, dir: DVec3, min: DVec3, max: DVec3, near: f64, far: f64) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for i in 0..8 {
        let p = DVec3::new(
            if i & 1 == 0 { min.x } else { max.x },
            if i & 2 == 0 { min.y } else { max.y },
            if i & 4 == 0 { min.z } else { max.z },
        );
        let d = (p - eye).dot(dir);
        lo = lo.min(d);
        hi = hi.max(d);
    }
    let (lo, hi) = (lo.max(near), hi.min(far));
    (lo.is_finite() && hi.is_finite() && hi > lo).then_some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn practical_scheme_matches_equation_3_5() {
        // λ = 1: logarithmic, the ratio between consecutive splits is constant.
        let s = practical_splits(1.0, 10_000.0, 4, 1.0);
        for (a, b) in s.iter().zip([1.0, 10.0, 100.0, 1000.0, 10_000.0]) {
            assert!((a - b).abs() < 1e-9 * b, "{s:?}");
        }
        // λ = 0: uniform.
        let s = practical_splits(0.0001, 100.0, 4, 0.0);
        assert!((s[2] - 50.00005).abs() < 1e-6, "{s:?}");
        // λ = 0.5: the mean of the two, worked by hand for near 1, far 100, 2 splits:
        // C1 = 0.5·10 + 0.5·50.5 = 30.25.
        let s = practical_splits(1.0, 100.0, 2, 0.5);
        assert!((s[1] - 30.25).abs() < 1e-9, "{s:?}");
    }

    #[test]
    fn box_limits_the_depth_range() {
        let (lo, hi) = depth_range_of_box(
            DVec3::ZERO,
            DVec3::X,
            DVec3::new(-10.0, -5.0, 0.0),
            DVec3::new(40.0, 5.0, 3.0),
            0.3,
            10_000.0,
        )
        .unwrap_or_default();
        assert_eq!((lo, hi), (0.3, 40.0));
        assert!(depth_range_of_box(DVec3::ZERO, DVec3::X, DVec3::splat(-9.0), DVec3::splat(-1.0), 0.3, 100.0).is_none());
    }
}
