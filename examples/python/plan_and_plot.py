#!/usr/bin/env python3
"""Plans one pose-to-pose drive with the sitenav Python module and plots it with matplotlib
(if it is installed; otherwise only the numbers are printed).

    PYTHONPATH=build/release/python python3 examples/python/plan_and_plot.py [MAP] [OUT.png]

Poses are (x [m], y [m], yaw [rad]) of the rear-axle centre in the world frame.
"""
import math
import pathlib
import sys

import sitenav

ROOT = pathlib.Path(__file__).resolve().parents[2]
map_path = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "scenarios/paper/maps/fig14_parallel_rotated.grid")
out = sys.argv[2] if len(sys.argv) > 2 else "plan_and_plot.png"

site = sitenav.load_map(map_path)
planner = sitenav.Planner(site, vehicle=None, config={"gear_change_cost": 20})  # None = Thor
result = planner.plan(start=(25.0, 20.0, 0.0), goal=(25.0, 25.0, math.pi), time_budget_s=2.0)
print(f"{result.status} ({result.reason}): {result.stats['length_m']:.2f} m, "
      f"{result.stats['direction_changes']} gear change(s), strategy {result.stats['strategy']}")
if not result.ok:
    sys.exit(1)

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no plot")
    sys.exit(0)

occupied = site.to_array()  # [row, col], row 0 = the bottom row
x0, y0 = site.origin
extent = (x0, x0 + site.width * site.resolution, y0, y0 + site.height * site.resolution)
fig, ax = plt.subplots(figsize=(9, 6))
ax.imshow(occupied, origin="lower", extent=extent, cmap="Greys", interpolation="nearest")
s = result.samples  # columns: s, x, y, yaw, curvature, direction, segment
for direction, colour, label in ((1, "tab:blue", "forward"), (-1, "tab:red", "backward")):
    part = s[s[:, 5] == direction]
    if len(part):
        ax.plot(part[:, 1], part[:, 2], ".", ms=2, color=colour, label=label)
ax.set_aspect("equal")
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
ax.set_title(f"sitenav: {result.status}, {result.stats['length_m']:.1f} m")
ax.legend()
fig.savefig(out, dpi=120)
print(f"plot: {out}")
