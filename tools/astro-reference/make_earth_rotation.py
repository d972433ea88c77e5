#!/usr/bin/env python3
"""Write the Earth-rotation reference data sets for the scenery3d astronomy crate's tests.

Outputs (default directory: crates/astro/tests/data/ of this repository):

  gast_erfa.csv              ERFA IAU 2006/2000A Earth rotation: gst06a, gmst06, era00,
                             s06a, eo06a at 40 instants in -2500 .. 3000
  cio_locator_longterm.csv   the CIO locator s from its defining integral along the
                             Vondrak 2011 long-term precession (eraLtpb) and IAU 2000A
                             nutation (eraNut00a), -5000 .. +5000 every 250 years, and
                             GAST - ERA (= -EO) from it
  topo_ancient_de406.csv     topocentric azimuth / airless altitude of the Sun and the
                             Moon at UT1 instants in -2900 .. -500 from DE406 through the
                             hand pipeline of make_reference.py, with Earth rotation
                             ERA(UT1) + the CIO-based GCRS->CIRS matrix built from the
                             same long-term X, Y and the integrated s
  topo_utc_skyfield.csv      modern topocentric azimuth / airless altitude of the Sun and
                             the Moon at instants given in UTC, skyfield + DE421
  utc_leap_seconds.csv       TAI - UTC from 1972 on (skyfield's table, checked with eraDat)

Run from the repository root:
    python tools/astro-reference/make_earth_rotation.py
The package versions it was run with are in tools/astro-reference/requirements.txt and
in every output header.  --cache FILE keeps the daily CIP grid of the s integral in an
.npz file between runs (development only; the output does not depend on it).
"""

import argparse
import math
import os
import sys
import time
import warnings

import numpy as np
import erfa

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import make_reference as mr  # noqa: E402  (Sky, DE406Source, DE421Source, fmt_jd, header, ...)
from skyfield.api import wgs84  # noqa: E402

REPO = mr.REPO
DEFAULT_OUT = mr.DEFAULT_OUT
J2000 = mr.J2000
DAY_S = mr.DAY_S
AS2R = math.pi / 648000.0          # arcsec -> rad
R2AS = 648000.0 / math.pi
header = mr.header
fmt_jd = mr.fmt_jd

# Daily grid of the s integral: TT = J2000 + k days, k = K_LO .. K_HI.  It spans the Julian
# epochs -5000.0 .. +5000.0 exactly (7000 and 3000 Julian years from J2000).
K_LO = -int(7000 * 365.25)         # -2 556 750
K_HI = int(3000 * 365.25)          # +1 095 750
CHUNK = 100000

SEED_ANCIENT = 20261216            # numpy default_rng seed of topo_ancient_de406.csv
SEED_UTC = 20170621                # numpy default_rng seed of topo_utc_skyfield.csv


def versions():
    v = mr.versions()
    return v


def version_line(v):
    return mr.version_line(v)


def command_line():
    """The command, without the development-only --cache option (the output does not
    depend on it)."""
    args, skip = [], False
    for a in sys.argv[1:]:
        if skip:
            skip = False
        elif a == "--cache":
            skip = True
        elif not a.startswith("--cache="):
            args.append(a)
    return "python tools/astro-reference/make_earth_rotation.py" + "".join(" " + a for a in args)


def two_part(jd):
    """Split a float JD into (floor, fraction); both parts are exact and sum to jd."""
    d1 = math.floor(jd)
    return float(d1), jd - d1


def year_jd(year):
    """Julian epoch (TT) -> JD: 2451545.0 + (year - 2000) * 365.25."""
    return J2000 + (year - 2000.0) * 365.25


# ----------------------------------------------------------------------------
# Long-term CIP and the CIO locator integral
# ----------------------------------------------------------------------------

def longterm_npb(k_days):
    """Bias-precession-nutation matrices GCRS -> true equator and equinox of date at
    TT = J2000 + k_days (array), long-term model:
        NPB = eraNumat(eps_A, dpsi, deps) . eraLtpb(epj)
    eraLtpb: Vondrak, Capitaine & Wallace (2011) precession incl. ICRS frame bias;
    dpsi, deps: eraNut00a (IAU 2000A), two-part date (J2000, k);
    eps_A: angle between eraLtpecl and eraLtpequ (long-term mean obliquity)."""
    k = np.asarray(k_days, dtype=float)
    epj = 2000.0 + k / 365.25                       # = eraEpj(J2000, k)
    rpb = erfa.ltpb(epj)
    dpsi, deps = erfa.nut00a(J2000, k)
    pecl = erfa.ltpecl(epj)
    pequ = erfa.ltpequ(epj)
    eps_a = np.arctan2(np.linalg.norm(np.cross(pequ, pecl), axis=-1),
                       np.einsum("...i,...i->...", pequ, pecl))
    rn = erfa.numat(eps_a, dpsi, deps)
    return rn @ rpb


def cip_xyz(k_days):
    """CIP unit vector (X, Y, Z) in the GCRS = third row of longterm_npb."""
    m = longterm_npb(k_days)
    return m[..., 2, 0], m[..., 2, 1], m[..., 2, 2]


def chord_ds(xa, ya, za, xb, yb, zb):
    """Increment of s from a to b: -int (X dY - Y dX)/(1 + Z) along the chord,
    = -(Xa Yb - Ya Xb) / (1 + (Za + Zb)/2)  (trapezoid rule; second order in the step)."""
    return -(xa * yb - ya * xb) / (1.0 + 0.5 * (za + zb))


