#!/usr/bin/env python3
"""Fit corrections of the truncated VSOP87B outer planets to JPL DE406 over
DE406's whole span (JD 625360.5 .. 2816848.5 TDB, -3000 Feb 23 .. +3000 May 6)
and write crates/astro/data/vsop87b_de406_correction.bin.

Why: VSOP87 itself (complete or truncated) is up to 170" (Jupiter), 370"
(Saturn), 96" (Uranus) and 136" (Neptune) from DE406 in geocentric direction
before -1000 (README "Measured errors").  What it misses is (a) slow
(secular, great-inequality) errors of the mean longitude and (b) errors of the
orbital elements (eccentricity, perihelion, inclination, node) that show as
terms with the planet's own period, all slowly changing in time.

Model, per planet and per heliocentric coordinate X in (L rad, B rad, R au),
in the VSOP87B frame (mean dynamical ecliptic and equinox J2000):

    dX(t) = S_0(t) + sum_{k=1..K} [ C_k(t) cos(k L) + S_k(t) sin(k L) ]

with L the planet's own (truncated VSOP87B) heliocentric longitude at t and
S_0, C_k, S_k uniform cubic B-splines in t over the fit span (knot spacing per
harmonic in SPECS: the slow part needs ~10 years for Jupiter's 15- and 31-year
residual terms, the harmonics of the orbital period much less).  The
corrected coordinates are X + dX.  Fitted by linear least squares to
dX = X_DE406 - X_VSOP87 at every FIT_STEP days over the span (DE406 positions
of the planet-system barycentre minus the Sun, km / DE406's AU, rotated from the
ICRS by ERFA eraLtecm(2000.0) as in evaluate.py).

Outside the span the correction is the constant (dL, dB, dR) it has at the span's
end (stored in the file; the value along the planet's path, which the fit
determines) times a smootherstep weight that goes from 1 at the end to 0
FADE_DAYS (100 years) beyond it; from there on the coordinates are VSOP87
alone.  (The splines are not evaluated outside the span with other values of
L: at the span's ends the fit sees L over only part of an orbit, so the
harmonic and slow parts of the edge coefficients are nearly collinear and
cancel along the path only; at t clamped to the end and another L they give
nonsense, up to 0.09 au for Saturn.)

It then measures, at random instants that are not the fit grid (numpy
default_rng(SEED)), the geometric geocentric direction error (planet minus
the Earth, both VSOP87B, the planet with and without correction) against DE406
(-3000..+3000) and DE421 (1900-2050), and writes golden values of the
correction for the Rust tests
(crates/astro/tests/data/series/vsop87b_de406_correction_check.csv).

    /tmp/astrovenv/bin/python tools/ephemeris-data/fit_de406.py     # ~4 min, ~1 GB

Binary layout (little-endian, no padding), magic "S3DVCOR1":
    f64 jd_start, f64 jd_end, f64 fade_days           (TDB Julian dates, days)
    u32 n_planets
    per planet:
        u32 planet                  index in vsop87b.bin order (0 Mercury .. 7 Neptune)
        6 x f64                     (dL, dB, dR) at jd_start, then at jd_end, with L the
                                    truncated VSOP87B longitude at that instant (rad, au)
        for coord in L, B, R:
            u32 n_groups
            per group:
                u32 k               harmonic (0: the slow part, else cos kL and sin kL)
                u32 m               spline intervals over [jd_start, jd_end]
                (m + 3) x f32       coefficients (k = 0), or
                2 (m + 3) x f32     cos coefficients then sin coefficients (k > 0)
    coefficients in rad (L, B) and au (R).
B-spline evaluation: h = (jd_end - jd_start) / m, s = (t - jd_start) / h,
j = min(floor(s), m - 1), u = s - j, value = sum_{i=0..3} c[j + i] b_i(u) with
b_0 = (1-u)^3/6, b_1 = (3u^3 - 6u^2 + 4)/6, b_2 = (-3u^3 + 3u^2 + 3u + 1)/6,
b_3 = u^3/6.
"""

import hashlib
import math
import os
import struct
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import series as S  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
VSOP_BIN = os.path.join(REPO, "crates", "astro", "data", "vsop87b.bin")
OUT_BIN = os.path.join(REPO, "crates", "astro", "data", "vsop87b_de406_correction.bin")
OUT_CHECK = os.path.join(REPO, "crates", "astro", "tests", "data", "series",
                         "vsop87b_de406_correction_check.csv")

MAGIC = b"S3DVCOR1"
JD_START, JD_END = 625360.5, 2816848.5      # DE406's span (de406 1997.1)
FADE_DAYS = 36525.0                         # 100 Julian years
FIT_STEP = 4.0                              # days between fit samples
SEED = 20260509                             # the random test instants
N_TEST = 200_000                            # random test instants, DE406 era
N_TEST_421 = 20_000                         # random test instants, 1900-2050
YEAR = 365.25
RIDGE = 1e-6        # Tikhonov term, relative to the mean diagonal of the normal matrix (see fit())

