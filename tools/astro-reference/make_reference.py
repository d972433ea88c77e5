#!/usr/bin/env python3
"""Write the reference data sets for the scenery3d astronomy crate's tests.

Outputs (default directory: crates/astro/tests/data/ of this repository):

  geo_ecl_de421.csv      geocentric apparent ecliptic lon/lat (true ecliptic and
                         equinox of date) + distance, skyfield + DE421, 1900-2050
  geo_ecl_de406.csv      the same quantities from DE406 (jplephem legacy reader)
                         through a hand-written pipeline (light time, Sun
                         deflection, aberration, Vondrak 2011 long-term
                         precession, IAU 2000A/2006 nutation), -2999 .. +2999
  geo_ecl_outer_de406.csv, geo_ecl_outer_de421.csv
                         the same for Jupiter, Saturn, Uranus and Neptune at
                         random instants (numpy default_rng(OUTER_SEED)), to
                         test the DE406-fitted corrections of VSOP87B
                         (tools/ephemeris-data/fit_de406.py) away from its
                         fit grid; --outer-only writes just these two
  topo_altaz_de421.csv   topocentric azimuth / airless altitude, skyfield + DE421
  delta_t_reference.csv  Delta T as skyfield computes it (SMH 2016 / Morrison et
                         al. 2021 Table S15.2020 splines, IERS table, parabola)

It also prints the DE406-pipeline-versus-skyfield validation table that is quoted
in tools/astro-reference/README.md (use --validate-only to print just that).

Run from the repository root:
    python tools/astro-reference/make_reference.py
The package versions it was run with are in tools/astro-reference/requirements.txt
and in every output header.
"""

import argparse
import importlib.metadata as md
import math
import os
import sys
import warnings

import numpy as np
import erfa
import de406
from jplephem.ephem import Ephemeris
from jplephem.spk import SPK
from skyfield.api import Loader, wgs84
from skyfield.framelib import ecliptic_frame
from skyfield_data import get_skyfield_data_path

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
DEFAULT_OUT = os.path.join(REPO, "crates", "astro", "tests", "data")

BODIES = ["sun", "moon", "venus", "mars", "jupiter"]
# skyfield names inside de421.bsp (DE421 has no Mars / Jupiter centres: system
# barycentres are used, exactly like DE406's 'mars' and 'jupiter' records).
SKYFIELD_NAME = {
    "sun": "sun",
    "moon": "moon",
    "venus": "venus",
    "mars": "mars barycenter",
    "jupiter": "jupiter barycenter",
    "saturn": "saturn barycenter",
    "uranus": "uranus barycenter",
    "neptune": "neptune barycenter",
}
# The outer planets of geo_ecl_outer_*.csv (system barycentres in DE406 and DE421).
OUTER_BODIES = ["jupiter", "saturn", "uranus", "neptune"]
# Seed of their random instants; tools/ephemeris-data/fit_de406.py uses another
# (20260509) for its own test instants and fits on a regular 4-day grid.
OUTER_SEED = 406421

GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0  # 0.618..., low-discrepancy sequence step
J2000 = 2451545.0
DAY_S = 86400.0
ASEC = 1.0 / 3600.0


def versions():
    pk = ["skyfield", "skyfield-data", "de406", "jplephem", "pyerfa", "numpy"]
    v = {p: md.version(p) for p in pk}
    v["python"] = sys.version.split()[0]
    v["erfa-c"] = erfa.version.erfa_version
    return v


def version_line(v):
    return ("skyfield {skyfield}, skyfield-data {skyfield-data} (de421.bsp), "
            "de406 {de406}, jplephem {jplephem}, pyerfa {pyerfa} (ERFA {erfa-c}), "
            "numpy {numpy}, Python {python}").format(**v)


def command_line():
    return "python tools/astro-reference/make_reference.py" + "".join(
        " " + a for a in sys.argv[1:])


def fmt_jd(x):
    """Round a JD to 1e-6 day (0.0864 s) and return (string, float(string)).

    Every computation uses float(string), so a reader that parses the CSV gets
    bit-for-bit the same f64 instant as this script used."""
    s = "%.6f" % x
    return s, float(s)


def instants(jd_lo, jd_hi, n, include=(J2000,)):
    """Deterministic, well spread instants: the golden-ratio (Weyl) sequence
    u_k = frac(0.5 + k*0.6180339887...), k = 0..n-1-len(include), mapped to
    [jd_lo, jd_hi], plus the instants in `include`, sorted."""
    out = []
    for k in range(n - len(include)):
        u = (0.5 + k * GOLDEN) % 1.0
        out.append(fmt_jd(jd_lo + u * (jd_hi - jd_lo)))
    out += [fmt_jd(x) for x in include]
    out.sort(key=lambda p: p[1])
    return out


