#!/usr/bin/env python3
"""Summarise peer_compare's per-run CSV into docs/benchmarks/peers.md (standard library only).

usage: summarize_peers.py RUNS.csv OUT.md --command "the exact command that wrote RUNS.csv"

For every set and planner (OMPL planners per budget): success rate, planning time median and
p95, path length, direction changes, minimum footprint clearance and maximum curvature, plus
sitenav / peer ratios on the problems both solved, and the must-show checks of issue 7.
"""
import argparse
import csv
import datetime
import math
import os
import platform
import statistics
import subprocess
import sys
from collections import defaultdict

SET_TITLES = {
    "sites": "Generated construction sites (Thor, 1 m cells)",
    "parallel": "Parallel moves of Figs. 13-14 (Thor, 1 m cells)",
    "tpcap": "TPCAP parking cases (passenger car, 0.1 m cells)",
    # The families of issue 28 point 5 (per family and cell size: scripts/summarize_families.py).
    "indoor": "Indoor floors and ROS maps (0.5 m robot, 0.05 m cells)",
    "parking": "Generated parking lots (4 m car, 0.05 and 0.1 m cells)",
    "truck": "Generated yards (12 m truck, 0.25 m cells)",
    "thor_res": "Generated yards (Thor, 1, 0.5 and 0.25 m cells)",
}
PLANNER_ORDER = ["sitenav", "sitenav_length", "ompl_rrtconnect", "ompl_rrtstar", "ompl_bitstar"]


def fnum(v):
    return float(v) if v not in ("", None) else None


def quantile(xs, q):
    """Linear-interpolated quantile (numpy's default), None for an empty list."""
    xs = sorted(xs)
    if not xs:
        return None
    pos = (len(xs) - 1) * q
    lo = math.floor(pos)
    hi = math.ceil(pos)
    return xs[lo] + (xs[hi] - xs[lo]) * (pos - lo)


def fmt(v, digits=3):
    if v is None:
        return "–"
    if isinstance(v, int):
        return str(v)
    if v != 0 and (abs(v) >= 1000 or abs(v) < 0.01):
        return f"{v:.3g}"
    return f"{v:.{digits}g}" if abs(v) < 1 else f"{v:.{digits + 1}g}"


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"summarize_peers: {path}: no runs")
    need = {"set", "problem", "planner", "budget_s", "success", "status", "time_ms", "length_m",
            "direction_changes", "min_clearance_m", "max_curvature"}
    missing = need - set(rows[0].keys())
    if missing:
        sys.exit(f"summarize_peers: {path}: missing columns {sorted(missing)}")
    for r in rows:
        r["success"] = r["success"] == "1"
        r["budget_s"] = float(r["budget_s"])
        for k in ("time_ms", "solve_ms", "length_m", "min_clearance_m", "max_curvature",
                  "direction_changes"):
            r[k] = fnum(r[k])
    return rows


def is_sweep(planner):
    """sitenav tuning-sweep variants (sitenav_b<k>_g<growth>), reported apart."""
    return planner.startswith("sitenav_b")


def config_key(r):
    """sitenav (and its sweep variants) have one configuration; OMPL planners one per budget."""
    return (r["planner"], None if r["planner"].startswith("sitenav") else r["budget_s"])


def config_name(key):
    planner, budget = key
    return planner if budget is None else f"{planner} {budget:g} s"


def order(key):
    planner, budget = key
    p = PLANNER_ORDER.index(planner) if planner in PLANNER_ORDER else 99
    return (p, budget or 0.0)


def stats(runs):
    ok = [r for r in runs if r["success"]]
    t = [r["time_ms"] for r in ok]
    return {
        "n": len(runs),
        "ok": len(ok),
        "rate": len(ok) / len(runs) if runs else 0.0,
        "t50": quantile(t, 0.5),
        "t95": quantile(t, 0.95),
        "t50_all": quantile([r["time_ms"] for r in runs], 0.5),
        "solve50": quantile([r["solve_ms"] for r in ok if r.get("solve_ms") is not None], 0.5),
        "len50": quantile([r["length_m"] for r in ok], 0.5),
        "dc50": quantile([r["direction_changes"] for r in ok], 0.5),
        "dcmax": max([int(r["direction_changes"]) for r in ok], default=None),
        "clr_min": min([r["min_clearance_m"] for r in ok], default=None),
        "clr50": quantile([r["min_clearance_m"] for r in ok], 0.5),
        "kmax": max([r["max_curvature"] for r in ok], default=None),
    }