class CioLocator:
    """s(t) from its defining integral (IERS Conventions 2010, eq. 5.12 without the
    constant): s(t) = s(J2000) - int_{J2000}^{t} (X dY/dt - Y dX/dt)/(1 + Z) dt,
    with s(J2000) := eraS06a(J2000).  X, Y, Z are evaluated on a 1-day TT grid over
    -5000 .. +5000 and the integral is summed chord by chord (trapezoid rule)."""

    def __init__(self, cache=None):
        t0 = time.perf_counter()
        n = K_HI - K_LO + 1
        loaded = False
        if cache and os.path.exists(cache):
            z = np.load(cache)
            if int(z["k_lo"]) == K_LO and int(z["k_hi"]) == K_HI:
                self.X, self.Y, self.Z = z["X"], z["Y"], z["Z"]
                loaded = True
        if not loaded:
            self.X = np.empty(n)
            self.Y = np.empty(n)
            self.Z = np.empty(n)
            for i0 in range(0, n, CHUNK):
                i1 = min(n, i0 + CHUNK)
                k = np.arange(K_LO + i0, K_LO + i1, dtype=float)
                self.X[i0:i1], self.Y[i0:i1], self.Z[i0:i1] = cip_xyz(k)
            if cache:
                np.savez(cache, X=self.X, Y=self.Y, Z=self.Z, k_lo=K_LO, k_hi=K_HI)
        self.grid_seconds = time.perf_counter() - t0
        self.s0 = erfa.s06a(J2000, 0.0)
        self.i0 = -K_LO                               # index of J2000
        self.s = self._integrate(1)
        self.s_step2 = self._integrate(2)

    def _integrate(self, step):
        """s on the grid points i0 + m*step (m any integer in range) with a step of
        `step` days; other points NaN."""
        X, Y, Z = self.X, self.Y, self.Z
        i0 = self.i0
        s = np.full(len(X), np.nan)
        s[i0] = self.s0
        # forwards
        idx = np.arange(i0, len(X), step)
        d = chord_ds(X[idx[:-1]], Y[idx[:-1]], Z[idx[:-1]], X[idx[1:]], Y[idx[1:]], Z[idx[1:]])
        s[idx[1:]] = self.s0 + np.cumsum(d)
        # backwards: s(k) = s(k + step) - ds(k -> k + step)
        idx = np.arange(i0, -1, -step)[::-1]          # ascending, ends at i0
        d = chord_ds(X[idx[:-1]], Y[idx[:-1]], Z[idx[:-1]], X[idx[1:]], Y[idx[1:]], Z[idx[1:]])
        s[idx[:-1]] = self.s0 - np.cumsum(d[::-1])[::-1]
        return s

    def __call__(self, jd_tt, step=1, xyz=None):
        """s (radians) at TT jd_tt: s at the nearest grid point of the given step plus
        one chord from there to jd_tt (with the exact X, Y, Z at jd_tt)."""
        k = jd_tt - J2000
        m = min(max(int(round(k / step)) * step, K_LO), K_HI)   # K_LO, K_HI are even
        i = m - K_LO
        s = (self.s if step == 1 else self.s_step2)[i]
        if xyz is None:
            x, y, z = cip_xyz(np.array([k]))
            x, y, z = float(x[0]), float(y[0]), float(z[0])
        else:
            x, y, z = xyz
        return float(s + chord_ds(self.X[i], self.Y[i], self.Z[i], x, y, z))


def longterm_gast_minus_era(cio, jd_tt):
    """(s, GAST - ERA = -EO, NPB matrix) at jd_tt with the long-term NPB and integrated s
    (EO = eraEors(NPB, s) = ERA - GAST)."""
    m = longterm_npb(np.array([jd_tt - J2000]))[0]
    s = cio(jd_tt, xyz=(m[2, 0], m[2, 1], m[2, 2]))
    return s, -erfa.eors(m, s), m


# ----------------------------------------------------------------------------
# 1. gast_erfa.csv
# ----------------------------------------------------------------------------

GAST_YEARS = [-2500, -2000, -1000, 0, 500, 1000, 1500, 2000, 2500, 3000]
# offsets in days from the Julian epoch: different days of the year and times of day
GAST_OFFSETS = [0.0, 97.2875, 190.53125, 301.8125]