# ----------------------------------------------------------------------------
# skyfield (DE421)
# ----------------------------------------------------------------------------

class Sky:
    def __init__(self):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # skyfield-data expiration notices
            self.path = get_skyfield_data_path()
        self.load = Loader(self.path, verbose=False)
        # builtin=True: skyfield's bundled iers.npz + Table-S15.2020 splines
        self.ts = self.load.timescale(builtin=True)
        self.eph = self.load("de421.bsp")
        self.earth = self.eph["earth"]

    def geo_ecliptic(self, body, jd_tt):
        t = self.ts.tt_jd(jd_tt)
        astrometric = self.earth.at(t).observe(self.eph[SKYFIELD_NAME[body]])
        lat, lon, _ = astrometric.apparent().frame_latlon(ecliptic_frame)
        # distance: light-time corrected geometric distance |B(t-tau) - E(t)|
        return lon.degrees % 360.0, lat.degrees, astrometric.distance().km


# ----------------------------------------------------------------------------
# Hand pipeline (used with DE406, and with DE421 read by jplephem.spk to
# separate model differences from ephemeris differences)
# ----------------------------------------------------------------------------

class DE406Source:
    """Barycentric ICRS positions (km) and velocities (km/day) from the DE406
    legacy Python package through jplephem.ephem.Ephemeris.

    In that format 'earthmoon' is the Earth-Moon barycentre and 'sun', 'venus',
    'mars', 'jupiter' (system barycentres) are relative to the Solar System
    barycentre; 'moon' is geocentric.  Earth = EMB - Moon/(1+EMRAT)."""

    name = "DE406"

    def __init__(self):
        self.e = Ephemeris(de406)
        self.c_km_s = float(self.e.CLIGHT)
        self.au_km = float(self.e.AU)
        self.jalpha, self.jomega = float(self.e.jalpha), float(self.e.jomega)

    def _pv(self, name, tdb):
        p, v = self.e.position_and_velocity(name, tdb)
        return p[:, 0], v[:, 0]

    def earth(self, tdb):
        pe, ve = self._pv("earthmoon", tdb)
        pm, vm = self._pv("moon", tdb)
        s = self.e.earth_share
        return pe - pm * s, ve - vm * s

    def body(self, name, tdb):
        if name == "moon":
            pe, ve = self.earth(tdb)
            pm, vm = self._pv("moon", tdb)
            return pe + pm, ve + vm
        return self._pv(name, tdb)


class DE421Source:
    """The same interface on de421.bsp through jplephem.spk (segments 0-10 Sun,
    0-3 EMB, 3-399 Earth, 3-301 Moon, 0-2 + 2-299 Venus, 0-4 Mars system
    barycentre, 0-5 Jupiter system barycentre)."""

    name = "DE421"

    def __init__(self, path):
        self.k = SPK.open(path)
        self.c_km_s = 299792.458
        self.au_km = 149597870.700

    def _seg(self, c, t, tdb):
        p, v = self.k[c, t].compute_and_differentiate(tdb)
        return np.asarray(p), np.asarray(v)

    def earth(self, tdb):
        p1, v1 = self._seg(0, 3, tdb)
        p2, v2 = self._seg(3, 399, tdb)
        return p1 + p2, v1 + v2

    def body(self, name, tdb):
        if name == "sun":
            return self._seg(0, 10, tdb)
        if name == "moon":
            p1, v1 = self._seg(0, 3, tdb)
            p2, v2 = self._seg(3, 301, tdb)
            return p1 + p2, v1 + v2
        if name == "venus":
            p1, v1 = self._seg(0, 2, tdb)
            p2, v2 = self._seg(2, 299, tdb)
            return p1 + p2, v1 + v2
        if name == "mars":
            return self._seg(0, 4, tdb)
        if name == "jupiter":
            return self._seg(0, 5, tdb)
        if name in ("saturn", "uranus", "neptune"):
            return self._seg(0, {"saturn": 6, "uranus": 7, "neptune": 8}[name], tdb)
        raise KeyError(name)


def long_term_mean_obliquity(epj):
    """Mean obliquity of date of the Vondrak et al. (2011) long-term model: the
    angle between the ecliptic pole (eraLtpecl) and the equator pole
    (eraLtpequ), both in the J2000 mean equator and equinox frame."""
    pecl = erfa.ltpecl(epj)
    pequ = erfa.ltpequ(epj)
    return math.atan2(np.linalg.norm(np.cross(pequ, pecl)), float(np.dot(pequ, pecl)))


