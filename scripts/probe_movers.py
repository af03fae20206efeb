#!/usr/bin/env python3
"""Movers that do not keep to lanes (issue 24), outside the crossing generator's families.

Each seed is one fenced 80 x 44 m yard at 0.5 m with one mover: odd seeds a loader on a random
polyline of six points in the middle of the yard ("wander", driven out and back), even seeds a
truck on a closed rectangular circuit ("circuit"). Thor drives from the left (x 8-12 m) to the
right (x 68-72 m) across the mover's area; each yard with exact and RTK localization, the
mover's plan published and unknown (4 runs, the mover starting 0-20 s in, drawn per run). The runs are written as scenario files and driven
with `sitenav simulate`; the table counts statuses per family and plan, and every run that
touched anything is listed.

Usage: scripts/probe_movers.py SITENAV OUT_DIR FIRST_SEED LAST_SEED [--threads N] [--vehicle V]
  e.g. scripts/probe_movers.py build/release/bin/sitenav /tmp/probe 61 140
Tune on some seeds, report on others (docs/NAVIGATION.md, "Movers off their lanes").
"""
import argparse
import collections
import json
import os
import random
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

RES = 0.5
WIDTH, HEIGHT = 80.0, 44.0
LOCALIZATION = {
    "exact": "localization: {mode: exact}\n",
    "rtk": "localization:\n  mode: ekf\n  gnss: { nominal: rtk_fixed, float_rate_per_h: 30, "
    "float_mean_s: 40, outage_rate_per_h: 20, outage_mean_s: 15 }\n",
}


def write_grid(path):
    nx, ny = int(WIDTH / RES), int(HEIGHT / RES)
    rows = []
    for j in range(ny):
        rows.append("".join("#" if i in (0, nx - 1) or j in (0, ny - 1) else "." for i in range(nx)))
    with open(path, "w") as f:
        f.write("sitenav-grid\nresolution %g\norigin 0 0\nmap\n%s\n" % (RES, "\n".join(rows)))


def write_yard(out, seed, vehicle):
    """The four scenario files of one seed; returns their paths."""
    rnd = random.Random(seed)
    grid = "yard_%d.grid" % seed
    write_grid(os.path.join(out, grid))
    family = "wander" if seed % 2 else "circuit"
    if family == "circuit":
        x0, x1 = rnd.uniform(24, 30), rnd.uniform(48, 56)
        y0, y1 = rnd.uniform(5, 8), rnd.uniform(34, 39)
        points = [(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]
        if rnd.random() < 0.5:
            points.reverse()
        length, width, speed = rnd.uniform(7, 10), rnd.uniform(2.5, 3.2), rnd.uniform(1.5, 4.0)
    else:
        points = [(rnd.uniform(26, 54), rnd.uniform(6, 38)) for _ in range(6)]
        length, width, speed = rnd.uniform(5, 8), rnd.uniform(2.4, 3.0), rnd.uniform(1.0, 2.5)
    start_y, goal_y = rnd.uniform(10, 34), rnd.uniform(10, 34)
    start = (rnd.uniform(8, 12), start_y, rnd.uniform(-40, 40))
    goal = (rnd.uniform(68, 72), goal_y, rnd.choice([0, 90, 180, -90]) + rnd.uniform(-20, 20))
    paths = []
    for known in (False, True):
        for loc, text in LOCALIZATION.items():
            start_t = rnd.uniform(0, 20)  # the mover starts at another time in each run
            y = text + "simulation: {dt_s: 0.01, max_time_s: 900, seed: %d}\n" % (seed * 7 + 1)
            y += "map: %s\n" % grid
            if vehicle:
                y += "vehicle: %s\n" % os.path.abspath(vehicle)
            y += "start: {x: %.3f, y: %.3f, yaw_deg: %.2f}\n" % start
            y += "goal: {x: %.3f, y: %.3f, yaw_deg: %.2f}\n" % goal
            y += ("movers:\n  - length: %.2f\n    width: %.2f\n    speed: %.2f\n"
                  "    start_t: %.1f\n    loop: true\n    plan_known: %s\n    path:\n"
                  % (length, width, speed, start_t, "true" if known else "false"))
            for p in points:
                y += "      - [%.3f, %.3f]\n" % p
            path = os.path.join(out, "%s_%d_%s_%s.yaml" % (family, seed, loc,
                                                          "known" if known else "unknown"))
            with open(path, "w") as f:
                f.write(y)
            paths.append(path)
    return paths


def run(sitenav, path):
    result = path[:-5] + ".json"
    subprocess.run([sitenav, "simulate", path, "-o", result], capture_output=True, check=False)
    try:
        with open(result) as f:
            r = json.load(f)
    except (OSError, ValueError):
        return os.path.basename(path), "error", 0
    return os.path.basename(path), r["status"], r.get("mover_contacts", 0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sitenav")
    ap.add_argument("out")
    ap.add_argument("first", type=int)
    ap.add_argument("last", type=int)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--vehicle", default="", help="vehicle YAML (default: Thor)")
    a = ap.parse_args()
    if a.last < a.first:
        sys.exit("probe_movers: LAST_SEED must not be below FIRST_SEED")
    os.makedirs(a.out, exist_ok=True)
    files = [p for s in range(a.first, a.last + 1) for p in write_yard(a.out, s, a.vehicle)]
    with ThreadPoolExecutor(a.threads) as ex:
        results = list(ex.map(lambda p: run(a.sitenav, p), files))
    table = collections.Counter()
    for name, status, _ in results:
        family, _, _, plan = name[:-5].split("_")
        table[(family, plan, status)] += 1
    print("| family | plan | status | runs |\n|---|---|---|---|")
    for (family, plan, status), n in sorted(table.items()):
        print("| %s | %s | %s | %d |" % (family, plan, status, n))
    for name, status, contacts in results:
        if status == "collision" or contacts > 0:
            print("touched: %s (%s, %d ticks with a mover)" % (name, status, contacts))


if __name__ == "__main__":
    main()