def paired_ratio(a_runs, b_runs, field):
    """Median and mean over problems both solved of a[field] / b[field]."""
    a = {r["problem"]: r for r in a_runs if r["success"]}
    b = {r["problem"]: r for r in b_runs if r["success"]}
    ratios = [a[p][field] / b[p][field] for p in a.keys() & b.keys()
              if a[p][field] is not None and b[p][field] not in (None, 0.0)]
    if not ratios:
        return None, None, 0
    return statistics.median(ratios), statistics.fmean(ratios), len(ratios)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("out")
    ap.add_argument("--command", required=True, help="the exact command that produced the CSV")
    ap.add_argument("--note", default="", help="free text for the header (e.g. machine load)")
    args = ap.parse_args()
    rows = load(args.csv)

    by_set = defaultdict(lambda: defaultdict(list))
    for r in rows:
        by_set[r["set"]][config_key(r)].append(r)

    out = []
    w = out.append
    w("# sitenav against its peers: OMPL (RRT*, BIT*, RRTConnect) on identical problems\n")
    w("Generated by `scripts/summarize_peers.py` from the per-run log of `peer_compare` "
      "(`bench/peers/`). Reproduce every figure on this page with:\n")
    w("```\n" + args.command + "\n```\n")
    try:
        rev = subprocess.run(["git", "-C", os.path.dirname(os.path.abspath(__file__)), "describe",
                              "--always", "--dirty"], capture_output=True, text=True,
                             timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        rev = ""
    w(f"Source: {('git ' + rev) if rev else 'unknown revision'}. Machine: {platform.machine()}, {os.cpu_count()} cores, {platform.system()} "
      f"{platform.release()}; summarised {datetime.datetime.utcnow():%Y-%m-%d %H:%M} UTC from "
      f"`{os.path.basename(args.csv)}` ({len(rows)} runs). One thread; every planner in turn on the "
      "same query before the next query starts." + (f" {args.note}" if args.note else "") + "\n")
    w("**How every path is judged (the same code for all planners).** sitenav's trajectory and "
      "OMPL's simplified Reeds-Shepp path are both sampled at <= 0.05 m (OMPL paths along their "
      "exact Reeds-Shepp pieces, cusps included). From those samples one function measures the "
      "length, the gear changes, the curvature (|Δyaw| / Δs between neighbouring samples of one "
      "piece) and the footprint clearance against the original, ungrown map with the project's "
      "footprint checker. A run counts as a **success** only if the planner returned a path *and* "
      "the path reaches the goal pose (<= 5 cm, <= 1°), its footprint never touches an obstacle "
      "(clearance > 0) and its curvature never exceeds tan(max steering) / wheelbase (+0.1 %). "
      "Times are wall-clock per query: sitenav's `Planner::plan` (search, trajectory, "
      "verification, repairs); OMPL's `solve` plus `PathSimplifier` (given the budget again, "
      "but OMPL simplifies at least once and checks its time limit only between passes, so on "
      "long paths the simplification can take longer than the budget; the `solve` column shows "
      "the planner alone). "
      "Per-map preparation (sitenav's region growing and block map; the OMPL checker's column "
      "sums) is excluded for both and logged as `prep_ms`. Time, length, gear changes, "
      "clearance and curvature statistics are over successful runs.\n")

    w("**Problem sets** (all seeded; regenerate with the command above):\n")
    w("- *sites*: construction sites from `generateSite` with start/goal pairs from "
      "`generateQueries` (the planner benchmark's generator), Thor (`VehicleParams` defaults: "
      "9 m x 2.55 m footprint, Reeds-Shepp radius 4.85 m), 1 m cells. sitenav and RRTConnect (which stops at its first solution) run every query "
      "with every budget; RRT* and BIT*, which always spend their whole budget, run budget b on "
      "the first N_b queries only (`--budget-queries`, interleaved over the sites) to keep "
      "`make bench` within 30 minutes — the `runs` column shows N_b; the length target "
      "compares sitenav with RRT* 5 s on exactly those queries.")
    w("- *parallel*: the paper's Figs. 13-14 built in code (`bench/peers/problems.hpp`): an "
      "80 m x 60 m fenced yard, a pile 2-5 m in front of the footprint, target 5 m to the left, "
      "parallel (fig13) or rotated 180° (fig14); `--parallel-variants` seeded scenes per move.")
    w("- *tpcap*: the 20 TPCAP cases (`../shared/data/tpcap`) with `vehicles/tpcap_car.yaml` "
      "(wheelbase 2.8 m, overhangs 0.96 / 0.929 m, width 1.942 m, 0.75 rad steering: radius "
      "3.006 m). The area of interest (start/goal box +- 8 m) is rasterised at 0.1 m; a cell is "
      "occupied iff its closed square meets a polygon, so free cells never hide obstacle area "
      "and every path judged clear is clear of the true polygons; the price is at most one cell "
      "(0.1 m) of extra obstacle, against 0.02-0.4 m of clearance at the tightest start/goal "
      "poses (a 0.05 m grid would give back 0.05 m but quadruple the cells).\n")
    w("**OMPL set-up** (OMPL 1.5.2, Debian): `ReedsSheppStateSpace(R_min)`, bounds = map "
      "extent, `SimpleSetup` with a state validity checker that tests the footprint rectangle "
      "(cells as squares, outside occupied) against the original map in O(columns) with "
      "per-column prefix counts. Motions are checked every 0.1 m (sites, parallel) / 0.01 m "
      "(tpcap) and the checker's rectangle is inflated by half the largest distance a footprint "
      "point can move between two checks (0.11 m / 0.012 m), so that an accepted motion is "
      "collision-free in between and OMPL's paths are not failed by the common judge for a "
      "discretisation that is ours. Planners with default parameters: RRT*, BIT* (run to the "
      "budget), RRTConnect (stops at its first solution; the budget is its time limit); each "
      "solution goes through `SimpleSetup::simplifySolution` (PathSimplifier) for at most the "
      "budget. OMPL's RNG is seeded once per run (`--seed`); time-bounded planners are not "
      "bit-reproducible, so repeated runs vary by a few percent.\n")

    checks = []
    for set_name in ["sites", "parallel", "tpcap"] + sorted(set(by_set) - {"sites", "parallel", "tpcap"}):
        if set_name not in by_set:
            continue
        cfgs_all = by_set[set_name]
        sweep = {k: v for k, v in cfgs_all.items() if is_sweep(k[0])}
        cfgs = {k: v for k, v in cfgs_all.items() if not is_sweep(k[0])}
        keys = sorted(cfgs, key=order)
        problems = sorted({r["problem"] for runs in cfgs.values() for r in runs})
        w(f"\n## {SET_TITLES.get(set_name, set_name)}\n")
        w(f"{len(problems)} problems. Command: `{args.command}`\n")
        w("| planner | runs | success | time median [ms] | time p95 [ms] | of which solve, median [ms] | length median [m] | "
          "gear changes median (max) | min clearance [m] (median) | max curvature [1/m] | "
          "failures |")
        w("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
        st = {k: stats(cfgs[k]) for k in keys}
        for k in keys:
            s = st[k]
            fails = defaultdict(int)
            for r in cfgs[k]:
                if not r["success"]:
                    fails[r["status"]] += 1
            w(f"| {config_name(k)} | {s['n']} | {s['ok']} ({100 * s['rate']:.0f} %) | "
              f"{fmt(s['t50'])} | {fmt(s['t95'])} | {fmt(s['solve50'])} | {fmt(s['len50'])} | "
              f"{fmt(s['dc50'])} ({fmt(s['dcmax'])}) | {fmt(s['clr_min'])} ({fmt(s['clr50'])}) | "
              f"{fmt(s['kmax'])} | "
              + (", ".join(f"{n} {k_}" for k_, n in sorted(fails.items())) or "–") + " |")
        sit = ("sitenav", None)
        sit_len = ("sitenav_length", None)

        def ratio_table(me):
            w(f"\nRatios {me[0]} / peer. Time: ratio of medians over each side's successful runs, "
              "and the paired median over problems both solved; length: paired median (mean) over "
              f"problems both solved; success: {me[0]}'s rate on that peer's problems minus the peer's.\n")
            w("| peer | both solved | time ratio (medians) | time ratio (paired median) | "
              "length ratio paired median (mean) | success difference |")
            w("|---|---:|---:|---:|---:|---:|")
            for k in keys:
                if k == me or (me != sit and k[0].startswith("sitenav")):
                    continue
                tp_med, _, n_both = paired_ratio(cfgs[me], cfgs[k], "time_ms")
                lr_med, lr_mean, _ = paired_ratio(cfgs[me], cfgs[k], "length_m")
                peer_problems = {r["problem"] for r in cfgs[k]}
                sit_on = [r for r in cfgs[me] if r["problem"] in peer_problems]
                sit_rate = sum(r["success"] for r in sit_on) / len(sit_on) if sit_on else 0.0
                tr = (st[me]["t50"] / st[k]["t50"]) if st[me]["t50"] and st[k]["t50"] else None
                w(f"| {config_name(k)} | {n_both} | {fmt(tr)} | {fmt(tp_med)} | "
                  f"{fmt(lr_med)} ({fmt(lr_mean)}) | {100 * (sit_rate - st[k]['rate']):+.0f} pp |")

        if sit_len in cfgs:
            w("\n`sitenav_length` is sitenav with OMPL's objective, path length "
              "(`gear_change_cost: 0`, `backward_factor: 1`, `curve_final_straight_worth: 0`); `sitenav` keeps the paper's cost "
              "(a gear change costs 20 m, backward metres count twice), so it takes longer forward "
              "paths where a peer reverses, and a straight final approach for a precise arrival.")
        if sit in cfgs and len(keys) > 1:
            ratio_table(sit)
            if sit_len in cfgs:
                ratio_table(sit_len)

            if set_name == "sites":
                rc = [k for k in keys if k[0] == "ompl_rrtconnect"]
                rs5 = [k for k in keys if k[0] == "ompl_rrtstar"]
                if rc:
                    kbest = max(rc, key=lambda k: k[1])
                    s_rc = st[kbest]
                    ratio = (s_rc["t50"] / st[sit]["t50"]) if s_rc["t50"] and st[sit]["t50"] else None
                    checks.append((f"sites: sitenav median time >= 10x lower than RRTConnect's "
                                   f"first simplified solution ({config_name(kbest)})",
                                   ratio is not None and ratio >= 10.0,
                                   f"{fmt(st[sit]['t50'])} ms vs {fmt(s_rc['t50'])} ms: "
                                   f"{fmt(ratio)}x (against RRTConnect's solve alone, "
                                   f"{fmt(s_rc['solve50'])} ms: "
                                   f"{fmt(s_rc['solve50'] / st[sit]['t50'] if s_rc['solve50'] and st[sit]['t50'] else None)}x)"))
                if rs5:
                    kbest = max(rs5, key=lambda k: k[1])
                    for me, what in ((sit, "the paper's cost"), (sit_len, "objective: length, as RRT*")):
                        if me not in cfgs:
                            continue
                        lr_med, lr_mean, n_both = paired_ratio(cfgs[me], cfgs[kbest], "length_m")
                        checks.append((f"sites: {me[0]} ({what}) path length <= 1.05x "
                                       f"{config_name(kbest)}'s (paired median over {n_both} "
                                       "problems both solved)",
                                       lr_med is not None and lr_med <= 1.05,
                                       f"median {fmt(lr_med)}, mean {fmt(lr_mean)}"))
                worst = []
                for k in keys:
                    if k[0].startswith("sitenav"):
                        continue
                    peer_problems = {r["problem"] for r in cfgs[k]}
                    sit_on = [r for r in cfgs[sit] if r["problem"] in peer_problems]
                    sit_rate = sum(r["success"] for r in sit_on) / len(sit_on) if sit_on else 0.0
                    if sit_rate < st[k]["rate"]:
                        worst.append(f"{config_name(k)} {100 * st[k]['rate']:.0f} % vs sitenav "
                                     f"{100 * sit_rate:.0f} %")
                checks.append(("sites: sitenav success rate no lower than any peer's (on the "
                               "same problems)", not worst,
                               "; ".join(worst) if worst else
                               f"sitenav {100 * st[sit]['rate']:.0f} %"))

        if sweep:
            w("\nsitenav tuning sweep on this set (block size k in cells, growth in cells, `def` = "
              "the paper's default ceil((width / 2 + 0.25 m) / res)); `sitenav` above is the "
              "configuration chosen in `bench/peers/peer_compare.cpp`.\n")
            w("| variant | success | time median [ms] | statuses |")
            w("|---|---:|---:|---|")
            def sweep_order(k):
                parts = k[0].split("_")  # sitenav, b<k>, g<growth>|gdef
                try:
                    b = int(parts[1][1:])
                    g = -1 if parts[2] == "gdef" else int(parts[2][1:])
                except (IndexError, ValueError):
                    b, g = 0, 0
                return (b, g)
            for k in sorted(sweep, key=sweep_order):
                runs = sweep[k]
                s_ = stats(runs)
                counts = defaultdict(int)
                for r in runs:
                    counts[r["status"]] += 1
                w(f"| {k[0]} | {s_['ok']} of {s_['n']} | {fmt(s_['t50'])} | "
                  + ", ".join(f"{n} {st_}" for st_, n in sorted(counts.items())) + " |")
            solved_any = {r["problem"] for runs in sweep.values() for r in runs if r["success"]}
            w(f"\nCases solved by at least one variant: {len(solved_any)} "
              f"({', '.join(sorted(solved_any)) or 'none'}).\n")

        if set_name == "tpcap":
            w("\nPer case: which planners solved it feasibly (any budget), and sitenav's status.\n")
            w("| case | sitenav | sitenav status | " + " | ".join(config_name(k) for k in keys if k != sit) + " |")
            w("|---|---|---|" + "---|" * (len(keys) - 1))
            def case_no(p):
                digits = "".join(ch for ch in p if ch.isdigit())
                return int(digits) if digits else 0
            for p in sorted(problems, key=case_no):
                cells = []
                srun = [r for r in cfgs.get(sit, []) if r["problem"] == p]
                s_ok = ("yes" if srun[0]["success"] else "no") if srun else "–"
                s_status = srun[0]["status"] if srun else "–"
                if srun and srun[0].get("note") and not srun[0]["success"]:
                    s_status += ": " + srun[0]["note"].replace("|", "/")
                for k in keys:
                    if k == sit:
                        continue
                    rr = [r for r in cfgs[k] if r["problem"] == p]
                    cells.append("–" if not rr else ("yes" if rr[0]["success"] else rr[0]["status"]))
                w(f"| {p} | {s_ok} | {s_status} | " + " | ".join(cells) + " |")
            for k in keys:
                checks.append((f"tpcap: cases solved feasibly by {config_name(k)}", None,
                               f"{st[k]['ok']} of {st[k]['n']}"))
            by_planner = defaultdict(set)
            for k in keys:
                for r in cfgs[k]:
                    if r["success"]:
                        by_planner[k[0]].add(r["problem"])
            for planner in sorted(by_planner, key=lambda p_: order((p_, 0.0))):
                if planner != "sitenav":
                    checks.append((f"tpcap: cases solved by {planner} with at least one budget",
                                   None, f"{len(by_planner[planner])} of {len(problems)}"))
            union = set().union(*[v for p_, v in by_planner.items() if p_ != "sitenav"]) if by_planner else set()
            checks.append(("tpcap: cases solved by any OMPL planner", None,
                           f"{len(union)} of {len(problems)}; unsolved by all: "
                           + (", ".join(sorted(set(problems) - union)) or "none")))

    if checks:
        w("\n## Must-show targets (issue 7)\n")
        w("| target | met | measured |")
        w("|---|---|---|")
        for name, met, measured in checks:
            w(f"| {name} | {'–' if met is None else ('yes' if met else '**no**')} | {measured} |")
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as f:
        f.write("\n".join(out) + "\n")
    print(f"summarize_peers: wrote {args.out} ({len(rows)} runs)")


if __name__ == "__main__":
    main()