def write_gast(sky, out, v, cio):
    rows = []
    dlt = {}
    for y in GAST_YEARS:
        for off in GAST_OFFSETS:
            s_ut1, ut1 = fmt_jd(year_jd(y) + off)
            s_tt, tt = fmt_jd(sky.ts.ut1_jd(ut1).tt)
            u1, u2 = two_part(ut1)
            t1, t2 = two_part(tt)
            gast = erfa.gst06a(u1, u2, t1, t2)
            gmst = erfa.gmst06(u1, u2, t1, t2)
            era = erfa.era00(u1, u2)
            s = erfa.s06a(t1, t2) * R2AS
            eo = erfa.eo06a(t1, t2)
            s_lt, g_lt, _m = longterm_gast_minus_era(cio, tt)
            d = math.remainder(era + g_lt - gast, 2.0 * math.pi) * R2AS
            ds = -(s_lt * R2AS - s)
            old = dlt.get(y)
            if old is None or abs(d) > abs(old[0]):
                dlt[y] = (d, ds)
            rows.append("%s,%s,%.15f,%.15f,%.15f,%.9f,%.15e" % (s_ut1, s_tt, gast, gmst, era, s, eo))
    path = os.path.join(out, "gast_erfa.csv")
    with open(path, "w") as f:
        header(f, [
            "ERFA (IAU 2006 precession / IAU 2000A nutation) Earth-rotation quantities, -2500 .. 3000.",
            "Columns: jd_ut1 (UT1 Julian date), jd_tt (TT Julian date); both exactly the decimal given;",
            "  gast_rad = eraGst06a(ut1, tt): Greenwich apparent sidereal time, radians in [0, 2pi);",
            "  gmst_rad = eraGmst06(ut1, tt): Greenwich mean sidereal time, radians in [0, 2pi);",
            "  era_rad  = eraEra00(ut1): Earth rotation angle, radians in [0, 2pi);",
            "  s_arcsec = eraS06a(tt): CIO locator s (IAU 2006/2000A series), arcseconds;",
            "  eo_rad   = eraEo06a(tt): equation of the origins EO = ERA - GAST (radians, not normalised).",
            "  So gast = ERA - EO (mod 2pi).",
            "ERFA was called with two-part dates (floor(jd), jd - floor(jd)) of float(jd string), exact splits.",
            "Instants: jd_ut1 = 2451545.0 + (year - 2000)*365.25 + offset, year in " + " ".join(
                str(y) for y in GAST_YEARS) + ",",
            "  offset in " + ", ".join(repr(o) for o in GAST_OFFSETS) + " days (Julian epochs; no calendar).",
            "Delta T: jd_tt = skyfield ts.ut1_jd(jd_ut1).tt (timescale(builtin=True): SMH 2016 parabola before",
            "  -1520, skyfield patch, Table S15.2020 spline, IERS table, future patch/parabola), rounded to 1e-6 d;",
            "  a test should use jd_tt as given (Delta T = (jd_tt - jd_ut1)*86400 s), not its own Delta T.",
            "Note: the IAU 2006 polynomials are fitted to +-few centuries; far from 2000 they drift from the",
            "  long-term precession. GAST of the long-term model (ERA + gast_minus_era with the integrated s of",
            "  cio_locator_longterm.csv, at these rows' instants) minus gast_rad, arcsec, largest |value| per year",
            "  [of which -(s_longterm - s06a), the rest being the precession models' equinox]:",
            "  " + "; ".join("%d: %+.3f [%+.3f]" % (y, dlt[y][0], dlt[y][1]) for y in GAST_YEARS[:5]),
            "  " + "; ".join("%d: %+.3f [%+.3f]" % (y, dlt[y][0], dlt[y][1]) for y in GAST_YEARS[5:]),
            "  So a long-term model cannot match gst06a to 10 arcsec before about -1000: the s06a polynomial alone",
            "  is off by 321 arcsec at -2500 (cio_locator_longterm.csv).",
            "Source: " + version_line(v),
            "Command: " + command_line(),
        ])
        f.write("jd_ut1,jd_tt,gast_rad,gmst_rad,era_rad,s_arcsec,eo_rad\n")
        f.write("\n".join(rows) + "\n")
    return path, len(rows), dlt


# ----------------------------------------------------------------------------
# 2. cio_locator_longterm.csv
# ----------------------------------------------------------------------------

CIO_YEARS = list(range(-5000, 5001, 250))


def cio_table(cio):
    out = []
    for y in CIO_YEARS:
        s_tt, tt = fmt_jd(year_jd(y))
        m = longterm_npb(np.array([tt - J2000]))[0]
        xyz = (m[2, 0], m[2, 1], m[2, 2])
        s1 = cio(tt, 1, xyz)
        s2 = cio(tt, 2, xyz)
        g = -erfa.eors(m, s1)
        s06 = erfa.s06a(*two_part(tt))
        out.append((y, s_tt, tt, s1, s2, g, s06))
    return out


def write_cio(cio, out, v, table, conv_lines):
    rows = ["%d,%s,%.6f,%.15e" % (y, s_tt, s1 * R2AS, g) for y, s_tt, tt, s1, s2, g, s06 in table]
    s06_lines = []
    sel = [(y, s1, s06) for y, _, _, s1, _, _, s06 in table if abs(y - 2000) <= 4500]
    for i in range(0, len(sel), 4):
        s06_lines.append("  " + "; ".join("%d: s06a %.4f (integral - s06a %+.4f)" % (
            y, s06 * R2AS, (s1 - s06) * R2AS) for y, s1, s06 in sel[i:i + 4]))
    path = os.path.join(out, "cio_locator_longterm.csv")
    with open(path, "w") as f:
        header(f, [
            "CIO locator s and GAST - ERA along the LONG-TERM precession, -5000 .. +5000 every 250 years.",
            "Definition (IERS Conventions 2010 eq. 5.12): s(t) = s(J2000) - int_{J2000}^{t} (X dY/dt - Y dX/dt)/(1 + Z) dt,",
            "  with s(J2000) := eraS06a(J2000 TT) = %.6f arcsec (the only input taken from the IAU 2006 series)." % (
                cio.s0 * R2AS),
            "  (X, Y, Z) = CIP unit vector in the GCRS = third row of NPB = eraNumat(eps_A, dpsi, deps) . eraLtpb(epj):",
            "  eraLtpb = Vondrak, Capitaine & Wallace (2011, A&A 534, A22; erratum 2012 A&A 541, C1) long-term",
            "  precession incl. ICRS frame bias; dpsi, deps = eraNut00a (IAU 2000A, full series, evaluated as is at all",
            "  epochs); eps_A = angle between eraLtpecl(epj) and eraLtpequ(epj) (long-term mean obliquity).",
            "Integration: in TT on a 1-day grid JD 2451545.0 + k (k = %d .. %d), forwards and backwards from J2000;" % (
                K_LO, K_HI),
            "  each step is the chord formula ds = -(X_a Y_b - Y_a X_b)/(1 + (Z_a + Z_b)/2) (trapezoid rule for",
            "  int X dY - Y dX; full nutation, every day); an instant off the grid adds one chord from the nearest",
            "  grid day with the exact X, Y, Z at the instant. Summed with numpy cumsum in float64.",
        ] + conv_lines + [
            "Columns: year = Julian epoch (TT), astronomical numbering; jd_tt = 2451545.0 + (year - 2000)*365.25 (TT);",
            "  s_arcsec = s (arcseconds); gast_minus_era_rad = GAST - ERA = -EO (radians, not normalised) with",
            "  EO = eraEors(NPB, s) for the long-term NPB above, i.e. GAST = ERA(UT1) + gast_minus_era_rad.",
            "eraS06a (IAU 2006/2000A series, extrapolated) at the same instants, arcsec, for |year - 2000| <= 4500:",
        ] + s06_lines + [
            "Source: " + version_line(v),
            "Command: " + command_line(),
        ])
        f.write("year,jd_tt,s_arcsec,gast_minus_era_rad\n")
        f.write("\n".join(rows) + "\n")
    return path, len(rows)


