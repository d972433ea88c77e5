#!/usr/bin/env python3
"""Benchmark: one year of events at one place with PyEphem, on ONE core.

The PyEphem side of the events benchmark of issue 13: the same set of events that
`scenery3d events --lat 51.198 --lon 11.865 --height 160 --from 2026-01-01T00:00:00Z
--to 2027-01-01T00:00:00Z` finds (rises, sets, transits, three twilights, seasons;
lunar standstills are not in a one-year span):

  Sun  rise / set      upper limb on the horizon with refraction: pressure 1010 hPa,
                       10 C, horizon 0, use_center=False (PyEphem refracts the limb)
  Sun  transit         next_transit (upper culmination)
  Moon rise / set      as the Sun's (upper limb, refracted, horizon 0)
  Moon transit         next_transit
  twilights            the Sun's centre, airless (pressure 0), at -6 / -12 / -18 deg:
                       next_rising = dawn, next_setting = dusk, use_center=True
  seasons              ephem.next_equinox / next_solstice (the Sun's apparent
                       longitude 0/90/180/270 deg)

Observer: Goseck, 51.198 N, 11.865 E, 160 m.  Span: UT 2026-01-01 00:00 ..
2027-01-01 00:00 (PyEphem dates are UT).  Each kind is searched in sequence: start
at the beginning of the span, take the next event, restart one minute after it; if
PyEphem reports AlwaysUp/NeverUp (astronomical twilight around the June solstice),
restart one day later.  --kinds rise,set,transit,twilight,season restricts the search
(the same groups as the scenery3d option planned in issue 13).  Only the search is timed (not the import, not the printing);
5 runs, the median is printed.

Before it starts it looks at the 1-minute load average: above 1.5 it waits 60 s and
looks again, at most 3 times, then runs anyway and prints the load.

    /tmp/astrovenv/bin/python tools/astro-reference/photometry_events/bench_events_pyephem.py

Output, last lines (parse-friendly):
    pyephem events: N in X s (median of 5)
    pyephem_events_seconds X
    pyephem_events_count N
"""

import argparse
import datetime
import os
import platform
import statistics
import time

import ephem

RUNS = 5
LAT, LON, HEIGHT = "51.198", "11.865", 160.0
START = "2026/1/1 00:00:00"
END = "2027/1/1 00:00:00"

# (body, kind, method, horizon, use_center, refracted)
KINDS = [
    ("sun", "rise", "next_rising", "0", False, True),
    ("sun", "set", "next_setting", "0", False, True),
    ("sun", "transit", "next_transit", "0", False, True),
    ("sun", "civil_dawn", "next_rising", "-6", True, False),
    ("sun", "civil_dusk", "next_setting", "-6", True, False),
    ("sun", "nautical_dawn", "next_rising", "-12", True, False),
    ("sun", "nautical_dusk", "next_setting", "-12", True, False),
    ("sun", "astronomical_dawn", "next_rising", "-18", True, False),
    ("sun", "astronomical_dusk", "next_setting", "-18", True, False),
    ("moon", "rise", "next_rising", "0", False, True),
    ("moon", "set", "next_setting", "0", False, True),
    ("moon", "transit", "next_transit", "0", False, True),
]
SEASONS = [
    ("march_equinox", ephem.next_vernal_equinox),
    ("june_solstice", ephem.next_summer_solstice),
    ("september_equinox", ephem.next_autumnal_equinox),
    ("december_solstice", ephem.next_winter_solstice),
]


def cpu_model():
    try:
        for ln in open("/proc/cpuinfo"):
            if ln.startswith("model name"):
                return ln.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def observer(refracted, horizon):
    o = ephem.Observer()
    o.lat, o.lon, o.elevation = LAT, LON, HEIGHT
    if refracted:
        o.pressure, o.temp = 1010.0, 10.0
    else:
        o.pressure = 0.0
    o.horizon = horizon
    return o


GROUPS = ("rise", "set", "transit", "twilight", "season")


def group(kind):
    """The --kinds group of an event kind."""
    if kind.endswith("_dawn") or kind.endswith("_dusk"):
        return "twilight"
    if kind.endswith("_equinox") or kind.endswith("_solstice"):
        return "season"
    return kind


