#!/usr/bin/env python3
"""Write crates/astro/tests/data/ridge_rise_skyfield.csv: sunrise and sunset over synthetic
ridges at Goseck (51.19822 N, 11.86464 E, 160 m) from skyfield and JPL DE421, independent of
the Rust code. The event: the Sun's upper limb at the ridge's apparent altitude H(az) toward
the Sun's azimuth. The limb's apparent altitude: skyfield's airless altitude of the centre plus
the topocentric semidiameter asin(695 700 km / distance), refracted at the limb's own altitude
with skyfield.earthlib.refract (Bennett's formula, 10 °C, 1010 hPa). Ridges:
  flat2  H = 2°                          (a ridge of constant height all round)
  slope  H = 2.5° + 0.05° × (az − 90°)   (rising toward the south)
  flat5  H = 5°
Run from the repository root:  /tmp/astrovenv/bin/python tools/horizon-reference/make_ridge_rise.py
"""
import math
import os

from skyfield.api import Loader, wgs84
from skyfield.earthlib import refract
from skyfield_data import get_skyfield_data_path

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(REPO, "crates", "astro", "tests", "data", "ridge_rise_skyfield.csv")
R_SUN_KM = 695700.0

load = Loader(get_skyfield_data_path())
ts = load.timescale(builtin=True)
eph = load("de421.bsp")
site = eph["earth"] + wgs84.latlon(51.19822, 11.86464, elevation_m=160.0)
sun = eph["sun"]

RIDGES = {
    "flat2": lambda az: 2.0,
    "slope": lambda az: 2.5 + 0.05 * (az - 90.0),
    "flat5": lambda az: 5.0,
}


def over(jd_ut, ridge):
    t = ts.ut1_jd(jd_ut)
    app = site.at(t).observe(sun).apparent()
    alt, az, dist = app.altaz()
    s = math.degrees(math.asin(R_SUN_KM / dist.km))
    limb = float(refract(alt.degrees + s, 10.0, 1010.0))
    return limb - RIDGES[ridge](az.degrees), az.degrees, limb


def brent(f, a, b, tol=1e-8):
    fa, fb = f(a), f(b)
    assert (fa < 0) != (fb < 0)
    for _ in range(200):
        m = 0.5 * (a + b)
        fm = f(m)
        if (fm < 0) == (fa < 0):
            a, fa = m, fm
        else:
            b, fb = m, fm
        if b - a < tol:
            break
    return 0.5 * (a + b)


rows = []
for date_jd in (2461119.5, 2461212.5, 2461395.5):  # 2026-03-20, 2026-06-21, 2026-12-21 0h UT1
    for ridge in RIDGES:
        step = 2.0 / 1440.0
        t = date_jd
        prev = over(t, ridge)[0]
        while t < date_jd + 1.0:
            t2 = t + step
            cur = over(t2, ridge)[0]
            if (prev < 0) != (cur < 0):
                x = brent(lambda j: over(j, ridge)[0], t, t2)
                _, az, alt = over(x, ridge)
                rows.append((ridge, "horizon_rise" if prev < 0 else "horizon_set", x, az, alt))
            t, prev = t2, cur

with open(OUT, "w") as f:
    f.write("# Sunrise and sunset over synthetic ridges at Goseck (51.19822 N, 11.86464 E, 160 m):\n")
    f.write("# skyfield %s, DE421; written by tools/horizon-reference/make_ridge_rise.py\n" % __import__("skyfield").__version__)
    f.write("# ridge,kind,jd_ut1,azimuth_deg,limb_apparent_altitude_deg\n")
    for r in rows:
        f.write("%s,%s,%.8f,%.5f,%.5f\n" % r)
print(len(rows), "events ->", OUT)