def convergence(cio, table):
    """Step-halving check: s with a 2-day step minus s with the 1-day step."""
    d = [(y, (s2 - s1) * R2AS) for y, _, _, s1, s2, _, _ in table]
    worst = max(d, key=lambda x: abs(x[1]))
    # near J2000 and a sample of epochs
    pick = {y: dd for y, dd in d}
    lines = [
        "Convergence (step halving): |s(2-day step) - s(1-day step)| <= %.2e arcsec over all rows (worst at %d);" % (
            abs(worst[1]), worst[0]),
        "  at -5000 / -2500 / 0 / 5000: %+.2e / %+.2e / %+.2e / %+.2e arcsec. The rule is second order (a test over" % (
            pick[-5000], pick[-2500], pick[0], pick[5000]),
        "  2000..2300 with 0.5/1/2/4-day steps gave differences in the ratio 1 : 4 : 13), so the error of the",
        "  1-day values is about a third of these: <= %.1e arcsec (Richardson)." % (abs(worst[1]) / 3.0),
    ]
    return lines, worst


# ----------------------------------------------------------------------------
# 3. topo_ancient_de406.csv: hand topocentric pipeline with CIO-based Earth rotation
# ----------------------------------------------------------------------------

OMEGA_RAD_S = 1.00273781191135448 * 2.0 * math.pi / DAY_S   # ERFA's OM (eraPvtob)


def enu_altaz(w, lat, lon):
    """TIRS/ITRS unit vector -> (azimuth from north through east, altitude) in degrees
    for the geodetic latitude/longitude (degrees)."""
    ph, la = math.radians(lat), math.radians(lon)
    e = -math.sin(la) * w[0] + math.cos(la) * w[1]
    n = -math.sin(ph) * math.cos(la) * w[0] - math.sin(ph) * math.sin(la) * w[1] + math.cos(ph) * w[2]
    u = math.cos(ph) * math.cos(la) * w[0] + math.cos(ph) * math.sin(la) * w[1] + math.sin(ph) * w[2]
    az = math.degrees(math.atan2(e, n)) % 360.0
    alt = math.degrees(math.atan2(u, math.hypot(e, n)))
    return az, alt


def hand_topo_altaz(src, body, lat, lon, h, jd_ut1, jd_tt, cio=None, s_zero=False,
                    diurnal=True, deflection=True, npb=None, with_distance=False):
    """Topocentric apparent azimuth / airless altitude (degrees) from a JPL ephemeris.

    GCRS -> TIRS = R3(ERA(UT1)) . C(X, Y, s) with X, Y from the long-term NPB (eraLtpb,
    eraNut00a, long-term eps_A) and s from the integral (`cio`); C = eraC2ixys.  This is
    identical to R3(GAST) . NPB with GAST = ERA - eraEors(NPB, s).  Polar motion and the
    TIO locator s' are ignored (TIRS = ITRS).  Observer: eraGd2gc(WGS84).
    with_distance=True also returns the topocentric distance |B(t - tau) - O(t)| in km
    (light-time corrected, before deflection and aberration): (az, alt, dist_km)."""
    ut_frac = (jd_ut1 + 0.5) % 1.0
    tdb = jd_tt + erfa.dtdb(jd_tt, 0.0, ut_frac, 0.0, 0.0, 0.0) / DAY_S
    c_km_d = src.c_km_s * DAY_S
    m = npb if npb is not None else longterm_npb(np.array([jd_tt - J2000]))[0]
    x, y, z = m[2, 0], m[2, 1], m[2, 2]
    s = 0.0 if s_zero else cio(jd_tt, xyz=(x, y, z))
    rc2i = erfa.c2ixys(x, y, s)
    era = erfa.era00(*two_part(jd_ut1))
    rc2t = erfa.rz(era, rc2i)                        # GCRS -> TIRS
    # observer: ITRS (= TIRS) position, m -> km, and its velocity from the rotation
    r_itrs = erfa.gd2gc(1, math.radians(lon), math.radians(lat), h) / 1000.0
    v_tirs = np.array([-OMEGA_RAD_S * r_itrs[1], OMEGA_RAD_S * r_itrs[0], 0.0]) * DAY_S  # km/day
    r_gcrs = rc2t.T @ r_itrs
    v_gcrs = rc2t.T @ v_tirs
    pe, ve = src.earth(tdb)
    po = pe + r_gcrs
    vo = ve + (v_gcrs if diurnal else 0.0)
    # light time from the observer
    tau = 0.0
    for _ in range(20):
        pb, _vb = src.body(body, tdb - tau)
        new = np.linalg.norm(pb - po) / c_km_d
        if abs(new - tau) < 1e-13:
            tau = new
            break
        tau = new
    pb, _vb = src.body(body, tdb - tau)
    p = pb - po
    u = p / np.linalg.norm(p)
    ps, _ = src.body("sun", tdb)
    if deflection and body != "sun":
        dlt = float(np.dot(u, ps - po)) / c_km_d
        psc, _ = src.body("sun", tdb - min(max(dlt, 0.0), tau))
        q = pb - psc
        e = po - psc
        em = np.linalg.norm(e)
        u = erfa.ld(1.0, u, q / np.linalg.norm(q), e / em, em / src.au_km, 1e-9)
    v = vo / c_km_d
    s_au = np.linalg.norm(po - ps) / src.au_km
    bm1 = math.sqrt(1.0 - float(np.dot(v, v)))
    u = erfa.ab(u, v, s_au, bm1)
    w = rc2t @ u
    if with_distance:
        return enu_altaz(w, lat, lon) + (float(np.linalg.norm(p)),)
    return enu_altaz(w, lat, lon)