def icrs_to_true_ecliptic_matrix(jd_tt):
    """Rotation matrix GCRS(ICRS axes) -> true ecliptic and equinox of date.

    R = Rx(eps_A + d_eps) . N(eps_A, d_psi, d_eps) . PB_ltp(epoch)
      PB_ltp : eraLtpb, Vondrak et al. (2011) long-term precession incl. ICRS
               frame bias (GCRS -> mean equator and equinox of date)
      N      : eraNumat with d_psi, d_eps from eraNut06a (IAU 2000A nutation
               with the IAU 2006 adjustments) -> true equator and equinox
      Rx     : rotation about the equinox by the true obliquity
               eps_A (long-term model, see long_term_mean_obliquity) + d_eps
    """
    epj = erfa.epj(jd_tt, 0.0)
    rpb = erfa.ltpb(epj)
    dpsi, deps = erfa.nut06a(jd_tt, 0.0)
    eps_a = long_term_mean_obliquity(epj)
    rn = erfa.numat(eps_a, dpsi, deps)
    r = erfa.rx(eps_a + deps, rn @ rpb)
    return r


def hand_geo_ecliptic(src, body, jd_tt, deflection=True):
    """Geocentric apparent ecliptic longitude, latitude (deg, true ecliptic and
    equinox of date) and light-time distance (km).  See README for the steps."""
    # 1. TT -> TDB (eraDtdb, geocentre: the topocentric terms vanish).
    ut_frac = (jd_tt + 0.5) % 1.0
    tdb = jd_tt + erfa.dtdb(jd_tt, 0.0, ut_frac, 0.0, 0.0, 0.0) / DAY_S
    c_km_d = src.c_km_s * DAY_S
    # 2. Earth's barycentric position and velocity at t.
    pe, ve = src.earth(tdb)
    # 3. Light time: iterate tau = |B(t - tau) - E(t)| / c.
    tau = 0.0
    for _ in range(20):
        pb, _vb = src.body(body, tdb - tau)
        new = np.linalg.norm(pb - pe) / c_km_d
        if abs(new - tau) < 1e-13:
            tau = new
            break
        tau = new
    pb, _vb = src.body(body, tdb - tau)
    p = pb - pe
    dist = float(np.linalg.norm(p))
    u = p / dist
    # 4. Gravitational light deflection by the Sun (eraLd, bm = 1), with the
    #    Sun taken where it was when the ray passed closest to it.
    ps, _ = src.body("sun", tdb)
    if deflection and body != "sun":
        dlt = float(np.dot(u, ps - pe)) / c_km_d
        psc, _ = src.body("sun", tdb - min(max(dlt, 0.0), tau))
        q = pb - psc
        e = pe - psc
        em = np.linalg.norm(e)
        u = erfa.ld(1.0, u, q / np.linalg.norm(q), e / em, em / src.au_km, 1e-9)
    # 5. Annual aberration (eraAb: relativistic, Earth's barycentric velocity).
    v = ve / c_km_d
    s_au = np.linalg.norm(pe - ps) / src.au_km
    bm1 = math.sqrt(1.0 - float(np.dot(v, v)))
    u = erfa.ab(u, v, s_au, bm1)
    # 6. GCRS -> true ecliptic and equinox of date.
    w = icrs_to_true_ecliptic_matrix(jd_tt) @ u
    lon = math.degrees(math.atan2(w[1], w[0])) % 360.0
    lat = math.degrees(math.atan2(w[2], math.hypot(w[0], w[1])))
    return lon, lat, dist


# ----------------------------------------------------------------------------
# Writers
# ----------------------------------------------------------------------------

def header(f, lines):
    for ln in lines:
        f.write("# " + ln + "\n" if ln else "#\n")


def write_geo_de421(sky, out, v):
    rows = []
    for s, jd in instants(2415020.5, 2469807.5, 300):  # 1900-01-01 .. 2050-01-01 TT
        for b in BODIES:
            lon, lat, d = sky.geo_ecliptic(b, jd)
            rows.append("%s,%s,%.10f,%.10f,%.3f" % (b, s, lon, lat, d))
    path = os.path.join(out, "geo_ecl_de421.csv")
    with open(path, "w") as f:
        header(f, [
            "Geocentric APPARENT ecliptic coordinates of the Sun, Moon, Venus, Mars and Jupiter.",
            "Frame: true ecliptic and true equinox of date (skyfield.framelib.ecliptic_frame =",
            "  Rx(-(eps_A + d_eps)) . N . P . B with IAU 2006 precession, IAU 2000A nutation, IAU 2006 eps_A).",
            "Apparent = light time + gravitational deflection (Sun, Jupiter, Saturn) + annual aberration,",
            "  i.e. skyfield earth.at(t).observe(body).apparent().frame_latlon(ecliptic_frame).",
            "Ephemeris: JPL DE421 (de421.bsp from skyfield-data). Mars and Jupiter are the system barycentres",
            "  (DE421 has no planet-centre segments for them; Jupiter barycentre-centre offset <= ~0.07 arcsec).",
            "Columns: body, jd_tt (Julian date, TT; exactly the decimal given), lon_deg, lat_deg (degrees),",
            "  dist_km = light-time-corrected geometric distance |B(t - tau) - E(t)| in km (skyfield astrometric.distance()).",
            "Instants: 300 TT instants 1900-01-01..2050-01-01 (golden-ratio sequence, plus 2000-01-01T12:00 TT).",
            "Source: " + version_line(v),
            "Command: " + command_line(),
        ])
        f.write("body,jd_tt,lon_deg,lat_deg,dist_km\n")
        f.write("\n".join(rows) + "\n")
    return path, len(rows)