def search(d0, d1, groups=GROUPS):
    """All events in [d0, d1) of the given groups as a list of (body, kind, date float)."""
    out = []
    minute = 1.0 / 1440.0
    for body, kind, method, horizon, use_center, refracted in KINDS:
        if group(kind) not in groups:
            continue
        o = observer(refracted, horizon)
        b = ephem.Sun() if body == "sun" else ephem.Moon()
        start = d0
        while start < d1:
            o.date = start
            try:
                if method == "next_transit":
                    d = float(o.next_transit(b))
                else:
                    d = float(getattr(o, method)(b, use_center=use_center))
            except (ephem.AlwaysUpError, ephem.NeverUpError):
                start += 1.0
                continue
            if d >= d1:
                break
            out.append((body, kind, d))
            start = d + minute
    for kind, fn in SEASONS:
        if "season" not in groups:
            break
        d = float(fn(d0))
        while d < d1:
            out.append(("sun", kind, d))
            d = float(fn(d + 1.0))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--no-wait", action="store_true", help="skip the load-average wait")
    ap.add_argument("--list", action="store_true", help="also print every event (UT)")
    ap.add_argument("--kinds", default=",".join(GROUPS),
                    help="comma list of %s (default: all)" % ",".join(GROUPS))
    args = ap.parse_args()
    groups = tuple(k.strip() for k in args.kinds.split(",") if k.strip())
    for g in groups:
        if g not in GROUPS:
            ap.error("--kinds: unknown kind %r (valid: %s)" % (g, ",".join(GROUPS)))

    waited = 0
    load = os.getloadavg()[0]
    while not args.no_wait and load > 1.5 and waited < 3:
        print("load average %.2f > 1.5: waiting 60 s (%d/3)" % (load, waited + 1), flush=True)
        time.sleep(60)
        waited += 1
        load = os.getloadavg()[0]
    try:
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
        pinned = "pinned to CPU %d" % sorted(os.sched_getaffinity(0))[0]
    except (AttributeError, OSError):
        pinned = "not pinned"

    d0 = float(ephem.Date(START))
    d1 = float(ephem.Date(END))
    print("date: %s" % datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"))
    print("cpu: %s; nproc (os.cpu_count) %d; %s" % (cpu_model(), os.cpu_count(), pinned))
    print("python %s, PyEphem %s; Goseck %s N %s E %.0f m; UT %s .. %s; %d runs" % (
        platform.python_version(), ephem.__version__, LAT, LON, HEIGHT, START, END, RUNS))
    print("kinds: %s" % ",".join(groups))
    print("load average before the runs: %.2f (waited %d x 60 s)" % (load, waited))
    times = []
    events = None
    for _ in range(RUNS):
        t0 = time.perf_counter()
        ev = search(d0, d1, groups)
        times.append(time.perf_counter() - t0)
        if events is None:
            events = ev
        assert len(ev) == len(events)
    counts = {}
    for body, kind, _ in events:
        counts[(body, kind)] = counts.get((body, kind), 0) + 1
    for body, kind, *_ in KINDS:
        if group(kind) not in groups:
            continue
        print("  %-4s %-18s %4d" % (body, kind, counts.get((body, kind), 0)))
    for kind, _ in SEASONS:
        if "season" not in groups:
            break
        print("  %-4s %-18s %4d" % ("sun", kind, counts.get(("sun", kind), 0)))
    if args.list:
        for body, kind, d in sorted(events, key=lambda e: e[2]):
            print("  %s  %-4s %s" % (ephem.Date(d), body, kind))
    med = statistics.median(times)
    print("load average after the runs: %.2f" % os.getloadavg()[0])
    print("runs (s): %s" % ", ".join("%.3f" % t for t in times))
    print("pyephem events: %d in %.3f s (median of %d)" % (len(events), med, RUNS))
    print("pyephem_events_seconds %.3f" % med)
    print("pyephem_events_count %d" % len(events))


if __name__ == "__main__":
    main()