def ancient_cases(sky):
    rng = np.random.default_rng(SEED_ANCIENT)
    sites = []
    for _ in range(6):
        lat = round(float(rng.uniform(-60.0, 60.0)), 4)
        lon = round(float(rng.uniform(-180.0, 180.0)), 4)
        h = float(round(float(rng.uniform(0.0, 2000.0))))
        sites.append((lat, lon, h))
    jd_lo, jd_hi = year_jd(-2900), year_jd(-500)
    cases = []
    for i in range(60):
        lat, lon, h = sites[i % 6]
        s_ut1, ut1 = fmt_jd(float(rng.uniform(jd_lo, jd_hi)))
        s_tt, tt = fmt_jd(sky.ts.ut1_jd(ut1).tt)
        cases.append((lat, lon, h, s_ut1, ut1, s_tt, tt))
    return sites, cases


def write_ancient(sky, d406, cio, out, v):
    sites, cases = ancient_cases(sky)
    rows = []
    effect_s = {"sun": 0.0, "moon": 0.0}
    effect_diurnal = {"sun": 0.0, "moon": 0.0}
    for lat, lon, h, s_ut1, ut1, s_tt, tt in cases:
        npb = longterm_npb(np.array([tt - J2000]))[0]
        for b in ("sun", "moon"):
            az, alt = hand_topo_altaz(d406, b, lat, lon, h, ut1, tt, cio, npb=npb)
            az0, alt0 = hand_topo_altaz(d406, b, lat, lon, h, ut1, tt, cio, s_zero=True, npb=npb)
            azd, altd = hand_topo_altaz(d406, b, lat, lon, h, ut1, tt, cio, diurnal=False, npb=npb)
            effect_s[b] = max(effect_s[b], sep_deg(az, alt, az0, alt0))
            effect_diurnal[b] = max(effect_diurnal[b], sep_deg(az, alt, azd, altd) * 3600.0)
            rows.append("%s,%.4f,%.4f,%.1f,%s,%s,%.8f,%.8f" % (b, lat, lon, h, s_ut1, s_tt, az, alt))
    path = os.path.join(out, "topo_ancient_de406.csv")
    with open(path, "w") as f:
        header(f, [
            "Topocentric apparent azimuth and AIRLESS altitude (no refraction) of the Sun and the Moon, UT1 -2900 .. -500.",
            "Azimuth from true north through east, [0, 360); altitude above the plane normal to the WGS84 ellipsoid",
            "  normal (geodetic horizon); degrees, 8 decimals.",
            "Ephemeris: JPL DE406 (PyPI de406 via jplephem.ephem.Ephemeris), TDB = TT + eraDtdb (geocentre).",
            "Pipeline (hand_topo_altaz in the script): observer = eraGd2gc(WGS84, lon, lat, height) in the ITRS,",
            "  polar motion and the TIO locator s' ignored (ITRS = TIRS); GCRS -> TIRS = R3(ERA) . C(X, Y, s) with",
            "  ERA = eraEra00(jd_ut1), C = eraC2ixys(X, Y, s), (X, Y) = CIP from the long-term NPB =",
            "  eraNumat(eps_A, eraNut00a) . eraLtpb (Vondrak et al. 2011, eps_A = angle eraLtpecl/eraLtpequ) and s from the",
            "  long-term integral of cio_locator_longterm.csv (daily grid + one chord to the instant). This equals",
            "  R3(GAST) . NPB with GAST = ERA - EO, EO = eraEors(NPB, s). Observer GCRS position/velocity from that",
            "  rotation (velocity = Earth rotation only); barycentric observer = Earth + it. Light time from the",
            "  observer (iterated), deflection by the Sun (eraLd, not for the Sun itself), aberration eraAb with the",
            "  observer's barycentric velocity (annual + DIURNAL aberration included; diurnal changes the positions by",
            "  at most %.3f arcsec here)." % max(effect_diurnal.values()),
            "  Taking s = 0 instead would move them by up to %.3f deg (Sun) / %.3f deg (Moon)." % (
                effect_s["sun"], effect_s["moon"]),
            "Time: jd_ut1 drawn uniformly at random (numpy default_rng(%d)) in JD %.1f .. %.1f, rounded to 1e-6 d;" % (
                SEED_ANCIENT, year_jd(-2900), year_jd(-500)),
            "  jd_tt = skyfield ts.ut1_jd(jd_ut1).tt (builtin Delta T: SMH 2016 parabola before -1520, skyfield's patch",
            "  to -720, Table S15.2020 after), rounded to 1e-6 d. Use jd_tt for the ephemeris and jd_ut1 for Earth",
            "  rotation, exactly as given, so that no Delta T model enters a test.",
            "Sites (random, same generator; lat +N, lon +E, height above the WGS84 ellipsoid): " + "; ".join(
                "%.4f %.4f %.0f m" % s for s in sites) + "; 10 instants each, both bodies at each instant.",
            "DE406's Moon before ~-1000 is itself uncertain by far more than these digits: this is a reference for",
            "  an implementation of DE406 + this pipeline, not for where the Moon really was.",
            "Source: " + version_line(v),
            "Command: " + command_line(),
        ])
        f.write("body,lat_deg,lon_deg,height_m,jd_ut1,jd_tt,azimuth_deg,altitude_deg\n")
        f.write("\n".join(rows) + "\n")
    return path, len(rows), effect_s, effect_diurnal