def write_geo_de406(src, out, v):
    rows = []
    # JD 625700 = -2999-12-... ; DE406 covers JD 625360.5 .. 2816848.5
    for s, jd in instants(625700.0, 2816000.0, 300):
        for b in BODIES:
            lon, lat, d = hand_geo_ecliptic(src, b, jd)
            rows.append("%s,%s,%.10f,%.10f,%.3f" % (b, s, lon, lat, d))
    path = os.path.join(out, "geo_ecl_de406.csv")
    with open(path, "w") as f:
        header(f, [
            "Geocentric APPARENT ecliptic coordinates of the Sun, Moon, Venus, Mars and Jupiter, -2999..+2999.",
            "Frame: true ecliptic and true equinox of date, with the LONG-TERM precession of Vondrak, Capitaine &",
            "  Wallace (2011, A&A 534, A22; erratum 2012 A&A 541, C1): R = Rx(eps_A + d_eps) . N . PB where",
            "  PB = eraLtpb(epoch) (long-term precession incl. ICRS frame bias), N = eraNumat(eps_A, d_psi, d_eps),",
            "  d_psi, d_eps = eraNut06a (IAU 2000A nutation, IAU 2006 adjusted, series evaluated as is at all epochs),",
            "  eps_A = angle between eraLtpecl (ecliptic pole) and eraLtpequ (equator pole) of the long-term model.",
            "Apparent = light time (iterated) + light deflection by the Sun only (eraLd) + annual aberration (eraAb,",
            "  relativistic, Earth's barycentric velocity). Deflection by Jupiter/Saturn is omitted (skyfield includes it;",
            "  it matters only within arcminutes of those planets).",
            "Ephemeris: JPL DE406 via PyPI package de406 read by jplephem.ephem.Ephemeris (legacy reader);",
            "  Earth = EMB - Moon_geo/(1+EMRAT); ephemeris time argument TDB = TT + eraDtdb.",
            "  Mars and Jupiter are the system barycentres.",
            "Columns: body, jd_tt (Julian date, TT, exactly the decimal given), lon_deg, lat_deg (degrees),",
            "  dist_km = light-time-corrected geometric distance |B(t - tau) - E(t)| in km.",
            "Instants: 300 TT instants JD 625700..2816000 (golden-ratio sequence, plus JD 2451545.0).",
            "Validation against skyfield+DE421 1900-2050: see tools/astro-reference/README.md.",
            "Source: " + version_line(v),
            "Command: " + command_line(),
        ])
        f.write("body,jd_tt,lon_deg,lat_deg,dist_km\n")
        f.write("\n".join(rows) + "\n")
    return path, len(rows)


def random_instants(jd_lo, jd_hi, n, rng):
    """n TT instants drawn uniformly from [jd_lo, jd_hi] by rng, rounded as fmt_jd, sorted."""
    return sorted((fmt_jd(x) for x in rng.uniform(jd_lo, jd_hi, n)), key=lambda p: p[1])


