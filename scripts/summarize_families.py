#!/usr/bin/env python3
"""Per family and cell size, issue 28 point 5's figures from peer_compare's per-run CSV.

usage: summarize_families.py RUNS.csv [--rrtconnect-budget 5] [--sets indoor,parking,...]

Prints markdown (standard library only): success rates (sitenav, RRTConnect, BIT*; "feasible"
= solved by at least one planner), sitenav's and RRTConnect's median and p95 planning time over
their successful runs and the speed-ups (RRTConnect / sitenav), and sitenav's path length over
BIT*'s (median and max over queries both solved), for `sitenav` (the paper's cost) and
`sitenav_length` (OMPL's objective, length). Then the targets of issue 28 per family.
"""
import argparse
import csv
import math
import sys
from collections import defaultdict

FAMILY_SETS = ["indoor", "parking", "truck", "thor_res"]


def quantile(xs, q):
    """Linear-interpolated quantile (numpy's default), None for an empty list."""
    xs = sorted(xs)
    if not xs:
        return None
    pos = (len(xs) - 1) * q
    lo, hi = math.floor(pos), math.ceil(pos)
    return xs[lo] + (xs[hi] - xs[lo]) * (pos - lo)


def fmt(v, digits=3):
    if v is None:
        return "–"
    if abs(v) >= 100:
        return f"{v:.0f}"
    return f"{v:.{digits}g}"


def ratio(v):
    return "–" if v is None else f"{v:.3f}"


def pct(k, n):
    return f"{k}/{n} ({100.0 * k / n:.0f} %)" if n else "–"


def load(path, sets):
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["set"] in sets]
    if not rows:
        sys.exit(f"summarize_families: {path}: no runs of the sets {sorted(sets)}")
    if "family" not in rows[0]:
        sys.exit(f"summarize_families: {path}: no family column (an older peer_compare log)")
    for r in rows:
        r["success"] = r["success"] == "1"
        r["budget_s"] = float(r["budget_s"])
        r["time_ms"] = float(r["time_ms"])
        r["length_m"] = float(r["length_m"]) if r["length_m"] else None
        r["resolution_m"] = float(r["resolution_m"])
    return rows


def family_order(key):
    fam, res = key
    names = ["indoor_floor", "indoor_ros", "parking", "truck", "thor"]
    return (names.index(fam) if fam in names else 99, fam, res)


def summarize(rows, rrtc_budget):
    groups = defaultdict(list)
    for r in rows:
        groups[(r["family"], r["resolution_m"])].append(r)
    bit_budgets = sorted({r["budget_s"] for r in rows if r["planner"] == "ompl_bitstar"})
    out = []
    for key in sorted(groups, key=family_order):
        g = groups[key]
        by = defaultdict(dict)  # planner label -> problem -> row
        for r in g:
            label = r["planner"]
            if label == "ompl_rrtconnect":
                if r["budget_s"] != rrtc_budget:
                    continue
            elif label == "ompl_bitstar":
                label = f"ompl_bitstar {r['budget_s']:g}"
            elif label == "ompl_rrtstar":
                label = f"ompl_rrtstar {r['budget_s']:g}"
            by[label][r["problem"]] = r
        problems = sorted({r["problem"] for r in g})
        feasible = {p for p in problems if any(p in runs and runs[p]["success"]
                                               for runs in by.values())}
        sn = by.get("sitenav", {})
        rc = by.get("ompl_rrtconnect", {})
        t_sn = [r["time_ms"] for r in sn.values() if r["success"]]
        t_rc = [r["time_ms"] for r in rc.values() if r["success"]]
        s = {
            "family": key[0], "res": key[1], "n": len(problems), "feasible": len(feasible),
            "sn_ok": sum(r["success"] for r in sn.values()),
            "sn_ok_feasible": sum(sn[p]["success"] for p in feasible if p in sn),
            "rc_ok": sum(r["success"] for r in rc.values()), "rc_n": len(rc),
            "sn50": quantile(t_sn, 0.5), "sn95": quantile(t_sn, 0.95),
            "rc50": quantile(t_rc, 0.5), "rc95": quantile(t_rc, 0.95),
            "prep50": quantile([float(r["prep_ms"]) for r in sn.values()], 0.5),
            "bit": {},
        }
        s["up50"] = s["rc50"] / s["sn50"] if s["sn50"] and s["rc50"] else None
        s["up95"] = s["rc95"] / s["sn95"] if s["sn95"] and s["rc95"] else None
        for b in bit_budgets:
            bit = by.get(f"ompl_bitstar {b:g}", {})
            entry = {"n": len(bit), "ok": sum(r["success"] for r in bit.values())}
            for variant in ("sitenav", "sitenav_length"):
                mine = by.get(variant, {})
                ratios = [mine[p]["length_m"] / bit[p]["length_m"] for p in bit
                          if p in mine and mine[p]["success"] and bit[p]["success"]
                          and bit[p]["length_m"]]
                entry[variant] = (len(ratios), quantile(ratios, 0.5),
                                  max(ratios) if ratios else None)
            s["bit"][b] = entry
        out.append(s)
    return out, bit_budgets