def sep_deg(az1, alt1, az2, alt2):
    return math.degrees(erfa.seps(math.radians(az1), math.radians(alt1),
                                  math.radians(az2), math.radians(alt2)))


# ----------------------------------------------------------------------------
# 4. topo_utc_skyfield.csv, utc_leap_seconds.csv
# ----------------------------------------------------------------------------

UTC_SITES = [
    ("Goseck", 51.198, 11.865, 160.0),
    ("Giza", 29.9792, 31.1342, 60.0),
    ("Sutherland", -32.3794, 20.8107, 1798.0),
    ("Mauna Kea", 19.8207, -155.4681, 4205.0),
]
# fixed instants around leap seconds (UTC) plus random ones
UTC_FIXED = [
    (1998, 12, 31, 23, 59, 59), (1999, 1, 1, 0, 0, 0),
    (2016, 12, 31, 23, 59, 59), (2017, 1, 1, 0, 0, 0),
    (2017, 6, 21, 4, 30, 0),
]


def jd_from_civil(y, mo, d, hh, mi, ss):
    """Julian day count of a Gregorian date + time of day/86400 (no leap-second stretch)."""
    a, b = erfa.cal2jd(y, mo, d)
    return a + b + (hh * 3600 + mi * 60 + ss) / DAY_S