def write_geo_outer(kind, src, out, v):
    """geo_ecl_outer_de406.csv (hand pipeline on DE406, 400 random instants in
    JD 625700..2816000) or geo_ecl_outer_de421.csv (skyfield + DE421, 200 random
    instants in 1900-2050), Jupiter, Saturn, Uranus, Neptune."""
    rng = np.random.default_rng(OUTER_SEED)
    t406 = random_instants(625700.0, 2816000.0, 400, rng)
    t421 = random_instants(2415020.5, 2469807.5, 200, rng)
    rows = []
    for s, jd in (t406 if kind == "de406" else t421):
        for b in OUTER_BODIES:
            lon, lat, d = hand_geo_ecliptic(src, b, jd) if kind == "de406" else src.geo_ecliptic(b, jd)
            rows.append("%s,%s,%.10f,%.10f,%.3f" % (b, s, lon, lat, d))
    path = os.path.join(out, "geo_ecl_outer_%s.csv" % kind)
    if kind == "de406":
        what = [
            "Geocentric APPARENT ecliptic coordinates of Jupiter, Saturn, Uranus and Neptune, -2999..+2998,",
            "  computed exactly as geo_ecl_de406.csv (see its header and tools/astro-reference/README.md):",
            "  true ecliptic and equinox of date with the Vondrak et al. (2011) long-term precession and IAU",
            "  2000A/2006 nutation; light time, Sun deflection (eraLd), aberration (eraAb).",
            "Ephemeris: JPL DE406 via PyPI package de406 read by jplephem.ephem.Ephemeris; system barycentres.",
            "Instants: 400 TT instants drawn uniformly from JD 625700..2816000 by numpy",
            "  default_rng(%d) (then 200 for geo_ecl_outer_de421.csv from the same generator)," % OUTER_SEED,
            "  rounded to 1e-6 d: independent of the 4-day grid that tools/ephemeris-data/fit_de406.py fits.",
        ]
    else:
        what = [
            "Geocentric APPARENT ecliptic coordinates of Jupiter, Saturn, Uranus and Neptune, 1900-2050,",
            "  computed exactly as geo_ecl_de421.csv: skyfield earth.at(t).observe(body).apparent()",
            "  .frame_latlon(ecliptic_frame) (light time, deflection by the Sun, Jupiter, Saturn; aberration).",
            "Ephemeris: JPL DE421 (de421.bsp from skyfield-data); system barycentres.",
            "Instants: 200 TT instants drawn uniformly from JD 2415020.5..2469807.5 by numpy",
            "  default_rng(%d), after the 400 of geo_ecl_outer_de406.csv; rounded to 1e-6 d." % OUTER_SEED,
        ]
    with open(path, "w") as f:
        header(f, what + [
            "Columns: body, jd_tt (Julian date, TT, exactly the decimal given), lon_deg, lat_deg (degrees),",
            "  dist_km = light-time-corrected geometric distance |B(t - tau) - E(t)| in km.",
            "Source: " + version_line(v),
            "Command: " + command_line(),
        ])
        f.write("body,jd_tt,lon_deg,lat_deg,dist_km\n")
        f.write("\n".join(rows) + "\n")
    return path, len(rows)


SITES = [
    # name, lat (deg, +N), lon (deg, +E), height (m above WGS84 ellipsoid)
    ("Goseck", 51.198, 11.865, 160.0),
    ("Stonehenge", 51.1789, -1.8262, 100.0),
    ("Newgrange", 53.6947, -6.4755, 60.0),
    ("Giza", 29.9792, 31.1342, 60.0),
    ("Tromso 69N", 69.0, 18.95, 10.0),
    ("Equator", 0.0, -78.4553, 2800.0),
    ("Mauna Kea", 19.8207, -155.4681, 4205.0),
    ("Chankillo", -9.5596, -78.2355, 260.0),
    ("Sutherland", -32.3794, 20.8107, 1798.0),
    ("McMurdo", -77.85, 166.67, 10.0),
]


def write_topo(sky, out, v):
    rows = []
    ts = sky.ts
    # 4 UT1 instants per site, 1900-01-01 .. 2025-12-31, each for all 5 bodies
    jd_lo, jd_hi = 2415020.5, 2461040.5
    k = 0
    for name, lat, lon, h in SITES:
        obs = sky.earth + wgs84.latlon(lat, lon, elevation_m=h)
        for _ in range(4):
            u = (0.5 + k * GOLDEN) % 1.0
            k += 1
            s_ut1, jd_ut1 = fmt_jd(jd_lo + u * (jd_hi - jd_lo))
            t = ts.ut1_jd(jd_ut1)
            for b in BODIES:
                alt, az, _ = obs.at(t).observe(sky.eph[SKYFIELD_NAME[b]]).apparent().altaz()
                rows.append("%s,%.4f,%.4f,%.1f,%s,%.10f,%.8f,%.8f" % (
                    b, lat, lon, h, s_ut1, t.tt, az.degrees % 360.0, alt.degrees))
    path = os.path.join(out, "topo_altaz_de421.csv")
    with open(path, "w") as f:
        header(f, [
            "Topocentric apparent azimuth and AIRLESS altitude (no refraction) of the Sun, Moon, Venus, Mars, Jupiter.",
            "Azimuth from true north through east, [0, 360); altitude above the plane normal to the WGS84",
            "  ellipsoid normal (geodetic horizon); degrees. Polar motion off (skyfield default: no table).",
            "Method: skyfield (earth + wgs84.latlon(lat, lon, elevation_m=height)).at(t).observe(body).apparent().altaz()",
            "  = light time, deflection (Sun, Jupiter, Saturn, Earth), aberration incl. diurnal, IAU 2006/2000A",
            "  precession-nutation, Earth rotation from UT1 (ERA-based GAST).",
            "Ephemeris: JPL DE421 (de421.bsp from skyfield-data); Mars, Jupiter = system barycentres.",
            "Time: the instant was chosen as jd_ut1 (UT1, rounded to 1e-6 d; t = ts.ut1_jd(jd_ut1)); jd_tt is the TT",
            "  skyfield derived from it with its built-in Delta T (iers.npz daily table from 1973, Table S15.2020",
            "  splines before): Delta T = (jd_tt - jd_ut1) * 86400 s. Feed BOTH to a test to avoid Delta T",
            "  model differences (jd_tt for the ephemeris, jd_ut1 for Earth rotation).",
            "Sites: lat_deg (+N), lon_deg (+E), height_m (above the WGS84 ellipsoid): " + "; ".join(
                "%s %.4f %.4f %.0f" % s for s in SITES),
            "Source: " + version_line(v),
            "Command: " + command_line(),
        ])
        f.write("body,lat_deg,lon_deg,height_m,jd_ut1,jd_tt,azimuth_deg,altitude_deg\n")
        f.write("\n".join(rows) + "\n")
    return path, len(rows)


