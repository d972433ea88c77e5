#!/usr/bin/env python3
"""Reference horizon lines of Stellarium's polygonal landscapes, for crates/scene/tests/landscape.rs.

An independent implementation (numpy, written apart from the Rust code) of what Stellarium draws
for a polygonal_horizon_list (Landscape.cpp createPolygonalHorizon): the points in file order,
closed, joined by great circles (each the shorter way round in azimuth); the horizon at an
azimuth is the highest edge above it (the ground region reaches up to it). The great-circle
altitude uses the classical formula
    tan h = (tan h1 sin(a2 - a) + tan h2 sin(a - a1)) / sin(a2 - a1).
Writes <name>_horizon_ref.csv (azimuth_deg,altitude_deg; 3600 samples at 0.1 deg) beside the
landscape folders.
"""
import math
import os
import sys

import numpy as np

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "../../crates/scene/tests/data/landscapes")


def read_list(path, rotate):
    pts = []
    for line in open(path, encoding="utf-8"):
        s = line.split("#")[0].split(";")[0].replace(",", " ").split()
        if len(s) < 2:
            continue
        a, h = float(s[0]) + rotate, float(s[1])
        p = (a % 360.0, h)
        if pts and pts[-1] == p:
            continue
        pts.append(p)
    return pts


def envelope(pts, n=3600):
    az = np.arange(n) * 360.0 / n
    best = np.full(n, -np.inf)
    for i in range(len(pts)):
        (a1, h1), (a2, h2) = pts[i], pts[(i + 1) % len(pts)]
        d = (a2 - a1) % 360.0
        if d > 180.0:
            d -= 360.0
        if d < 0:
            a1, h1, a2, h2, d = a2, h2, a1, h1, -d
        if d == 0:
            k = np.isclose(az, a1)
            best[k] = np.maximum(best[k], max(h1, h2))
            continue
        rel = (az - a1) % 360.0
        inside = rel <= d + 1e-9
        t1, t2 = math.tan(math.radians(h1)), math.tan(math.radians(h2))
        r = np.radians(rel[inside])
        tanh = (t1 * np.sin(math.radians(d) - r) + t2 * np.sin(r)) / math.sin(math.radians(d))
        best[inside] = np.maximum(best[inside], np.degrees(np.arctan(tanh)))
    return az, best


for name, listfile, rot in [("geneva", "horizon_Geneve.txt", 0.0), ("zero", "zero_horizon.txt", 0.00001)]:
    az, alt = envelope(read_list(os.path.join(root, name, listfile), rot))
    assert np.all(np.isfinite(alt)), name
    with open(os.path.join(root, f"{name}_horizon_ref.csv"), "w") as f:
        f.write("azimuth_deg,altitude_deg\n")
        for a, h in zip(az, alt):
            f.write(f"{a:.1f},{h:.9f}\n")
    print(name, "max", alt.max(), "at", az[alt.argmax()])
