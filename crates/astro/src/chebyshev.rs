//! Chebyshev interpolation of smooth series over fixed time segments, cached per thread, so
//! that millions of evaluations at nearby instants cost a few multiplications each.
//!
//! A function f on a segment [a, b] is sampled at the N Chebyshev nodes and expanded as
//! Σ cₖ Tₖ(x), x = (2t − a − b)/(b − a) (Press et al., *Numerical Recipes* 3rd ed. §5.8);
//! its derivative comes from the same coefficients.

/// Chebyshev coefficients of a 3-vector function on one segment.
#[derive(Debug, Clone)]
pub struct Segment<const N: usize> {
    a: f64,
    b: f64,
    c: [[f64; N]; 3],
}

impl<const N: usize> Segment<N> {
    /// Fits `f` on [a, b] at N nodes.
    pub fn fit(a: f64, b: f64, f: impl Fn(f64) -> [f64; 3]) -> Segment<N> {
        let bma = 0.5 * (b - a);
        let bpa = 0.5 * (b + a);
        let mut vals = [[0.0; 3]; N];
        for (k, v) in vals.iter_mut().enumerate() {
            let y = (std::f64::consts::PI * (k as f64 + 0.5) / N as f64).cos();
            *v = f(y * bma + bpa);
        }
        let mut c = [[0.0; N]; 3];
        for (axis, row) in c.iter_mut().enumerate() {
            for (j, cj) in row.iter_mut().enumerate() {
                let mut s = 0.0;
                for (k, v) in vals.iter().enumerate() {
                    s += v[axis] * (std::f64::consts::PI * j as f64 * (k as f64 + 0.5) / N as f64).cos();
                }
                *cj = 2.0 * s / N as f64;
            }
        }
        Segment { a, b, c }
    }

    /// Value at `t` in [a, b] (Clenshaw's recurrence), without the derivative.
    #[inline]
    pub fn value(&self, t: f64) -> [f64; 3] {
        let x = (2.0 * t - self.a - self.b) / (self.b - self.a);
        let x2 = 2.0 * x;
        let mut out = [0.0; 3];
        for (axis, c) in self.c.iter().enumerate() {
            // b_k = c_k + 2x b_{k+1} − b_{k+2}; f = b_0 − x b_1 − c_0/2 (NR §5.8 with c_0/2).
            let (mut b1, mut b2) = (0.0, 0.0);
            for &ck in c[1..].iter().rev() {
                let b0 = ck + x2 * b1 - b2;
                b2 = b1;
                b1 = b0;
            }
            out[axis] = 0.5 * c[0] + x * b1 - b2;
        }
        out
    }

    /// Value and time derivative (per unit of t) at `t` in [a, b] (Clenshaw's recurrence).
    #[inline]
    pub fn eval(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        let x = (2.0 * t - self.a - self.b) / (self.b - self.a);
        let mut v = [0.0; 3];
        let mut d = [0.0; 3];
        // T_k and U_{k-1} (for the derivative T_k' = k U_{k-1}) by recurrence.
        let (mut t0, mut t1) = (1.0, x);
        let (mut u0, mut u1) = (0.0, 1.0); // U_{-1} = 0, U_0 = 1
        for axis in 0..3 {
            v[axis] = 0.5 * self.c[axis][0] + self.c[axis][1] * x;
            d[axis] = self.c[axis][1];
        }
        for k in 2..N {
            let t2 = 2.0 * x * t1 - t0;
            let u2 = 2.0 * x * u1 - u0;
            for axis in 0..3 {
                v[axis] += self.c[axis][k] * t2;
                d[axis] += self.c[axis][k] * k as f64 * u2;
            }
            t0 = t1;
            t1 = t2;
            u0 = u1;
            u1 = u2;
        }
        let scale = 2.0 / (self.b - self.a);
        (v, d.map(|x| x * scale))
    }
}