def s15_raw(year, table):
    """Unmodified Table S15.2020 spline (Morrison et al. 2021) at `year`."""
    x0s, x1s = table[0], table[1]
    if year < x0s[0] or year > x1s[-1]:
        return None
    i = int(np.searchsorted(x1s, year))
    i = min(i, len(x0s) - 1)
    x0, x1, a3, a2, a1, a0 = table[:, i]
    t = (year - x0) / (x1 - x0)
    return ((a3 * t + a2) * t + a1) * t + a0


def write_delta_t(sky, out, v):
    import skyfield
    from skyfield.functions import load_bundled_npy
    s15 = load_bundled_npy("delta_t.npz")["Table-S15.2020.txt"]
    tt_tab = sky.ts.delta_t_table[0]
    iers_lo = (tt_tab[0] - 1721045.0) / 365.25
    iers_hi = (tt_tab[-1] - 1721045.0) / 365.25
    s15_lo = float(s15[0, 0])
    years = list(range(-4000, 2001, 100)) + [1950, 1975, 1990, 2005, 2010, 2015, 2020, 2024, 2025]
    years = sorted(set(years))
    rows = []
    for y in years:
        jd = 1721045.0 + 365.25 * y
        dt = float(sky.ts.delta_t_function(jd))
        if y < s15_lo - 800.0:
            seg = "smh2016_parabola"
        elif y < s15_lo:
            seg = "skyfield_patch"
        elif y < iers_lo:
            seg = "table_s15_2020"
        elif y <= iers_hi:
            seg = "iers_daily"
        else:
            seg = "skyfield_patch_future"
        raw = s15_raw(float(y), s15)
        sig = ""
        if -1000 <= y <= 1200:
            sig = "%.1f" % (0.8 * ((y - 1820.0) / 100.0) ** 2)
        rows.append("%d,%.3f,,%.2f,%s,%s,%s" % (
            y, dt, jd, seg, "" if raw is None else "%.3f" % raw, sig))
    path = os.path.join(out, "delta_t_reference.csv")
    with open(path, "w") as f:
        header(f, [
            "Delta T = TT - UT1 in seconds, as skyfield computes it (ts = Loader(...).timescale(builtin=True)).",
            "year: Julian epoch (TT); the instant is jd_tt = 1721045.0 + 365.25*year (skyfield's J scale;",
            "  year 2000 = JD 2451545.0). Astronomical year numbering (0 = 1 BCE).",
            "delta_t_s = ts.delta_t_function(jd_tt). Segments (column segment):",
            "  table_s15_2020  : spline of Table S15.2020 (Morrison, Stephenson, Hohenkerk & Zawilski 2021,",
            "                    Proc. R. Soc. A 477: 20200776, addendum to Stephenson, Morrison & Hohenkerk 2016,",
            "                    Proc. R. Soc. A 472: 20160404), shipped as skyfield/data/delta_t.npz",
            "                    ['Table-S15.2020.txt'], -720.0 .. 2019.0; skyfield truncates it where its daily",
            "                    IERS table starts (1973.0) and adjusts the linear term of the last segment used",
            "                    for continuity;",
            "  iers_daily      : skyfield/data/iers.npz daily UT1 table (IERS finals2000A), 1973.0 .. %.2f;" % iers_hi,
            "  skyfield_patch  : -1520 .. -720: skyfield's own cubic Hermite patch joining the S15 spline to",
            "                    the long-term parabola (not in the papers);",
            "  smh2016_parabola: before -1520 (and after skyfield's future patch): SMH 2016 long-term parabola",
            "                    Delta T = -320 + 32.5*((year - 1825)/100)^2 s.",
            "s15_2020_s: the unmodified Table S15.2020 spline at the same year (-720..2019), for implementers.",
            "sigma_s: EMPTY. No machine-readable 1-sigma for the SMH 2016 / 2021 splines was found (skyfield ships",
            "  none); no number is invented here.",
            "sigma_ms2004_s: Morrison & Stephenson (2004, J. Hist. Astron. 35, 327) standard error",
            "  sigma = 0.8*((year - 1820)/100)^2 s, stated valid -1000..+1200 (as quoted by F. Espenak, NASA",
            "  eclipse web site); empty outside. It belongs to the 2004 Delta T solution, not to SMH 2016.",
            "Source: " + version_line(v),
            "Command: " + command_line(),
        ])
        f.write("year,delta_t_s,sigma_s,jd_tt,segment,s15_2020_s,sigma_ms2004_s\n")
        f.write("\n".join(rows) + "\n")
    return path, len(rows)


