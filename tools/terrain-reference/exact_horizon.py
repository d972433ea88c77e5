#!/usr/bin/env python3
"""Exact horizons of synthetic elevation models, the reference for scenery3d's terrain profile.

Independent of the Rust code: points along each azimuth are geodesics on the WGS 84 ellipsoid
(geographiclib, Karney 2013), positions are exact ECEF vectors, the line of sight is a circular
arc of radius R_alpha / k in the vertical plane (R_alpha: Euler's radius of curvature of the
normal section at the observer), so the apparent altitude of a point is the chord's elevation
in the observer's local ENU frame plus asin(chord / (2 rho)). Heights above sea level are
used as heights above the ellipsoid (the synthetic models have no geoid).

The synthetic DEMs are four 3-arc-second SRTM tiles N45E006, N45E007, N46E006, N46E007 (the
observer stands near their common corner, so rays cross tile seams). Global grid indices i
(rows from 45 N northwards) and j (columns from 6 E eastwards), 0 ... 2400, with
lat = 45 + i/1200, lon = 6 + j/1200, and h(i, j) = floor(f(lat, lon) + 0.5) for the formulas
f below (metres), with local metres x = (lon - 7.03) * 111320 * cos(46.02 deg),
y = (lat - 46.02) * 111320:

  plane:  f = 0                                                       eye 100 m
  cone:   f = 200 + 1500 * max(0, 1 - hypot(x - 5000, y - 14000) / 6000)    eye 400 m
  ridges: f = max(800 * max(0, 1 - |x - 25000| / 2000),
                  600 * max(0, 1 - |y + 30000| / 3000))              eye 50 m

Observer at 46.02 N, 7.03 E; radius 60 km; k = 0.13. Between grid nodes the height is
bilinear (this script's own interpolation of the integer grid). Along each geodesic points
every 10 m, then every 0.25 m within 20 m of the best one.

Output CSV (crates/analysis/tests/data/terrain/exact_horizon.csv):
  case, azimuth_deg, altitude_deg, distance_m
Run: /tmp/astrovenv/bin/python tools/terrain-reference/exact_horizon.py > crates/analysis/tests/data/terrain/exact_horizon.csv
"""
import math
import sys

import numpy as np
from geographiclib.geodesic import Geodesic

A = 6378137.0
F = 1 / 298.257223563
E2 = F * (2 - F)
LAT0, LON0 = 46.02, 7.03
RADIUS = 60000.0
K = 0.13
EYES = {"plane": 100.0, "cone": 400.0, "ridges": 50.0}
COS0 = math.cos(math.radians(46.02))


def f_plane(lat, lon):
    return np.zeros_like(lat)


def f_cone(lat, lon):
    x = (lon - 7.03) * 111320.0 * COS0
    y = (lat - 46.02) * 111320.0
    return 200.0 + 1500.0 * np.maximum(0.0, 1.0 - np.hypot(x - 5000.0, y - 14000.0) / 6000.0)


def f_ridges(lat, lon):
    x = (lon - 7.03) * 111320.0 * COS0
    y = (lat - 46.02) * 111320.0
    return np.maximum(800.0 * np.maximum(0.0, 1.0 - np.abs(x - 25000.0) / 2000.0),
                      600.0 * np.maximum(0.0, 1.0 - np.abs(y + 30000.0) / 3000.0))


CASES = {"plane": f_plane, "cone": f_cone, "ridges": f_ridges}


def grid(f):
    i = np.arange(2401, dtype=np.float64)
    lat = 45.0 + i / 1200.0
    lon = 6.0 + i / 1200.0
    la, lo = np.meshgrid(lat, lon, indexing="ij")
    return np.floor(f(la, lo) + 0.5)


def bilinear(g, lat, lon):
    fi = (lat - 45.0) * 1200.0
    fj = (lon - 6.0) * 1200.0
    i = np.clip(np.floor(fi).astype(int), 0, 2399)
    j = np.clip(np.floor(fj).astype(int), 0, 2399)
    u, v = fi - i, fj - j
    return (g[i, j] * (1 - u) * (1 - v) + g[i + 1, j] * u * (1 - v)
            + g[i, j + 1] * (1 - u) * v + g[i + 1, j + 1] * u * v)


def ecef(lat, lon, h):
    la, lo = np.radians(lat), np.radians(lon)
    n = A / np.sqrt(1 - E2 * np.sin(la) ** 2)
    return np.stack([(n + h) * np.cos(la) * np.cos(lo), (n + h) * np.cos(la) * np.sin(lo),
                     (n * (1 - E2) + h) * np.sin(la)], axis=-1)


def apparent_alt(lat, lon, h, h0, az):
    p0 = ecef(np.array(LAT0), np.array(LON0), np.array(h0))
    la, lo = math.radians(LAT0), math.radians(LON0)
    e = np.array([-math.sin(lo), math.cos(lo), 0.0])
    nn = np.array([-math.sin(la) * math.cos(lo), -math.sin(la) * math.sin(lo), math.cos(la)])
    u = np.array([math.cos(la) * math.cos(lo), math.cos(la) * math.sin(lo), math.sin(la)])
    c = ecef(lat, lon, h) - p0
    up = c @ u
    horiz = np.hypot(c @ e, c @ nn)
    beta = np.arctan2(up, horiz)
    w = math.sqrt(1 - E2 * math.sin(la) ** 2)
    m, n = A * (1 - E2) / w ** 3, A / w
    a = math.radians(az)
    r_alpha = 1.0 / (math.cos(a) ** 2 / m + math.sin(a) ** 2 / n)
    chord = np.linalg.norm(c, axis=-1)
    return beta + np.arcsin(chord * K / (2 * r_alpha)) if K != 0 else beta


def positions(line, s):
    pts = [line.Position(float(x), Geodesic.STANDARD) for x in s]
    return np.array([p["lat2"] for p in pts]), np.array([p["lon2"] for p in pts])


def main():
    geod = Geodesic.WGS84
    grids = {name: grid(f) for name, f in CASES.items()}
    azimuths = [5.0 * k for k in range(72)] + [19.65, 19.75, 90.05, 179.95, 270.0]
    s = np.arange(10.0, RADIUS + 1e-6, 10.0)
    w = sys.stdout
    w.write("case,azimuth_deg,altitude_deg,distance_m\n")
    rows = []
    for az in sorted(set(azimuths)):
        line = geod.Line(LAT0, LON0, az)
        lat, lon = positions(line, s)
        for name, g in grids.items():
            h = bilinear(g, lat, lon)
            alt = apparent_alt(lat, lon, h, EYES[name], az)
            b = int(np.argmax(alt))
            fine = np.arange(max(s[b] - 20.0, 1.0), min(s[b] + 20.0, RADIUS) + 1e-9, 0.25)
            flat, flon = positions(line, fine)
            falt = apparent_alt(flat, flon, bilinear(g, flat, flon), EYES[name], az)
            fb = int(np.argmax(falt))
            best, dist = (falt[fb], fine[fb]) if falt[fb] > alt[b] else (alt[b], s[b])
            rows.append((name, az, math.degrees(best), dist))
    for name, az, alt, dist in sorted(rows):
        w.write(f"{name},{az:.2f},{alt:.6f},{dist:.1f}\n")


if __name__ == "__main__":
    main()