# (harmonic k, knot spacing in years), the same for L, B and R.
SPECS = {
    "jupiter": [(0, 10), (1, 20), (2, 50), (3, 100)],
    "saturn": [(0, 12), (1, 30), (2, 60), (3, 100), (4, 200)],
    "uranus": [(0, 50), (1, 200), (2, 400)],
    "neptune": [(0, 50), (1, 200), (2, 400)],
}
# closest approach to the Earth (au), for the conservative helio -> geo bound
DMIN = {"jupiter": 3.95, "saturn": 8.0, "uranus": 17.3, "neptune": 28.8}
ASEC_PER_RAD = 648000.0 / math.pi


def intervals(years):
    return max(1, int(round((JD_END - JD_START) / (years * YEAR))))


def bspline(t, m):
    """Uniform cubic B-spline basis on [JD_START, JD_END] with m intervals,
    t already clamped to the span: (indices (n, 4), weights (n, 4))."""
    h = (JD_END - JD_START) / m
    s = (t - JD_START) / h
    j = np.minimum(np.floor(s).astype(np.int64), m - 1)
    u = s - j
    w = np.stack([(1 - u) ** 3 / 6, (3 * u ** 3 - 6 * u ** 2 + 4) / 6,
                  (-3 * u ** 3 + 3 * u ** 2 + 3 * u + 1) / 6, u ** 3 / 6], axis=1)
    return j[:, None] + np.arange(4)[None, :], w


def design(t, L, groups):
    """Sparse design rows: (column indices (n, q), values (n, q), n_columns).
    groups: [(k, m)]; the columns of a group are (m + 3) for k = 0, else
    (m + 3) cos kL then (m + 3) sin kL."""
    tc = np.clip(t, JD_START, JD_END)
    cols, vals, off = [], [], 0
    for k, m in groups:
        idx, w = bspline(tc, m)
        if k == 0:
            cols.append(idx + off)
            vals.append(w)
            off += m + 3
        else:
            cols += [idx + off, idx + off + m + 3]
            vals += [w * np.cos(k * L)[:, None], w * np.sin(k * L)[:, None]]
            off += 2 * (m + 3)
    return np.hstack(cols), np.hstack(vals), off


def fade(t):
    """1 inside the span, smootherstep to 0 over FADE_DAYS outside it."""
    d = np.maximum(JD_START - t, 0.0) + np.maximum(t - JD_END, 0.0)
    x = np.clip(1.0 - d / FADE_DAYS, 0.0, 1.0)
    return x * x * x * (x * (6.0 * x - 15.0) + 10.0)


def fit(t, L, y, groups, chunk=40_000, ridge=None):
    """Least squares through the normal equations, assembled from the sparse rows, with a
    Tikhonov term RIDGE x the mean diagonal: near the span's ends the fit sees L over part
    of an orbit only, and without it the edge coefficients of the slow and harmonic parts
    grow into large values that cancel along the path (Saturn's R: 0.43 au); with 1e-6 they
    stay within ~10x the signal while the errors change by <= 0.2"."""
    _, _, n = design(t[:1], L[:1], groups)
    N = np.zeros(n * n)
    rhs = np.zeros(n)
    for k in range(0, len(t), chunk):
        I, V, _ = design(t[k:k + chunk], L[k:k + chunk], groups)
        N += np.bincount((I[:, :, None] * n + I[:, None, :]).ravel(),
                         (V[:, :, None] * V[:, None, :]).ravel(), minlength=n * n)
        rhs += np.bincount(I.ravel(), (V * y[k:k + chunk, None]).ravel(), minlength=n)
    N = N.reshape(n, n)
    N += np.eye(n) * (RIDGE if ridge is None else ridge) * np.trace(N) / n
    return np.linalg.solve(N, rhs)


def splines(planet_groups, t, L):
    """(dL, dB, dR) from the stored (f32) coefficients at t in the span, float64 arithmetic."""
    out = []
    for groups in planet_groups:                       # L, B, R
        km = [(k, m) for k, m, _ in groups]
        I, V, _ = design(t, L, km)
        c = np.concatenate([g[2] for g in groups]).astype(np.float64)
        out.append((V * c[I]).sum(axis=1))
    return np.array(out)


def end_values(V, body, planet_groups):
    """The correction at JD_START and JD_END along the planet's path: (2, 3)."""
    t = np.array([JD_START, JD_END])
    L, _B, _R = S.vsop_lbr(V[body], t)
    return splines(planet_groups, t, L).T