def utc_cases():
    rng = np.random.default_rng(SEED_UTC)
    inst = list(UTC_FIXED)
    lo = jd_from_civil(1980, 1, 1, 0, 0, 0)
    hi = jd_from_civil(2025, 12, 31, 0, 0, 0)
    while len(inst) < 40:
        jd = float(rng.uniform(lo, hi))
        y, mo, d, fd = erfa.jd2cal(jd, 0.0)
        sec = int(round(fd * DAY_S))
        if sec >= 86400:
            continue
        inst.append((int(y), int(mo), int(d), sec // 3600, (sec // 60) % 60, sec % 60))
    return inst


def write_utc(sky, out, v):
    ts = sky.ts
    rows = []
    worst_ut1_utc = 0.0
    for i, (y, mo, d, hh, mi, ss) in enumerate(utc_cases()):
        name, lat, lon, h = UTC_SITES[i % len(UTC_SITES)]
        obs = sky.earth + wgs84.latlon(lat, lon, elevation_m=h)
        iso = "%04d-%02d-%02dT%02d:%02d:%02dZ" % (y, mo, d, hh, mi, ss)
        t = ts.utc(y, mo, d, hh, mi, ss)
        assert t.utc_iso() == iso, (t.utc_iso(), iso)
        jd_utc = jd_from_civil(y, mo, d, hh, mi, ss)
        for b in ("sun", "moon"):
            alt, az, _ = obs.at(t).observe(sky.eph[b]).apparent().altaz()
            rows.append("%s,%.4f,%.4f,%.1f,%s,%.10f,%.10f,%.10f,%.8f,%.8f" % (
                b, lat, lon, h, iso, jd_utc, t.ut1, t.tt, az.degrees % 360.0, alt.degrees))
        worst_ut1_utc = max(worst_ut1_utc, abs(float(t.dut1)))
    path = os.path.join(out, "topo_utc_skyfield.csv")
    with open(path, "w") as f:
        header(f, [
            "Topocentric apparent azimuth and AIRLESS altitude of the Sun and the Moon at instants given in UTC, 1980 .. 2025.",
            "Azimuth from true north through east, [0, 360); altitude above the geodetic (WGS84-normal) horizon; degrees.",
            "Method: skyfield t = ts.utc(Y, M, D, h, m, s); (earth + wgs84.latlon(lat, lon, elevation_m=height)).at(t)",
            "  .observe(body).apparent().altaz() with no temperature/pressure (airless): light time, deflection, annual +",
            "  diurnal aberration, IAU 2006/2000A precession-nutation, ERA-based GAST from UT1; polar motion off.",
            "Ephemeris: JPL DE421 (de421.bsp from skyfield-data).",
            "Time scales: ts = Loader(skyfield-data path).timescale(builtin=True): leap seconds (TAI - UTC) AND daily",
            "  UT1 - UTC both from skyfield's bundled skyfield/data/iers.npz (IERS finals2000A; values after early 2026",
            "  are IERS predictions); skyfield-data's own finals2000A.all / Leap_Second.dat are NOT used.",
            "  TT = UTC + TAI-UTC + 32.184 s; |UT1 - UTC| <= %.3f s over these rows." % worst_ut1_utc,
            "Columns: utc_iso = the instant (UTC, whole seconds, Gregorian, 'Z'); jd_utc = JD day count of that UTC",
            "  calendar date + (h*3600 + m*60 + s)/86400 (no leap-second stretching of the day; on a leap-second day",
            "  eraDtf2d's quasi-JD differs); jd_ut1 = t.ut1, jd_tt = t.tt (skyfield; 10 decimals = 8.6 us).",
            "Instants: 5 fixed (either side of the leap seconds at the end of 1998 and 2016, and 2017-06-21T04:30:00Z)",
            "  then random whole seconds from numpy default_rng(%d) in 1980-01-01 .. 2025-12-31; sites in turn: " % SEED_UTC
            + "; ".join("%s %.4f %.4f %.0f" % s for s in UTC_SITES) + ".",
            "Source: " + version_line(v),
            "Command: " + command_line(),
        ])
        f.write("body,lat_deg,lon_deg,height_m,utc_iso,jd_utc,jd_ut1,jd_tt,azimuth_deg,altitude_deg\n")
        f.write("\n".join(rows) + "\n")
    return path, len(rows)


def write_leap(sky, out, v):
    ts = sky.ts
    entries = [(1972, 1, 1, 10.0)]
    for jd, off in zip(ts.leap_dates, ts.leap_offsets):
        y, mo, d, fd = erfa.jd2cal(float(jd), 0.0)
        assert fd == 0.0
        entries.append((int(y), int(mo), int(d), float(off)))
    rows = []
    for y, mo, d, off in entries:
        assert erfa.dat(y, mo, d, 0.0) == off, (y, mo, d, off)
        # and the day before has one second less (except at the start in 1972, where
        # ERFA's pre-1972 drift formula gives a non-integer value)
        if (y, mo, d) != (1972, 1, 1):
            jd0 = erfa.cal2jd(y, mo, d)
            yp, mp, dp, _ = erfa.jd2cal(jd0[0] + jd0[1] - 1.0, 0.0)
            assert erfa.dat(yp, mp, dp, 0.5) == off - 1.0
        rows.append("%04d-%02d-%02dT00:00:00Z,%.0f" % (y, mo, d, off))
    path = os.path.join(out, "utc_leap_seconds.csv")
    with open(path, "w") as f:
        header(f, [
            "TAI - UTC in seconds from each date on (UTC 00:00:00 of that day), 1972-01-01 .. 2017-01-01 (the last leap",
            "  second in skyfield's table, and in ERFA %s's, is the one at the end of 2016-12-31)." % erfa.version.erfa_version,
            "Source: skyfield's bundled table (ts.leap_dates, ts.leap_offsets of timescale(builtin=True), iers.npz),",
            "  plus the 1972-01-01 start value of 10 s; every row checked equal to eraDat at that date, and eraDat on",
            "  the day before equals the value minus one second.",
            "Source: " + version_line(v),
            "Command: " + command_line(),
        ])
        f.write("utc_iso,tai_minus_utc_s\n")
        f.write("\n".join(rows) + "\n")
    return path, len(rows)


# ----------------------------------------------------------------------------
# Checks
# ----------------------------------------------------------------------------

def s_near_j2000_check(cio):
    """Integral minus eraS06a for 1800 .. 2200 (daily grid, every 10 days)."""
    k = np.arange(int(-200 * 365.25), int(200 * 365.25) + 1, 10)
    d = []
    for kk in k:
        tt = J2000 + float(kk)
        d.append((cio.s[kk - K_LO] - erfa.s06a(J2000, float(kk))) * R2AS)
    d = np.array(d)
    return float(np.max(np.abs(d)))


def gast_vs_erfa_lines(cio):
    lines = ["GAST long-term (ERA - EO from the integral) minus eraGst06a, arcsec (same UT1, TT = UT1 + 69 s):",
             "  year      s_int\"     s06a\"    dGAST\"   of which -(s_int - s06a)\"   the rest (precession models)\""]
    for y in (-5000, -4900, -2500, -1000, 0, 1000, 1500, 2000, 2500, 3000, 5000):
        tt = year_jd(y)
        ut1 = tt - 69.0 / DAY_S
        s, g, m = longterm_gast_minus_era(cio, tt)
        era = erfa.era00(*two_part(ut1))
        gast_lt = era + g
        gast06 = erfa.gst06a(*two_part(ut1), *two_part(tt))
        d = (math.remainder(gast_lt - gast06, 2 * math.pi)) * R2AS
        s06 = erfa.s06a(*two_part(tt))
        lines.append("  %5d  %10.3f %10.3f  %8.3f  %8.3f  %8.3f" % (
            y, s * R2AS, s06 * R2AS, d, -(s - s06) * R2AS, d + (s - s06) * R2AS))
    return lines


def topo_pipeline_check(sky, d406, d421, cio):
    """hand_topo_altaz on DE421 and DE406 against skyfield's topo_altaz_de421.csv rows
    (Sun and Moon, 1900-2025)."""
    path = os.path.join(DEFAULT_OUT, "topo_altaz_de421.csv")
    worst = {}
    for ln in open(path):
        if ln.startswith("#") or ln.startswith("body"):
            continue
        b, lat, lon, h, jut1, jtt, az, alt = ln.strip().split(",")
        if b not in ("sun", "moon"):
            continue
        for name, src in (("DE421", d421), ("DE406", d406)):
            a2, h2 = hand_topo_altaz(src, b, float(lat), float(lon), float(h), float(jut1), float(jtt), cio)
            sep = sep_deg(float(az), float(alt), a2, h2) * 3600.0
            worst[(b, name)] = max(worst.get((b, name), 0.0), sep)
    return ["hand_topo_altaz minus skyfield (topo_altaz_de421.csv, Sun and Moon, 40 rows each), max sep arcsec:"] + [
        "  %-5s pipeline on DE421 %.4f   on DE406 %.4f" % (b, worst[(b, "DE421")], worst[(b, "DE406")])
        for b in ("sun", "moon")]


def pyephem_utc_check(out):
    """Gross-error check of topo_utc_skyfield.csv against PyEphem (VSOP87/ELP, its own
    Delta T, pressure 0). PyEphem's date is UT and drives its Earth rotation directly, so
    given utc_iso it differs by the UT1 - UTC rotation (up to 0.72 s = 11 arcsec); given
    jd_ut1 only the theories differ."""
    try:
        import ephem
    except ImportError:
        return ["(PyEphem not installed: UTC cross-check skipped)"]
    worst = {}
    for ln in open(os.path.join(out, "topo_utc_skyfield.csv")):
        if ln.startswith("#") or ln.startswith("body"):
            continue
        b, lat, lon, h, iso, _jutc, jut1, _jtt, az, alt = ln.strip().split(",")
        for key, date in (("utc", iso[:-1].replace("T", " ").replace("-", "/")),
                          ("ut1", ephem.Date(float(jut1) - 2415020.0))):
            o = ephem.Observer()
            o.lat, o.lon, o.elevation, o.pressure = lat, lon, float(h), 0.0
            o.date = date
            x = (ephem.Sun if b == "sun" else ephem.Moon)(o)
            sep = sep_deg(float(az), float(alt), math.degrees(float(x.az)),
                          math.degrees(float(x.alt))) * 3600.0
            worst[(b, key)] = max(worst.get((b, key), 0.0), sep)
    return ["topo_utc_skyfield.csv vs PyEphem %s (pressure 0), max separation on the sky, arcsec:" % ephem.__version__] + [
        "  %-5s PyEphem given utc_iso %.2f   given jd_ut1 %.2f" % (b, worst[(b, "utc")], worst[(b, "ut1")])
        for b in ("sun", "moon")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=DEFAULT_OUT, help="output directory")
    ap.add_argument("--cache", default=None, help="(development) .npz file for the daily CIP grid")
    args = ap.parse_args()
    t_start = time.perf_counter()
    v = versions()
    print(version_line(v))
    sky = mr.Sky()
    d406 = mr.DE406Source()
    d421 = mr.DE421Source(os.path.join(sky.path, "de421.bsp"))
    os.makedirs(args.out, exist_ok=True)

    cio = CioLocator(args.cache)
    print("CIP grid: %d days in %.1f s" % (len(cio.X), cio.grid_seconds))
    path, n, dlt = write_gast(sky, args.out, v, cio)
    print("wrote %s (%d rows)" % (os.path.relpath(path, REPO), n))
    print("long-term GAST minus gst06a at its rows, largest |value| per year (arcsec) [-(s_lt - s06a)]:")
    print("  " + "; ".join("%d: %+.3f [%+.3f]" % (y, dlt[y][0], dlt[y][1]) for y in GAST_YEARS))
    table = cio_table(cio)
    conv_lines, worst = convergence(cio, table)
    near = s_near_j2000_check(cio)
    conv_lines = conv_lines + [
        "Check: integral - eraS06a over 1800 .. 2200 (every 10 days): max |difference| %.5f arcsec." % near]
    path, n = write_cio(cio, args.out, v, table, conv_lines)
    print("wrote %s (%d rows)" % (os.path.relpath(path, REPO), n))
    print("\n".join(conv_lines))
    print("year   s_integral\"   s06a\"   (1-day)  s(2-day)-s(1-day)\"   GAST-ERA rad")
    for y, s_tt, tt, s1, s2, g, s06 in table:
        print("  %5d  %12.4f  %12.4f  %+.2e  %.12f" % (y, s1 * R2AS, s06 * R2AS, (s2 - s1) * R2AS, g))
    print()
    print("\n".join(gast_vs_erfa_lines(cio)))
    print()

    path, n, eff_s, eff_d = write_ancient(sky, d406, cio, args.out, v)
    print("wrote %s (%d rows); s = 0 would move them by up to %.3f deg (Sun), %.3f deg (Moon);"
          " diurnal aberration up to %.3f\" / %.3f\"" % (
              os.path.relpath(path, REPO), n, eff_s["sun"], eff_s["moon"], eff_d["sun"], eff_d["moon"]))
    path, n = write_utc(sky, args.out, v)
    print("wrote %s (%d rows)" % (os.path.relpath(path, REPO), n))
    path, n = write_leap(sky, args.out, v)
    print("wrote %s (%d rows)" % (os.path.relpath(path, REPO), n))
    print()
    print("\n".join(topo_pipeline_check(sky, d406, d421, cio)))
    print()
    print("\n".join(pyephem_utc_check(args.out)))
    print()
    print("total %.1f s" % (time.perf_counter() - t_start))


if __name__ == "__main__":
    main()
