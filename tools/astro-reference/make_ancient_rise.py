#!/usr/bin/env python3
"""Write rise_ancient_de406.csv: rise and set of the Sun and the Moon at ancient dates
(-2900 .. -500) from JPL DE406 through the hand topocentric pipeline of
make_earth_rotation.py (long-term CIO-based Earth rotation, airless geodetic horizon).

Run from the repository root:
    python tools/astro-reference/make_ancient_rise.py
--cache FILE.npz reuses make_earth_rotation.py's daily CIP grid (development only; the
output does not depend on it).  Versions: tools/astro-reference/requirements.txt.
"""

import argparse
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_earth_rotation as mer  # noqa: E402
from skyfield import almanac  # noqa: E402
from skyfield.api import wgs84  # noqa: E402

mr = mer.mr
REPO = mr.REPO
DEFAULT_OUT = mr.DEFAULT_OUT
DAY_S = mr.DAY_S
fmt_jd = mr.fmt_jd
header = mr.header

SEED = 20261217                    # numpy default_rng seed: sites, then days, then 2026 days
# Radii as in the Rust crate (crates/astro/src/ephem.rs, Body::radius_km): the Sun's is the
# IAU 2015 B3 nominal 695 700 km, the Moon's 1737.4 km.
RADIUS_KM = {"sun": 695700.0, "moon": 1737.4}
R_SUN_ALT = 696000.0               # the brief's value: only its effect is reported
N_SITES = 4
N_DAYS = 20
N_MODERN = 6
SCAN_STEP = 10.0 / 1440.0          # 10 minutes
CHECK_STEP = 1.0 / 1440.0          # 1 minute (second method)
SPAN = 1.5                         # days searched after 0h UT1
XTOL = 1e-9                        # days (86 us) for Brent and bisection
KINDS = ("rise", "set")
BODIES = ("sun", "moon")


def command_line():
    args, skip = [], False
    for a in sys.argv[1:]:
        if skip:
            skip = False
        elif a == "--cache":
            skip = True
        elif not a.startswith("--cache="):
            args.append(a)
    return "python tools/astro-reference/make_ancient_rise.py" + "".join(" " + a for a in args)


def brentq(f, a, b, fa, fb, xtol=XTOL, rtol=4.0 * 2.220446049250313e-16, maxiter=200):
    """Brent's method (a port of scipy.optimize.brentq, scipy/optimize/Zeros/brentq.c);
    fa, fb of opposite signs.  Returns (root, number of evaluations)."""
    xpre, xcur, fpre, fcur = a, b, fa, fb
    xblk, fblk, spre, scur = 0.0, 0.0, 0.0, 0.0
    if fpre == 0.0:
        return xpre, 0
    if fcur == 0.0:
        return xcur, 0
    n = 0
    for _ in range(maxiter):
        if fpre != 0.0 and fcur != 0.0 and (fpre < 0.0) != (fcur < 0.0):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2.0
        sbis = (xblk - xcur) / 2.0
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur, n
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2.0 * abs(stry) < min(abs(spre), 3.0 * abs(sbis) - delta):
                spre, scur = scur, stry
            else:
                spre, scur = sbis, sbis
        else:
            spre, scur = sbis, sbis
        xpre, fpre = xcur, fcur
        if abs(scur) > delta:
            xcur += scur
        else:
            xcur += delta if sbis > 0 else -delta
        fcur = f(xcur)
        n += 1
    raise RuntimeError("brentq did not converge")


class Limb:
    """Airless topocentric altitude of the upper limb, degrees, as a function of UT1:
    h_centre + asin(R / d), with ΔT fixed (TT = UT1 + dt_s)."""

    def __init__(self, src, cio, body, lat, lon, h, radius_km=None, diurnal=True):
        self.src, self.cio, self.body = src, cio, body
        self.lat, self.lon, self.h = lat, lon, h
        self.r = RADIUS_KM[body] if radius_km is None else radius_km
        self.diurnal = diurnal
        self.n = 0

    def full(self, t, dt_s):
        self.n += 1
        az, alt, d = mer.hand_topo_altaz(self.src, self.body, self.lat, self.lon, self.h,
                                         t, t + dt_s / DAY_S, self.cio,
                                         diurnal=self.diurnal, with_distance=True)
        return az, alt + math.degrees(math.asin(self.r / d)), alt, d

    def __call__(self, t, dt_s):
        return self.full(t, dt_s)[1]


