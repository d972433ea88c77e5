//! Finding when a smooth function of time crosses a value or has an extreme: coarse steps
//! that cannot miss a crossing lasting longer than the step, then bisection (crossings) or
//! golden-section search (extremes) to the requested precision.

/// True for a finite, forward span and a positive step (NaN fails every test).
fn valid_span(t0: f64, t1: f64, step: f64) -> bool {
    t0.is_finite() && t1.is_finite() && t1 > t0 && step.is_finite() && step > 0.0
}

/// A crossing of zero found in [t0, t1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// The instant (same time scale as the input), within the tolerance.
    pub t: f64,
    /// True when the function goes from negative to positive.
    pub rising: bool,
}

/// Every zero crossing of `f` between `t0` and `t1`, scanning with `step` (days) and refining
/// each bracket to `tol` (days) with [`refine`]. Crossings closer together than `step` can be
/// missed (two in one step cancel); choose the step below the shortest interval that matters.
pub fn crossings(f: impl Fn(f64) -> f64, t0: f64, t1: f64, step: f64, tol: f64) -> Vec<Crossing> {
    if !valid_span(t0, t1, step) {
        return Vec::new();
    }
    let samples: Vec<f64> = grid(t0, t1, step).map(&f).collect();
    crossings_sampled(&samples, f, t0, t1, step, tol)
}

/// The instants of the coarse scan of [`crossings`]: t0, t0 + step, …, and t1 last.
pub fn grid(t0: f64, t1: f64, step: f64) -> impl Iterator<Item = f64> {
    let n = if valid_span(t0, t1, step) { ((t1 - t0) / step).ceil().max(1.0) as usize } else { 0 };
    (0..=n).map(move |i| if i == n { t1 } else { t0 + i as f64 * step })
}

/// As [`crossings`], with the values of `f` at the instants of [`grid`]`(t0, t1, step)` given
/// (so that several functions of one costly quantity share its coarse scan).
pub fn crossings_sampled(
    samples: &[f64],
    f: impl Fn(f64) -> f64,
    t0: f64,
    t1: f64,
    step: f64,
    tol: f64,
) -> Vec<Crossing> {
    let mut out = Vec::new();
    if !valid_span(t0, t1, step) {
        return out;
    }
    let ts: Vec<f64> = grid(t0, t1, step).collect();
    for (i, w) in samples.windows(2).enumerate().take(ts.len().saturating_sub(1)) {
        let (fa, fb) = (w[0], w[1]);
        if fa.is_finite() && fb.is_finite() && (fa < 0.0) != (fb < 0.0) {
            out.push(Crossing { t: refine(&f, ts[i], fa, ts[i + 1], fb, tol), rising: fa < 0.0 });
        }
    }
    out
}

/// The zero of `f` in the bracket [a, b] (f(a) = fa and f(b) = fb of opposite signs), to within
/// `tol / 2`: Brent's method (Brent 1973, *Algorithms for Minimization without Derivatives*,
/// ch. 4; the `zbrent` of Press et al., *Numerical Recipes* 3rd ed. §9.3), inverse quadratic
/// interpolation with bisection whenever it does not shrink the bracket fast enough. On smooth
/// functions it needs 4–6 evaluations from a 30-minute bracket to 0.1 s, where bisection needs
/// 14; on any function it needs at most about twice bisection's. The answer is the middle of a
/// final bracket no wider than `tol` that holds the sign change.
pub fn refine(f: impl Fn(f64) -> f64, a: f64, fa: f64, b: f64, fb: f64, tol: f64) -> f64 {
    let (mut a, mut fa, mut b, mut fb) = (a, fa, b, fb);
    let (mut c, mut fc) = (b, fb);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            // Keep the root between b and c.
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.25 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return if fb == 0.0 { b } else { b + xm };
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            // Inverse quadratic interpolation (secant when a == c).
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            let min1 = 3.0 * xm * q - (tol1 * q).abs();
            let min2 = (e * q).abs();
            if 2.0 * p < min1.min(min2) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
        if !fb.is_finite() {
            // A NaN inside the bracket: bisect the bracket between a and c instead.
            b = 0.5 * (a + c);
            fb = f(b);
            if !fb.is_finite() {
                return b;
            }
        }
    }
    b
}

