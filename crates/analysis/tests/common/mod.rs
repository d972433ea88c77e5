//! Geometry builders and references shared by the tests.
#![allow(dead_code)]

use analysis::Geometry;

/// Triangle soup being built (world frame, metres, counter-clockwise front faces).
#[derive(Default)]
pub struct Soup {
    pub p: Vec<[f32; 3]>,
    pub i: Vec<u32>,
}

impl Soup {
    /// A quad a-b-c-d (counter-clockwise seen from its front).
    pub fn quad(&mut self, a: [f32; 3], b: [f32; 3], c: [f32; 3], d: [f32; 3]) {
        let k = self.p.len() as u32;
        self.p.extend([a, b, c, d]);
        self.i.extend([k, k + 1, k + 2, k, k + 2, k + 3]);
    }

    /// A horizontal square of half-size `h` at height `z`, facing up.
    pub fn plane(&mut self, h: f32, z: f32) {
        self.quad([-h, -h, z], [h, -h, z], [h, h, z], [-h, h, z]);
    }

    /// An axis-aligned closed box with outward faces.
    pub fn cube(&mut self, lo: [f32; 3], hi: [f32; 3]) {
        let [x0, y0, z0] = lo;
        let [x1, y1, z1] = hi;
        self.quad([x0, y0, z0], [x0, y1, z0], [x1, y1, z0], [x1, y0, z0]); // bottom, -z
        self.quad([x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]); // top, +z
        self.quad([x0, y0, z0], [x1, y0, z0], [x1, y0, z1], [x0, y0, z1]); // -y
        self.quad([x1, y1, z0], [x0, y1, z0], [x0, y1, z1], [x1, y1, z1]); // +y
        self.quad([x0, y1, z0], [x0, y0, z0], [x0, y0, z1], [x0, y1, z1]); // -x
        self.quad([x1, y0, z0], [x1, y1, z0], [x1, y1, z1], [x1, y0, z1]); // +x
    }

    /// A ring wall of radius `r` from z = 0 to `h`, `n` panels, faces toward the centre.
    pub fn ring(&mut self, r: f32, h: f32, n: u32) {
        for k in 0..n {
            let a = k as f32 / n as f32 * std::f32::consts::TAU;
            let b = (k + 1) as f32 / n as f32 * std::f32::consts::TAU;
            let (pa, pb) = ([r * a.cos(), r * a.sin()], [r * b.cos(), r * b.sin()]);
            self.quad([pb[0], pb[1], 0.0], [pa[0], pa[1], 0.0], [pa[0], pa[1], h], [pb[0], pb[1], h]);
        }
    }

    pub fn build(self) -> Geometry {
        Geometry::from_triangles(self.p, self.i)
    }
}

/// Julian date UT of a calendar date and hour (standard calendar).
pub fn jd(year: i64, month: u32, day: u32, hour: f64) -> f64 {
    astro::calendar::Calendar::Standard
        .jd(astro::calendar::Date { year, month, day }, hour * 3600.0)
        .unwrap_or_else(|e| panic!("{e}"))
}