def crossing(kind, g0, g1):
    return (g0 < 0.0 <= g1) if kind == "rise" else (g0 >= 0.0 > g1)


def scan(limb, t0, dt_s, step, span=SPAN):
    n = int(round(span / step))
    ts = [t0 + k * step for k in range(n + 1)]
    return ts, [limb(t, dt_s) for t in ts]


def first_bracket(kind, ts, gs):
    for k in range(len(ts) - 1):
        if crossing(kind, gs[k], gs[k + 1]):
            return k
    return None


def solve(limb, kind, t0, dt_s, grid=None):
    """First `kind` event after t0 with a fixed ΔT: 10-minute scan, then Brent.
    Returns the root (UT1 JD) or None."""
    ts, gs = grid if grid is not None else scan(limb, t0, dt_s, SCAN_STEP)
    k = first_bracket(kind, ts, gs)
    if k is None:
        return None
    root, _ = brentq(lambda t: limb(t, dt_s), ts[k], ts[k + 1], gs[k], gs[k + 1])
    return root


def bisect(limb, kind, t0, dt_s, ts, gs):
    """Second method: the first bracket of the 1-minute grid, then plain bisection."""
    k = first_bracket(kind, ts, gs)
    if k is None:
        return None
    a, b, ga = ts[k], ts[k + 1], gs[k]
    while b - a > XTOL:
        m = 0.5 * (a + b)
        gm = limb(m, dt_s)
        if (gm < 0.0) == (ga < 0.0):
            a, ga = m, gm
        else:
            b = m
    return 0.5 * (a + b)


def sky_dt(ts, jd_ut1):
    """skyfield's built-in ΔT (s) at a UT1 instant."""
    t = ts.ut1_jd(jd_ut1)
    return (t.whole - jd_ut1 + t.tt_fraction) * DAY_S


def fmt_dt(x):
    s = "%.3f" % x
    return s, float(s)


def event_with_dt(sky, limb, kind, t0):
    """Fixed point: ΔT (3 decimals) = skyfield's ΔT at the event found with that fixed ΔT."""
    s_dt, dt = fmt_dt(sky_dt(sky.ts, t0))
    for _ in range(6):
        root = solve(limb, kind, t0, dt)
        if root is None:
            return None
        s_new, dt_new = fmt_dt(sky_dt(sky.ts, root))
        if s_new == s_dt:
            return root, s_dt, dt
        s_dt, dt = s_new, dt_new
    raise RuntimeError("Delta T iteration did not settle")


def cases():
    rng = np.random.default_rng(SEED)
    sites = []
    for _ in range(N_SITES):
        lat = round(float(rng.uniform(-55.0, 55.0)), 4)
        lon = round(float(rng.uniform(-180.0, 180.0)), 4)
        h = float(round(float(rng.uniform(0.0, 2000.0))))
        sites.append((lat, lon, h))
    lo, hi = mer.year_jd(-2900), mer.year_jd(-500)        # 661820.0 .. 1538420.0
    days = []
    for i in range(N_DAYS):
        while True:
            d0 = math.floor(float(rng.uniform(lo, hi)) - 0.5) + 0.5     # 0h UT1
            if lo <= d0 and d0 + SPAN <= hi:
                break
        days.append((fmt_jd(d0), sites[i % N_SITES]))
    days.sort(key=lambda x: x[0][1])
    # modern check: days of 2026 (UT1 0h), sites in turn
    j2026 = 2461041.5                                      # 2026-01-01 0h
    modern = []
    for i in range(N_MODERN):
        d0 = j2026 + math.floor(float(rng.uniform(0.0, 364.0)))
        modern.append((fmt_jd(d0), sites[i % N_SITES]))
    return sites, days, modern