# ----------------------------------------------------------------------------
# Validation
# ----------------------------------------------------------------------------

def ang_sep_arcsec(lon1, lat1, lon2, lat2):
    l1, b1, l2, b2 = map(math.radians, (lon1, lat1, lon2, lat2))
    return math.degrees(erfa.seps(l1, b1, l2, b2)) * 3600.0


def validate(sky, de406src, de421src, n=12):
    """Compare the hand pipeline (DE406 and DE421) with skyfield+DE421 at n
    instants in 1900-2050.  Returns printable lines."""
    lines = []
    inst = [fmt_jd(2415020.5 + (k + 0.5) / n * (2469807.5 - 2415020.5)) for k in range(n)]
    stats = {}
    for b in BODIES:
        for key in ("406", "421", "406nodefl"):
            stats[(b, key)] = []
    lines.append("body    jd_tt            sep406\"   dlon406\"  dlat406\"  ddist406km  sep421hand\"")
    for s, jd in inst:
        for b in BODIES:
            L, B, D = sky.geo_ecliptic(b, jd)
            l6, b6, d6 = hand_geo_ecliptic(de406src, b, jd)
            l1, b1, d1 = hand_geo_ecliptic(de421src, b, jd)
            l0, b0, _ = hand_geo_ecliptic(de406src, b, jd, deflection=False)
            s6 = ang_sep_arcsec(L, B, l6, b6)
            s1 = ang_sep_arcsec(L, B, l1, b1)
            s0 = ang_sep_arcsec(L, B, l0, b0)
            dl = ((l6 - L + 180.0) % 360.0 - 180.0) * 3600.0
            stats[(b, "406")].append(s6)
            stats[(b, "421")].append(s1)
            stats[(b, "406nodefl")].append(s0)
            lines.append("%-7s %s  %8.4f  %8.4f  %8.4f  %10.3f  %8.4f" % (
                b, s, s6, dl, (b6 - B) * 3600.0, d6 - D, s1))
    lines.append("")
    lines.append("max angular separation from skyfield+DE421 (arcsec) over the %d instants:" % n)
    lines.append("body     DE406-hand  DE421-hand  DE406-hand-without-Sun-deflection")
    for b in BODIES:
        lines.append("%-8s %10.4f  %10.4f  %10.4f" % (
            b, max(stats[(b, "406")]), max(stats[(b, "421")]), max(stats[(b, "406nodefl")])))
    return lines


def obliquity_check():
    lines = ["long-term eps_A minus IAU 2006 eps_A (eraObl06), arcsec:"]
    for y in (-3000, -2000, -1000, 0, 1000, 1900, 2000, 2100, 3000):
        jd = J2000 + (y - 2000) * 365.25
        e_ltp = long_term_mean_obliquity(erfa.epj(jd, 0.0))
        e_06 = erfa.obl06(jd, 0.0)
        lines.append("  %5d  %+10.4f   (eps_A = %.6f deg)" % (
            y, math.degrees(e_ltp - e_06) * 3600.0, math.degrees(e_ltp)))
    return lines


def precession_sensitivity(src):
    """How much the precession model matters: Sun apparent ecliptic longitude and
    latitude with the IAU 2006 model (eraPnm06a + eraObl06, extrapolated) minus
    the long-term model used for geo_ecl_de406.csv."""
    lines = ["Sun apparent lon/lat: IAU 2006 (eraPnm06a, eraObl06) minus long-term model, arcsec:"]
    for y in (-2999, -2000, -1000, 0, 1000, 1900, 2000, 2999):
        jd = J2000 + (y - 2000) * 365.25
        l, b, _ = hand_geo_ecliptic(src, "sun", jd)
        # rebuild the same apparent GCRS direction, rotate with IAU 2006 instead
        r_ltp = icrs_to_true_ecliptic_matrix(jd)
        dpsi, deps = erfa.nut06a(jd, 0.0)
        r06 = erfa.rx(erfa.obl06(jd, 0.0) + deps, erfa.pnm06a(jd, 0.0))
        lr, br = math.radians(l), math.radians(b)
        w = np.array([math.cos(br) * math.cos(lr), math.cos(br) * math.sin(lr), math.sin(br)])
        u = r_ltp.T @ w
        w6 = r06 @ u
        l6 = math.degrees(math.atan2(w6[1], w6[0])) % 360.0
        b6 = math.degrees(math.asin(w6[2]))
        lines.append("  %5d  dlon %+10.3f  dlat %+8.3f" % (
            y, ((l6 - l + 180) % 360 - 180) * 3600, (b6 - b) * 3600))
    return lines