def print_tables(stats, bit_budgets, rrtc_budget):
    print(f"| family | cell [m] | queries | feasible | sitenav ok | sitenav ok on feasible | "
          f"RRTConnect {rrtc_budget:g} s ok | sitenav median / p95 [ms] | RRTConnect median / "
          f"p95 [ms] | speed-up median / p95 | sitenav prep median [ms] |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for s in stats:
        print(f"| {s['family']} | {s['res']:g} | {s['n']} | {s['feasible']} | "
              f"{pct(s['sn_ok'], s['n'])} | {pct(s['sn_ok_feasible'], s['feasible'])} | "
              f"{pct(s['rc_ok'], s['rc_n'])} | {fmt(s['sn50'])} / {fmt(s['sn95'])} | "
              f"{fmt(s['rc50'])} / {fmt(s['rc95'])} | {fmt(s['up50'])}x / {fmt(s['up95'])}x | "
              f"{fmt(s['prep50'])} |")
    print()
    for b in bit_budgets:
        print(f"Path length over BIT* {b:g} s's, on the queries both solved "
              f"(median / max; n = queries):\n")
        print("| family | cell [m] | BIT* runs | BIT* ok | sitenav / BIT*: n, median, max | "
              "sitenav_length / BIT*: n, median, max |")
        print("|---|---:|---:|---:|---:|---:|")
        for s in stats:
            e = s["bit"][b]
            cols = []
            for v in ("sitenav", "sitenav_length"):
                n, med, mx = e[v]
                cols.append(f"{n}, {ratio(med)}, {ratio(mx)}")
            print(f"| {s['family']} | {s['res']:g} | {e['n']} | {pct(e['ok'], e['n'])} | "
                  f"{cols[0]} | {cols[1]} |")
        print()


def print_targets(stats, bit_budgets):
    b = max(bit_budgets) if bit_budgets else None
    print("Issue 28's targets per family (speed-up = RRTConnect / sitenav over each side's "
          f"successful runs; length against BIT* {b:g} s" if b else "", end="")
    print(", sitenav with the paper's cost / with OMPL's objective):\n")
    print("| family | cell [m] | >= 10x median | >= 10x p95 | 100 % ok on feasible | "
          "length median <= 1.05x | no length > 1.25x |")
    print("|---|---:|---|---|---|---|---|")

    def yn(ok):
        return "–" if ok is None else ("yes" if ok else "**no**")
    for s in stats:
        e = s["bit"].get(b) if b else None
        med = "–"
        mx = "–"
        if e:
            parts_med, parts_max = [], []
            for v in ("sitenav", "sitenav_length"):
                n, m, x = e[v]
                parts_med.append(yn(None if m is None else m <= 1.05))
                parts_max.append(yn(None if x is None else x <= 1.25))
            med, mx = " / ".join(parts_med), " / ".join(parts_max)
        print(f"| {s['family']} | {s['res']:g} | {yn(None if s['up50'] is None else s['up50'] >= 10)}"
              f" | {yn(None if s['up95'] is None else s['up95'] >= 10)} | "
              f"{yn(s['sn_ok_feasible'] == s['feasible'])} | {med} | {mx} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs")
    ap.add_argument("--rrtconnect-budget", type=float, default=5.0)
    ap.add_argument("--sets", default=",".join(FAMILY_SETS))
    a = ap.parse_args()
    rows = load(a.runs, set(a.sets.split(",")))
    stats, bit_budgets = summarize(rows, a.rrtconnect_budget)
    print_tables(stats, bit_budgets, a.rrtconnect_budget)
    print_targets(stats, bit_budgets)


if __name__ == "__main__":
    main()