def correction(planet, t, L):
    """planet = (groups per coordinate, end values (2, 3)): the correction at any t."""
    groups, ends = planet
    t = np.asarray(t, dtype=float)
    out = splines(groups, np.clip(t, JD_START, JD_END), L)
    before, after = t < JD_START, t > JD_END
    out[:, before] = ends[0][:, None]
    out[:, after] = ends[1][:, None]
    return out * fade(t)


def write_bin(fits, V):
    b = bytearray(MAGIC)
    b += struct.pack("<3d", JD_START, JD_END, FADE_DAYS)
    b += struct.pack("<I", len(fits))
    for body, coords in fits.items():
        b += struct.pack("<I", S.BODIES.index(body))
        b += struct.pack("<6d", *end_values(V, body, coords).ravel())
        for groups in coords:
            b += struct.pack("<I", len(groups))
            for k, m, c in groups:
                assert len(c) == (m + 3) * (1 if k == 0 else 2)
                b += struct.pack("<II", k, m)
                b += np.asarray(c, dtype="<f4").tobytes()
    with open(OUT_BIN, "wb") as f:
        f.write(bytes(b))
    return bytes(b)


def read_bin(path):
    data = open(path, "rb").read()
    assert data[:8] == MAGIC
    off = 8
    j0, j1, fd = struct.unpack_from("<3d", data, off)
    off += 24
    assert (j0, j1, fd) == (JD_START, JD_END, FADE_DAYS)
    (n,) = struct.unpack_from("<I", data, off)
    off += 4
    out = {}
    for _ in range(n):
        (p,) = struct.unpack_from("<I", data, off)
        off += 4
        ends = np.array(struct.unpack_from("<6d", data, off)).reshape(2, 3)
        off += 48
        coords = []
        for _c in range(3):
            (ng,) = struct.unpack_from("<I", data, off)
            off += 4
            groups = []
            for _g in range(ng):
                k, m = struct.unpack_from("<II", data, off)
                off += 8
                cnt = (m + 3) * (1 if k == 0 else 2)
                groups.append((k, m, np.frombuffer(data, "<f4", cnt, off).copy()))
                off += 4 * cnt
            coords.append(groups)
        out[S.BODIES[p]] = (coords, ends)
    assert off == len(data)
    return out


def jpl_helio(eph, M, body, jd):
    return M @ ((eph.planet(body, jd) - eph.sun(jd)) / eph.au)


def in_chunks(f, jd, n=50_000):
    return np.concatenate([f(jd[k:k + n]) for k in range(0, len(jd), n)], axis=-1)


def lbr_residual(V, eph, M, body, jd):
    def one(j):
        L, B, R = S.vsop_lbr(V[body], j)
        Lj, Bj, Rj = S.xyz_to_sph(jpl_helio(eph, M, body, j))
        return np.array([S.wrap_pi(Lj - L), Bj - B, Rj - R, L])
    return in_chunks(one, jd)


def geo_errors(V, eph, M, body, jd, corr):
    """Geometric geocentric direction error (arcsec) of VSOP87 planet - VSOP87 Earth
    against JPL planet - JPL Earth, without and with the correction."""
    def one(j):
        L, B, R = S.vsop_lbr(V[body], j)
        e = S.sph_to_xyz(*S.vsop_lbr(V["earth"], j))
        ref = jpl_helio(eph, M, body, j) - jpl_helio(eph, M, "earth", j)
        d = correction(corr[body], j, L)
        raw = S.angle_between(S.sph_to_xyz(L, B, R) - e, ref)
        fixed = S.angle_between(S.sph_to_xyz(L + d[0], B + d[1], R + d[2]) - e, ref)
        return np.array([raw, fixed]) * ASEC_PER_RAD
    return in_chunks(one, jd)


def year_of(jd):
    return 2000.0 + (jd - S.J2000) / YEAR


