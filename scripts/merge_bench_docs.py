#!/usr/bin/env python3
"""Assembles docs/BENCHMARKS.md from docs/benchmarks/summary.md and the per-stage pages."""
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parent.parent
PARTS = [
    ("grid", "Grid: region growing, route search (issue 2)"),
    ("planning", "Lattice planner (issue 3)"),
    ("heldout", "Held-out evaluation (issue 12)"),
    ("reeds_shepp", "Reeds-Shepp and Dubins curves (issues 4, 7)"),
    ("trajectory", "Trajectory generation and verification (issue 4)"),
    ("tracking", "Tracking and closed-loop simulation (issue 5)"),
    ("localization", "Localization and Monte Carlo (issue 6)"),
    ("peers", "Peers: OMPL, Boost Graph, TPCAP (issue 7)"),
    ("navigation", "Live navigation: replan latency on 1 km² sites (issue 16)"),
]

out = [(ROOT / "docs/benchmarks/summary.md").read_text().rstrip() + "\n"]
for name, title in PARTS:
    lines = (ROOT / f"docs/benchmarks/{name}.md").read_text().split("\n")
    if lines and lines[0].startswith("# "):
        lines = lines[1:]
    body = re.sub(r"^(#+) ", lambda m: "#" + m.group(1) + " ", "\n".join(lines), flags=re.M)
    out.append(f"## {title}\n\n_Source: [docs/benchmarks/{name}.md](benchmarks/{name}.md)._\n{body}")
(ROOT / "docs/BENCHMARKS.md").write_text("\n".join(out))
