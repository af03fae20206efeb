#!/usr/bin/env python3
"""Random site at 0.05 m for the preparation benchmark (docs/BENCHMARKS.md, "Site preparation per
process"): rectangles (0.5-6 m) and round piles (0.4-3 m), one of each per 400 m^2, five free
15 m squares (the corners and the centre), written as OUT.pgm + OUT.yaml (ROS map_server).
Usage: gen_random_ros_site.py CELLS_PER_SIDE SEED OUT  (row 0 of the image is the top)."""
import sys, random, math
n = int(sys.argv[1]); seed = int(sys.argv[2]); out = sys.argv[3]
rng = random.Random(seed)
rows = [bytearray(b"\xfe" * n) for _ in range(n)]
nobs = int((n * 0.05) ** 2 / 400)
for _ in range(nobs):
    w = rng.randint(10, 120); h = rng.randint(10, 120)
    x = rng.randint(0, n - w); y = rng.randint(0, n - h)
    blk = b"\x00" * w
    for r in range(y, y + h): rows[r][x:x + w] = blk
for _ in range(nobs):
    rad = rng.randint(8, 60); cx = rng.randint(rad, n - rad - 1); cy = rng.randint(rad, n - rad - 1)
    for dy in range(-rad, rad + 1):
        hw = int(math.sqrt(rad * rad - dy * dy))
        rows[cy + dy][cx - hw:cx + hw + 1] = b"\x00" * (2 * hw + 1)
for cx, cy in [(160, 160), (n - 160, n - 160), (160, n - 160), (n - 160, 160), (n // 2, n // 2)]:
    for r in range(max(0, n - 1 - cy - 150), min(n, n - 1 - cy + 150)):
        rows[r][max(0, cx - 150):cx + 150] = b"\xfe" * (min(n, cx + 150) - max(0, cx - 150))
with open(out + ".pgm", "wb") as f:
    f.write(b"P5\n%d %d\n255\n" % (n, n))
    for r in rows: f.write(r)
name = out.split("/")[-1]
open(out + ".yaml", "w").write(f"image: {name}.pgm\nmode: trinary\nresolution: 0.05\norigin: [0.0, 0.0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.25\n")