def main():
    t_start = time.time()
    V = S.read_vsop_bin(VSOP_BIN)
    print("vsop87b.bin sha256", hashlib.sha256(open(VSOP_BIN, "rb").read()).hexdigest())
    d406 = S.DE406()
    d421 = S.DE421()
    M = S.icrs_to_ecl2000()
    grid = np.arange(JD_START, JD_END + 1e-9, FIT_STEP)
    fits = {}
    print("fit: %d instants every %g days, JD %.1f .. %.1f" % (len(grid), FIT_STEP, JD_START, JD_END))
    for body, spec in SPECS.items():
        r = lbr_residual(V, d406, M, body, grid)
        groups = [(k, intervals(y)) for k, y in spec]
        coords = []
        for c in range(3):
            coef = fit(grid, r[3], r[c], groups)
            out, off = [], 0
            for k, m in groups:
                n = (m + 3) * (1 if k == 0 else 2)
                out.append((k, m, coef[off:off + n].astype(np.float32)))
                off += n
            coords.append(out)
        fits[body] = coords
        ncoef = sum(len(g[2]) for cg in coords for g in cg)
        big = ", ".join("%.2g" % max(abs(g[2]).max() for g in cg) for cg in coords)
        print("  %-8s groups %s: %d coefficients, largest |c| (L rad, B rad, R au) %s (%.0f s)"
              % (body, groups, ncoef, big, time.time() - t_start), flush=True)
    data = write_bin(fits, V)
    print("wrote %s: %d bytes, sha256 %s" % (os.path.relpath(OUT_BIN, REPO), len(data),
                                             hashlib.sha256(data).hexdigest()))
    corr = read_bin(OUT_BIN)

    # --- independent test instants (not the fit grid) ---
    rng = np.random.default_rng(SEED)
    t406 = np.sort(rng.uniform(JD_START, JD_END, N_TEST))
    t421 = np.sort(rng.uniform(2415020.5, 2469807.5, N_TEST_421))
    edge = 30 * YEAR    # the first and last 30 years, where the splines are least constrained
    tedge = np.sort(np.concatenate([rng.uniform(JD_START, JD_START + edge, N_TEST_421 // 2),
                                    rng.uniform(JD_END - edge, JD_END, N_TEST_421 // 2)]))
    print()
    print("Geometric geocentric direction error, arcsec, max over %d random instants "
          "(DE406, -3000..+3000) and %d (DE421, 1900-2050), seed %d:" % (N_TEST, N_TEST_421, SEED))
    print()
    print("| body | DE406 VSOP87 | DE406 corrected | first and last 30 years | DE421 VSOP87 | DE421 corrected |")
    print("|---|---|---|---|---|---|")
    bins = {}
    for body in SPECS:
        g406 = geo_errors(V, d406, M, body, t406, corr)
        g421 = geo_errors(V, d421, M, body, t421, corr)
        gedge = geo_errors(V, d406, M, body, tedge, corr)
        print("| %s | %.2f | **%.2f** | %.2f → %.2f | %.2f | **%.2f** |" % (
            body, g406[0].max(), g406[1].max(), gedge[0].max(), gedge[1].max(), g421[0].max(), g421[1].max()),
            flush=True)
        y = year_of(t406)
        bins[body] = [(g406[0][(y >= a) & (y < a + 1000)].max(), g406[1][(y >= a) & (y < a + 1000)].max())
                      for a in range(-3000, 3000, 1000)]
    print()
    print("Per 1000-year bin, VSOP87 -> corrected, arcsec:")
    print()
    print("| body | " + " | ".join("%d…%d" % (a, a + 1000) for a in range(-3000, 3000, 1000)) + " |")
    print("|---|" + "---|" * 6)
    for body in SPECS:
        print("| %s | " % body + " | ".join("%.1f → %.2f" % b for b in bins[body]) + " |")

    # --- golden values for the Rust reader/evaluator ---
    g = (math.sqrt(5.0) - 1.0) / 2.0
    jds = [JD_START - FADE_DAYS - 500.0, JD_START - 0.6 * FADE_DAYS, JD_START - 10.0, JD_START,
           S.J2000, JD_END, JD_END + 0.3 * FADE_DAYS, JD_END + FADE_DAYS + 1.0]
    jds += [JD_START + (JD_END - JD_START) * ((0.5 + i * g) % 1.0) for i in range(32)]
    jds = np.array(sorted(float("%.6f" % j) for j in jds))
    with open(OUT_CHECK, "w") as f:
        f.write("# Golden values of the DE406 corrections of VSOP87B (tools/ephemeris-data/fit_de406.py),\n")
        f.write("# evaluated in float64 from the f32 coefficients of vsop87b_de406_correction.bin (sha256 %s).\n"
                % hashlib.sha256(data).hexdigest())
        f.write("# L_rad = the truncated VSOP87B longitude at jd_tdb that the harmonics use; dL_rad, dB_rad, dR_au\n")
        f.write("# = the correction (fade weight included).\n")
        f.write("body,jd_tdb,L_rad,dL_rad,dB_rad,dR_au\n")
        for body in SPECS:
            L, _B, _R = S.vsop_lbr(V[body], jds)
            d = correction(corr[body], jds, L)
            for i, j in enumerate(jds):
                f.write("%s,%.6f,%r,%r,%r,%r\n" % (body, j, float(L[i]), float(d[0][i]), float(d[1][i]),
                                                  float(d[2][i])))
    print()
    print("wrote %s" % os.path.relpath(OUT_CHECK, REPO))
    print("done in %.0f s" % (time.time() - t_start))


if __name__ == "__main__":
    main()