def sun_latitude_check(out):
    """|ecliptic latitude of the Sun| in geo_ecl_de406.csv by epoch range: a
    consistency check of the long-term ecliptic against DE406's orbit of the
    Earth-Moon barycentre (the Sun's latitude seen from the Earth is the
    reflex of the Moon's pull, |beta| < ~1 arcsec, if the frame is right)."""
    path = os.path.join(out, "geo_ecl_de406.csv")
    if not os.path.exists(path):
        return []
    rows = [ln.split(",") for ln in open(path) if ln.startswith("sun,")]
    lines = ["max |Sun ecliptic latitude| in geo_ecl_de406.csv, arcsec:"]
    for lo, hi in ((625000, 1100000), (1100000, 1600000), (1600000, 2100000),
                   (2100000, 2600000), (2600000, 2817000)):
        sel = [abs(float(r[3])) * 3600 for r in rows if lo <= float(r[1]) < hi]
        if sel:
            lines.append("  JD %7d..%7d  n=%3d  max %.3f" % (lo, hi, len(sel), max(sel)))
    return lines


def pyephem_topo_check(out):
    """Gross-error check of topo_altaz_de421.csv against PyEphem (independent
    code, VSOP87/ELP theories, its own Delta T; the row's jd_ut1 is given to
    PyEphem as UTC, so up to ~1 s of time offset and PyEphem's Delta T differ)."""
    try:
        import ephem
    except ImportError:
        return ["(PyEphem not installed: topo cross-check skipped)"]
    path = os.path.join(out, "topo_altaz_de421.csv")
    cls = {"sun": ephem.Sun, "moon": ephem.Moon, "venus": ephem.Venus,
           "mars": ephem.Mars, "jupiter": ephem.Jupiter}
    worst = {}
    worst_modern = {}
    for ln in open(path):
        if ln.startswith("#") or ln.startswith("body"):
            continue
        b, lat, lon, h, jut1, jtt, az, alt = ln.strip().split(",")
        o = ephem.Observer()
        o.lat, o.lon, o.elevation = math.radians(float(lat)), math.radians(float(lon)), float(h)
        o.pressure = 0.0
        o.date = ephem.Date(float(jut1) - 2415020.0)
        x = cls[b](o)
        sep = math.degrees(erfa.seps(math.radians(float(az)), math.radians(float(alt)),
                                     float(x.az), float(x.alt))) * 3600.0
        worst[b] = max(worst.get(b, 0.0), sep)
        if float(jut1) > 2441683.5:  # 1973
            worst_modern[b] = max(worst_modern.get(b, 0.0), sep)
    lines = ["topo_altaz_de421.csv vs PyEphem %s, max separation on the sky (arcsec):" % ephem.__version__]
    for b in BODIES:
        lines.append("  %-8s all rows %8.1f   rows >= 1973 %8.1f" % (b, worst[b], worst_modern.get(b, 0.0)))
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=DEFAULT_OUT, help="output directory")
    ap.add_argument("--validate-only", action="store_true")
    ap.add_argument("--outer-only", action="store_true",
                    help="write only geo_ecl_outer_de406.csv and geo_ecl_outer_de421.csv")
    args = ap.parse_args()
    v = versions()
    sky = Sky()
    d406 = DE406Source()
    d421 = DE421Source(os.path.join(sky.path, "de421.bsp"))
    print(version_line(v))
    if args.outer_only:
        os.makedirs(args.out, exist_ok=True)
        for kind, src in (("de406", d406), ("de421", sky)):
            path, n = write_geo_outer(kind, src, args.out, v)
            print("wrote %s (%d rows)" % (os.path.relpath(path, REPO), n))
        return
    if not args.validate_only:
        os.makedirs(args.out, exist_ok=True)
        for fn in (lambda: write_geo_de421(sky, args.out, v),
                   lambda: write_geo_de406(d406, args.out, v),
                   lambda: write_geo_outer("de406", d406, args.out, v),
                   lambda: write_geo_outer("de421", sky, args.out, v),
                   lambda: write_topo(sky, args.out, v),
                   lambda: write_delta_t(sky, args.out, v)):
            path, n = fn()
            print("wrote %s (%d rows)" % (os.path.relpath(path, REPO), n))
    print()
    print("\n".join(obliquity_check()))
    print()
    print("\n".join(precession_sensitivity(d406)))
    print()
    print("\n".join(sun_latitude_check(args.out)))
    print()
    print("\n".join(pyephem_topo_check(args.out)))
    print()
    print("\n".join(validate(sky, d406, d421)))


if __name__ == "__main__":
    main()