def modern_check(sky, d421, cio, modern):
    """The same pipeline on DE421 in 2026 against skyfield: (a) almanac.find_discrete on
    almanac.risings_and_settings(eph, body, topos, horizon_degrees=0, radius_degrees=asin(R/d)
    with d at the pipeline's event) and (b) find_discrete on the exact definition
    alt + asin(R / d(t)) > 0.  Returns lines and the max |differences| in s."""
    lines = []
    worst = {"a": 0.0, "b": 0.0}
    eph, ts = sky.eph, sky.ts
    for (s0, t0), (lat, lon, h) in modern:
        topos = wgs84.latlon(lat, lon, elevation_m=h)
        obs = eph["earth"] + topos
        for body in BODIES:
            limb = Limb(d421, cio, body, lat, lon, h)
            tgt = eph[body]
            for kind in KINDS:
                r = event_with_dt(sky, limb, kind, t0)
                if r is None:
                    continue
                root, _s_dt, dt = r
                _az, _g, _alt, d = limb.full(root, dt)
                rad = math.degrees(math.asin(RADIUS_KM[body] / d))
                ta, tb = ts.ut1_jd(root - 0.1), ts.ut1_jd(root + 0.1)
                fa = almanac.risings_and_settings(eph, tgt, topos, horizon_degrees=0.0, radius_degrees=rad)

                def fb(t, tgt=tgt, body=body, obs=obs):
                    a = obs.at(t).observe(tgt)
                    alt = a.apparent().altaz()[0].degrees
                    return alt + np.degrees(np.arcsin(RADIUS_KM[body] / a.distance().km)) > 0.0
                fb.step_days = 0.02
                res = {}
                for key, fn in (("a", fa), ("b", fb)):
                    tt, yy = almanac.find_discrete(ta, tb, fn)
                    want = 1 if kind == "rise" else 0
                    cand = [float(x.ut1) for x, y in zip(tt, yy) if int(y) == want]
                    best = min(cand, key=lambda x: abs(x - root))
                    res[key] = (best - root) * DAY_S
                    worst[key] = max(worst[key], abs(res[key]))
                lines.append("  %s %-4s %-4s %s: pipeline JD %.8f; skyfield (a) %+.4f s (b) %+.4f s" % (
                    s0, body, kind, "%.4f %.4f %.0f" % (lat, lon, h), root, res["a"], res["b"]))
    return lines, worst


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=DEFAULT_OUT, help="output directory")
    ap.add_argument("--cache", default=None, help="(development) .npz file for the daily CIP grid")
    args = ap.parse_args()
    t_start = time.perf_counter()
    v = mer.versions()
    print(mer.version_line(v))
    sky = mr.Sky()
    d406 = mr.DE406Source()
    d421 = mr.DE421Source(os.path.join(sky.path, "de421.bsp"))
    cio = mer.CioLocator(args.cache)
    sites, days, modern = cases()

    rows, skipped = [], []
    st = {"res_root": 0.0, "res_printed": 0.0, "bisect": 0.0, "dt_span": 0.0, "dt_to_event": 0.0,
          "dt_from_effect": 0.0, "diurnal": 0.0, "rsun": 0.0}
    for (s0, t0), (lat, lon, h) in days:
        # ΔT over the searched 1.5 days
        st["dt_span"] = max(st["dt_span"], abs(sky_dt(sky.ts, t0 + SPAN) - sky_dt(sky.ts, t0)))
        for body in BODIES:
            limb = Limb(d406, cio, body, lat, lon, h)
            fine = None
            for kind in KINDS:
                r = event_with_dt(sky, limb, kind, t0)
                if r is None:
                    skipped.append("%s %s at %s (%.4f %.4f %.0f m)" % (body, kind, s0, lat, lon, h))
                    continue
                root, s_dt, dt = r
                s_jd, jd = "%.8f" % root, float("%.8f" % root)
                az, g, _alt, _d = limb.full(root, dt)
                st["res_root"] = max(st["res_root"], abs(g))
                st["res_printed"] = max(st["res_printed"], abs(limb(jd, dt)))
                st["dt_to_event"] = max(st["dt_to_event"], abs(dt - sky_dt(sky.ts, t0)))
                # second method: 1-minute grid + bisection
                if fine is None:
                    fine = scan(limb, t0, dt, CHECK_STEP)
                    fine_dt = dt
                if fine_dt != dt:
                    fine = scan(limb, t0, dt, CHECK_STEP)
                    fine_dt = dt
                rb = bisect(limb, kind, t0, dt, *fine)
                st["bisect"] = max(st["bisect"], abs(rb - root) * DAY_S)
                # ΔT fixed at the search start instead of at the event
                r0 = solve(limb, kind, t0, fmt_dt(sky_dt(sky.ts, t0))[1])
                st["dt_from_effect"] = max(st["dt_from_effect"], abs(r0 - root) * DAY_S)
                # without diurnal aberration; with R_sun = 696 000 km
                rd = solve(Limb(d406, cio, body, lat, lon, h, diurnal=False), kind, t0, dt)
                st["diurnal"] = max(st["diurnal"], abs(rd - root) * DAY_S)
                if body == "sun":
                    rr = solve(Limb(d406, cio, body, lat, lon, h, radius_km=R_SUN_ALT), kind, t0, dt)
                    st["rsun"] = max(st["rsun"], abs(rr - root) * DAY_S)
                rows.append((jd, "%s,%s,%.4f,%.4f,%.1f,%s,%s,%s,%.8f" % (
                    body, kind, lat, lon, h, s0, s_jd, s_dt, az)))
                print("%s %-4s %-4s %s dT %s az %.4f" % (s0, body, kind, s_jd, s_dt, az), flush=True)
    rows.sort(key=lambda x: x[0])
    rows = [r for _, r in rows]
    mlines, mworst = modern_check(sky, d421, cio, modern)
    print("\n".join(mlines))

    path = os.path.join(args.out, "rise_ancient_de406.csv")
    sites_txt = "; ".join("%.4f %.4f %.0f m" % s for s in sites)
    with open(path, "w") as f:
        header(f, [
            "Rise and set of the Sun and the Moon, UT1 -2900 .. -500, JPL DE406 + the hand pipeline of make_earth_rotation.py.",
            "Definition: an event is an instant when the topocentric AIRLESS altitude of the body's UPPER LIMB is 0:",
            "  h_centre + asin(R / d) = 0, rising (rise) or falling (set); no refraction. R = %.1f km (Sun; the Rust" % (
                RADIUS_KM["sun"]),
            "  crate's Body::radius_km, IAU 2015 B3 nominal) or %.1f km (Moon); d = topocentric distance |B(t - tau) - O(t)|" % (
                RADIUS_KM["moon"]),
            "  of the light-time corrected position (km). h_centre = apparent altitude of the centre above the geodetic",
            "  horizon (plane normal to the WGS84 ellipsoid normal) for an observer at height_m above the ellipsoid.",
            "  With R_sun = 696 000 km instead the Sun's events would move by at most %.3f s." % st["rsun"],
            "Pipeline: make_earth_rotation.hand_topo_altaz (as topo_ancient_de406.csv): TDB = TT + eraDtdb; observer",
            "  eraGd2gc(WGS84); GCRS -> TIRS = R3(ERA(UT1)) . eraC2ixys(X, Y, s), X, Y from eraNumat(eps_A, eraNut00a) .",
            "  eraLtpb (Vondrak et al. 2011 long-term precession), s from the long-term integral of cio_locator_longterm.csv;",
            "  polar motion and s' ignored; light time from the observer, Sun deflection (not for the Sun), eraAb with the",
            "  observer's barycentric velocity: DIURNAL aberration INCLUDED (leaving it out moves the events by at most",
            "  %.1e s: on the horizon its shift, toward the east point, is along the horizon)." % st["diurnal"],
            "Time: TT = UT1 + delta_t_s with delta_t_s FIXED for the row's whole search; delta_t_s = skyfield's built-in",
            "  Delta T (timescale(builtin=True): SMH 2016 parabola before -1520, skyfield's patch to -720, Table S15.2020)",
            "  at the event's UT1 instant, rounded to 0.001 s; the event was searched with float(delta_t_s), iterated until",
            "  consistent. A test should use DeltaT = delta_t_s exactly (a fixed value), not a Delta T model.",
            "  Delta T changes by up to %.3f s over a 1.5-day search window here (%.3f s between search start and event), it is" % (
                st["dt_span"], st["dt_to_event"]),
            "  NOT constant to 0.1 s at -2900 (SMH parabola: ~31 s/year); fixing it at the search start instead of at the",
            "  event moves the events by at most %.4f s." % st["dt_from_effect"],
            "Search: the first rise and the first set after search_from_jd_ut1 (0h UT1 of the day) within 1.5 days: the",
            "  limb altitude sampled every 10 minutes from search_from, the first sign change of the kind (rise: < 0 then",
            "  >= 0; set: >= 0 then < 0) bracketed, then Brent's method (a port of scipy's brentq, xtol 1e-9 d = 86 us)",
            "  on the exact function. A kind with no bracket in 1.5 days is left out: %s." % (
                "; ".join(skipped) if skipped else "none was (every day has all four events)"),
            "Columns: body (sun|moon), kind (rise|set), lat_deg (+N, geodetic), lon_deg (+E), height_m (WGS84),",
            "  search_from_jd_ut1 (UT1 JD, 0h), jd_ut1 (the event, UT1 JD, 8 decimals = 0.864 ms), delta_t_s (s),",
            "  azimuth_deg (azimuth of the body's CENTRE at the event, from true north through east, [0, 360), degrees).",
            "Days: %d, uniform at random (numpy default_rng(%d)) in JD %.1f .. %.1f (UT1, -2900 .. -500), 0h UT1; sites" % (
                N_DAYS, SEED, mer.year_jd(-2900), mer.year_jd(-500)),
            "  (same generator, |lat| <= 55, heights 0 .. 2000 m; lat lon height) in turn: " + sites_txt + ".",
            "Checks (the script prints them):",
            "  limb altitude at the root: max |h| = %.1e deg (at the printed 8-decimal jd_ut1: %.1e deg; rounding to 0.43 ms);" % (
                st["res_root"], st["res_printed"]),
            "  second method (first bracket on a 1-minute grid from search_from, plain bisection): max |difference|",
            "  %.2e s over all %d rows (also confirms that the 10-minute scan missed no earlier crossing);" % (
                st["bisect"], len(rows)),
            "  modern: the same pipeline on DE421 (jplephem.spk) at %d days of 2026 (same generator, sites in turn) against" % N_MODERN,
            "  skyfield 1.55 + DE421: (a) almanac.risings_and_settings(eph, body, topos, horizon_degrees=0,",
            "  radius_degrees=asin(R/d) at the event) with find_discrete: max |difference| %.4f s (it uses IAU 2000B" % mworst["a"],
            "  nutation); (b) find_discrete on alt + asin(R / d(t)) > 0 with full skyfield: %.4f s; %d events (find_discrete" % (
                mworst["b"], len(mlines)),
            "  stops at 1 ms; skyfield uses IAU 2006 Earth rotation and its own Delta T(t), the pipeline a fixed Delta T at the event).",
            "DE406's Moon before ~-1000 is itself uncertain by far more than these digits: this is a reference for",
            "  an implementation of DE406 + this pipeline, not for when the Moon really rose.",
            "Source: " + mer.version_line(v),
            "Command: " + command_line(),
        ])
        f.write("body,kind,lat_deg,lon_deg,height_m,search_from_jd_ut1,jd_ut1,delta_t_s,azimuth_deg\n")
        f.write("\n".join(rows) + "\n")
    print("wrote %s (%d rows); skipped: %s" % (os.path.relpath(path, REPO), len(rows), skipped or "none"))
    for k in sorted(st):
        print("  %s = %g" % (k, st[k]))
    print("  modern max |diff| s: (a) %.4f (b) %.4f" % (mworst["a"], mworst["b"]))
    print("total %.1f s" % (time.perf_counter() - t_start))


if __name__ == "__main__":
    main()