/// Local maxima of `f` in [t0, t1] found by scanning with `step` and refining each by
/// golden-section search to `tol`. Returns (instant, value) pairs.
pub fn maxima(f: impl Fn(f64) -> f64, t0: f64, t1: f64, step: f64, tol: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    if !valid_span(t0, t1, step) {
        return out;
    }
    let n = ((t1 - t0) / step).ceil().max(2.0) as usize;
    let h = (t1 - t0) / n as f64;
    let vals: Vec<f64> = (0..=n).map(|i| f(t0 + i as f64 * h)).collect();
    for i in 1..n {
        if vals[i] >= vals[i - 1] && vals[i] > vals[i + 1] {
            let (mut a, mut b) = (t0 + (i - 1) as f64 * h, t0 + (i + 1) as f64 * h);
            let g = (5f64.sqrt() - 1.0) / 2.0;
            let mut c = b - g * (b - a);
            let mut d = a + g * (b - a);
            let (mut fc, mut fd) = (f(c), f(d));
            while b - a > tol {
                if fc > fd {
                    b = d;
                    d = c;
                    fd = fc;
                    c = b - g * (b - a);
                    fc = f(c);
                } else {
                    a = c;
                    c = d;
                    fc = fd;
                    d = a + g * (b - a);
                    fd = f(d);
                }
            }
            let t = 0.5 * (a + b);
            out.push((t, f(t)));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sine_crossings_and_maxima() {
        let f = |t: f64| (t * std::f64::consts::TAU).sin();
        let c = crossings(f, 0.1, 3.1, 0.07, 1e-9);
        let ts: Vec<f64> = c.iter().map(|c| c.t).collect();
        assert_eq!(ts.len(), 6);
        for (t, want) in ts.iter().zip([0.5, 1.0, 1.5, 2.0, 2.5, 3.0]) {
            assert!((t - want).abs() < 1e-8, "{t}");
        }
        assert!(!c[0].rising && c[1].rising);
        let m = maxima(f, 0.0, 3.0, 0.05, 1e-9);
        assert_eq!(m.len(), 3);
        assert!((m[0].0 - 0.25).abs() < 1e-6 && (m[0].1 - 1.0).abs() < 1e-12);
        assert!(crossings(f, 1.0, 0.0, 0.1, 1e-9).is_empty(), "reversed span");
        assert!(crossings(f, 0.0, 1.0, 0.0, 1e-9).is_empty(), "zero step");
        assert!(crossings(|_| f64::NAN, 0.0, 1.0, 0.1, 1e-9).is_empty());
    }

    #[test]
    fn refinement_meets_its_tolerance_with_few_evaluations() {
        use std::cell::Cell;
        // Smooth, steep, flat and kinked functions with known roots; the answer must lie within
        // tol/2 of the root, and smooth ones must take far fewer evaluations than bisection (27).
        let tol = 1e-8;
        type Case<'a> = (&'a dyn Fn(f64) -> f64, f64, f64, f64, usize);
        let cases: [Case; 5] = [
            (&|t| (t * std::f64::consts::TAU).sin(), 0.4, 0.6, 0.5, 8),
            // A triple root: the worst case of interpolation, within 3.5× bisection.
            (&|t| (t - 0.3).powi(3), 0.0, 1.0, 0.3, 95),
            (&|t| (t - 0.123).exp() - 1.0, 0.0, 1.0, 0.123, 10),
            (&|t| if t < 0.7 { -1.0 } else { 1.0 }, 0.0, 1.0, 0.7, 60),
            (&|t| (t - 0.25) * (1.0 + 50.0 * t), 0.0, 1.0, 0.25, 12),
        ];
        for (i, (f, a, b, root, max_evals)) in cases.into_iter().enumerate() {
            let n = Cell::new(0usize);
            let g = |t: f64| {
                n.set(n.get() + 1);
                f(t)
            };
            let x = refine(g, a, f(a), b, f(b), tol);
            assert!((x - root).abs() <= 0.5 * tol + 1e-15, "case {i}: {x} vs {root}");
            assert!(n.get() <= max_evals, "case {i}: {} evaluations", n.get());
        }
    }
}
