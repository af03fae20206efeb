#!/usr/bin/env bash
# Regenerates docs/EXPERIMENTS.md: the paper's noisy-localization experiments (section IV,
# Figs. 15-19), each scenario driven RUNS times with `simple` (the paper's) and `ekf`
# localization, summary numbers beside the paper's findings, the issue's targets checked, and a
# picture of a representative run per scenario (docs/img/exp_*.png).
#
#   scripts/experiments.sh                 # 100 runs each, all cores, CLI build/release/bin/sitenav
#   RUNS=20 SITENAV=build/x/bin/sitenav scripts/experiments.sh
#
# Needs: the built CLI (built here with cmake if missing) and python3 (standard library only).
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${RUNS:-100}
THREADS=${THREADS:-0}
SEED=${SEED:-}   # empty: each scenario's own simulation.seed
SITENAV=${SITENAV:-build/release/bin/sitenav}
OUT=${OUT:-out/experiments}
IMG=docs/img
if [[ -z ${REPORT_ONLY:-} && ! -x "$SITENAV" ]]; then
  cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build/release -j "$(nproc 2>/dev/null || echo 2)" --target sitenav_cli
  SITENAV=build/release/bin/sitenav
fi
mkdir -p "$OUT" "$IMG"
# REPORT_ONLY=1: rewrite docs/EXPERIMENTS.md from the JSON already in $OUT (no runs).
if [[ -z ${REPORT_ONLY:-} ]]; then

SCENARIOS=(fig15a_parallel_gps1 fig15b_parallel_gps1 fig15c_parallel_gps2 fig15d_parallel_gps5
           fig16_passages_gps1 fig17_passages_gps2 fig18_passages_gps5 fig19_passages_gps1_yaw20)
for s in "${SCENARIOS[@]}"; do
  for mode in simple ekf; do
    name=$s; [[ $mode == ekf ]] && name=${s}_ekf
    start=$(date +%s.%N)
    # exit 1 = some run did not reach the target: a result, not a failure of the script
    seed_opt=(); [[ -n $SEED ]] && seed_opt=(--seed "$SEED")
    "$SITENAV" simulate "scenarios/paper/$name.yaml" --runs "$RUNS" "${seed_opt[@]}" \
      --threads "$THREADS" -o "$OUT/$name.json" >"$OUT/$name.txt" || [[ $? -eq 1 ]]
    end=$(date +%s.%N)
    echo "$name $(python3 -c "print(f'{$end - $start:.2f}')")" >>"$OUT/wall_times.txt.new"
    echo "$name: $(cat "$OUT/$name.txt")" >&2
    # Representative run: the one whose final position error is the median; its seed alone
    # reproduces it as a single run (with trace, estimates and GPS fixes for the picture).
    rep=$(python3 - "$OUT/$name.json" <<'PY'
import json, sys
runs = json.load(open(sys.argv[1]))["runs"]
order = sorted(range(len(runs)), key=lambda i: runs[i]["final_position_error_m"])
print(runs[order[(len(order) - 1) // 2]]["seed"])
PY
)
    "$SITENAV" simulate "scenarios/paper/$name.yaml" --seed "$rep" -o "$OUT/${name}_rep.json" \
      --image "$IMG/exp_$name.png" >/dev/null || [[ $? -eq 1 ]]
    echo "$rep" >"$OUT/${name}_rep_seed.txt"
  done
done
mv "$OUT/wall_times.txt.new" "$OUT/wall_times.txt"
fi

python3 - "$OUT" "$RUNS" "${SEED:-scenario}" "$(nproc 2>/dev/null || echo 2)" <<'PY'
import json, math, os, sys
out, runs_n, seed, cores = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
walls = dict(l.split() for l in open(os.path.join(out, "wall_times.txt")))

def load(name):
    return json.load(open(os.path.join(out, name + ".json")))

def good(d, pos=1.0, head=5.0):
    return sum(1 for r in d["runs"] if r["status"] == "reached"
               and r["final_position_error_m"] <= pos and r["final_heading_error_deg"] <= head)

def f(x, n=2):
    return "–" if x is None else f"{x:.{n}f}"

figs = [
  ("fig15a_parallel_gps1", "Fig. 15a", "parallel move, GPS σ 1 m, yaw 0.25°",
   "arrives with a small deviation from the target"),
  ("fig15b_parallel_gps1", "Fig. 15b", "parallel move, GPS σ 1 m, yaw 0.25° (second run)",
   "arrives; the deviation differs from run to run"),
  ("fig15c_parallel_gps2", "Fig. 15c", "parallel move, GPS σ 2 m, yaw 0.25°",
   "arrives with a visibly larger deviation"),
  ("fig15d_parallel_gps5", "Fig. 15d", "parallel move, GPS σ 5 m, yaw 0.25°",
   "fails: the manoeuvre cannot be completed"),
  ("fig16_passages_gps1", "Fig. 16", "long drive through passages, GPS σ 1 m, yaw 0.25°",
   "arrives, path close to the exact-localization one"),
  ("fig17_passages_gps2", "Fig. 17", "long drive through passages, GPS σ 2 m, yaw 0.25°",
   "arrives, path more wavy"),
  ("fig18_passages_gps5", "Fig. 18", "long drive through passages, GPS σ 5 m, yaw 0.25°",
   "still arrives, strongly wavy path, no contact with real obstacles"),
  ("fig19_passages_gps1_yaw20", "Fig. 19", "long drive, GPS σ 1 m, yaw noise 20°",
   "arrives; orientation noise matters far less than position noise"),
]
D = {}
for name, *_ in figs:
    D[name] = load(name)
    D[name + "_ekf"] = load(name + "_ekf")

L = []
L.append("# Experiments: noisy localization (paper section IV, Figs. 15-19)\n")
L.append("Held-out manoeuvres under correlated GNSS, RTK with float episodes and outages, and white "
         "noise, with `simple` and `ekf`: the targets below, every table in "
         "[benchmarks/closed_loop.md](benchmarks/closed_loop.md) (`scripts/closed-loop-eval.sh`).\n")
# The held-out targets, as docs/benchmarks/closed_loop.md states them (made by closed-loop-eval.sh).
import pathlib, re
cl = pathlib.Path("docs/benchmarks/closed_loop.md").read_text()
m = re.search(r"^## Targets \(issue 13\)(.*?)^## Tables", cl, re.S | re.M)
if m:
    made = re.search(r"^Made by (`[^`]*`)", cl, re.M)
    L.append("## Held-out manoeuvres: targets of issue 13" + m.group(1).rstrip() + "\n")
    if made:
        L.append("Command: " + made.group(1) + "; seeds, families and every column: "
                 "[benchmarks/closed_loop.md](benchmarks/closed_loop.md).\n")
# Changing sites (issues 16 and 24), as docs/benchmarks/live.md states them (made by live-eval.sh).
lv = pathlib.Path("docs/benchmarks/live.md")
if lv.exists():
    lt = lv.read_text()
    m = re.search(r"^## Targets on the held-out seeds(.*?)^## Tables", lt, re.S | re.M)
    made = re.search(r"^Made by (`[^`]*`)", lt, re.M)
    if m:
        L.append("## Changing sites: targets on the held-out seeds" + m.group(1).rstrip() + "\n")
        if made:
            L.append("Command: " + made.group(1) + "; families, seeds and every column: "
                     "[benchmarks/live.md](benchmarks/live.md); how the Navigator works: "
                     "[NAVIGATION.md](NAVIGATION.md).\n")
L.append("Generated by `scripts/experiments.sh` (do not edit by hand). Every scenario of "
         "`scenarios/paper/fig15*`-`fig19*` is driven "
         f"{runs_n} times (`sitenav simulate S.yaml --runs {runs_n}`" + ("" if seed == "scenario" else f" --seed {seed}") +
         "; run *i* uses seed mixSeed(base, i), base = the scenario's `simulation.seed`" + ("" if seed == "scenario" else " overridden") + ") with the paper's `simple` localization (latest GPS fix + latest "
         "IMU yaw) and with the `ekf` (odometry + gyro prediction, GPS + IMU yaw correction, see "
         "[LOCALIZATION.md](LOCALIZATION.md)). GPS: white Gaussian noise at 10 Hz; IMU yaw at 50 Hz; "
         "odometry and gyro at 50 Hz with the default noise (0.02 m/s, 0.002 rad/s). "
         "The trajectory is planned once per scenario from the start pose, as the paper's machine did; "
         "each run only redraws the sensor noise. Errors are of the TRUE final pose against the target; "
         "clearance is the true footprint against the original (ungrown) map.\n")
L.append("`reached` = the follower stopped within its tolerances (0.3 m, 3° by its own estimate); "
         "`good` = reached AND true final error <= 1.0 m AND <= 5°. The follower reads the measured "
         "(noisy) wheel odometry speed in the noisy modes, and its lateral-error abort is max(3 m, 6σ) with "
         "σ the estimate's own standard deviation across the path (no per-scenario widening). With a "
         "filtered estimate it stops 8 m before the target and holds until the estimate has settled "
         "(see below and [TRACKING.md](TRACKING.md)); `simple` reports its raw sensor noise as its "
         "covariance and never holds. The `simple` scenarios run the paper's follower (`uncertainty_k: 0`, "
         "`max_corrections: 0`); the `ekf` ones ours, which never drives where its footprint grown by 3σ "
         "of the estimate does not fit and re-approaches the target until it is within the vehicle's "
         "arrival tolerance (see [TRACKING.md](TRACKING.md)).\n")

# ---- targets ----------------------------------------------------------------------------------
def ok(b): return "**met**" if b else "**not met**"
t = []
d = D["fig15d_parallel_gps5_ekf"]; g = good(d)
t.append(("parallel move σ 5 m: reached, <= 1.0 m and <= 5° in >= 95 of 100 runs",
          f"{g} of {len(d['runs'])}", ok(g >= 0.95 * len(d["runs"]))))
for n in ("fig15a_parallel_gps1_ekf", "fig15b_parallel_gps1_ekf"):
    p95 = D[n]["summary"]["final_position_error_m"]["p95"]
    t.append((f"parallel move σ 1 m ({n.split('_')[0]}): final position error p95 <= 0.3 m",
              f"p95 {p95:.3f} m", ok(p95 <= 0.3)))
d = D["fig18_passages_gps5_ekf"]
t.append(("long drive σ 5 m: no contact in any run",
          f"{d['summary']['contacts']} contacts, min clearance {d['summary']['min_clearance_m']:.2f} m",
          ok(d["summary"]["contacts"] == 0)))
a = D["fig16_passages_gps1_ekf"]["summary"]["final_position_error_m"]
b = D["fig19_passages_gps1_yaw20_ekf"]["summary"]["final_position_error_m"]
r50, r95 = b["p50"] / a["p50"], b["p95"] / a["p95"]
t.append(("long drive σ 1 m, yaw 20° vs 0.25°: final error within 20 % (p50 and p95)",
          f"p50 {b['p50']:.3f} vs {a['p50']:.3f} m (×{r50:.2f}), p95 {b['p95']:.3f} vs {a['p95']:.3f} m (×{r95:.2f})",
          ok(r50 <= 1.2 and r95 <= 1.2)))
L.append("## Targets (ekf, white GPS at 10 Hz, 0.25° IMU unless stated)\n")
L.append("| target | result | |\n|---|---|---|")
for row in t: L.append("| " + " | ".join(row) + " |")
L.append("")

def med(v):
    v = sorted(v); n = len(v)
    return 0.5 * (v[(n - 1) // 2] + v[n // 2]) if v else float("nan")
def split(n):
    """Median filter error at the stop (|estimate - truth|) and median final error (truth - goal)."""
    rs = D[n]["runs"]
    est = [math.hypot(r["final_estimate"][0] - r["final_pose"][0], r["final_estimate"][1] - r["final_pose"][1]) for r in rs]
    yaw = [abs(math.degrees(math.remainder(r["final_estimate"][2] - r["final_pose"][2], 2 * math.pi))) for r in rs]
    return med(est), med(yaw), med([r["final_position_error_m"] for r in rs]), med([r["final_heading_error_deg"] for r in rs])
e16, y16, f16, h16 = split("fig16_passages_gps1_ekf")
e19, y19, f19, h19 = split("fig19_passages_gps1_yaw20_ekf")
d16 = D["fig16_passages_gps1_ekf"]["summary"]["mean_duration_s"]
d19 = D["fig19_passages_gps1_yaw20_ekf"]["summary"]["mean_duration_s"]
L.append("Where the final error of the long drive comes from (ekf, medians over the runs): with 0.25° "
         f"yaw noise the filter is {e16:.3f} m / {y16:.2f}° off the truth when the machine stops and the "
         f"final error is {f16:.3f} m / {h16:.2f}°; with 20° yaw noise the filter is {e19:.3f} m / {y19:.2f}° "
         f"off and the final error is {f19:.3f} m / {h19:.2f}°. While it drives at 1.4 m/s, a heading "
         "known only to about 0.15° (20° IMU averaged with the gyro and the GPS track) carries the "
         "estimate sideways faster than 1 m fixes can correct it, so at the end of the drive the 20° "
         "filter is up to 0.2-0.3 m off across the path. Three things make the arrival nearly independent of "
         "that: (1) the follower stops 8 m before the target and holds while the fixes average the "
         "position down (the EKF's slip model is per metre driven and it detects the standstill from "
         "the odometry, so standing shrinks its covariance and neither odometry nor gyro noise is "
         "integrated); it holds until the predicted standard deviation ON ARRIVAL across the path, "
         "sqrt(J P J^T) with J = (normal, remaining distance) — the heading error times the distance "
         "still to drive — is below 0.04 m (at most 120 s); a poorer heading therefore holds longer "
         f"(mean duration {d16:.0f} s with 0.25°, {d19:.0f} s with 20°); (2) it then drives the last 8 m at "
         "0.5 m/s and corrects the lateral offset the settled estimate revealed; (3) the standstill test "
         "reads the averaged measured odometry speed, so a noisy sample cannot fake a standstill, and "
         "the stop prediction the smaller of sample and average (the average lags while braking).\n")

# ---- the paper's trends with simple ---------------------------------------------------------
def s(n, k="final_position_error_m", q="p50"): return D[n]["summary"][k][q]
L.append("## The paper's trends with `simple`\n")
L.append("| | σ 1 m | σ 2 m | σ 5 m |\n|---|---|---|---|")
L.append("| parallel move: final position error p50 [m] | "
         f"{s('fig15a_parallel_gps1'):.2f} | {s('fig15c_parallel_gps2'):.2f} | {s('fig15d_parallel_gps5'):.2f} |")
L.append("| parallel move: final heading error p50 [°] | "
         f"{s('fig15a_parallel_gps1','final_heading_error_deg'):.1f} | {s('fig15c_parallel_gps2','final_heading_error_deg'):.1f} | {s('fig15d_parallel_gps5','final_heading_error_deg'):.1f} |")
L.append("| parallel move: good runs | "
         f"{good(D['fig15a_parallel_gps1'])} | {good(D['fig15c_parallel_gps2'])} | {good(D['fig15d_parallel_gps5'])} |")
L.append("| long drive: final position error p50 [m] | "
         f"{s('fig16_passages_gps1'):.2f} | {s('fig17_passages_gps2'):.2f} | {s('fig18_passages_gps5'):.2f} |")
L.append("| long drive: RMS lateral error p50 [m] | "
         f"{s('fig16_passages_gps1','rms_lateral_error_m'):.2f} | {s('fig17_passages_gps2','rms_lateral_error_m'):.2f} | {s('fig18_passages_gps5','rms_lateral_error_m'):.2f} |")
L.append("| long drive: runs with contact | "
         + " | ".join(str(D[n]['summary']['contacts']) for n in ('fig16_passages_gps1','fig17_passages_gps2','fig18_passages_gps5')) + " |")
L.append("")
y = D["fig19_passages_gps1_yaw20"]["summary"]; x1 = D["fig16_passages_gps1"]["summary"]; x2 = D["fig17_passages_gps2"]["summary"]
L.append("Orientation against position noise (long drive, `simple`): raising the yaw noise from 0.25° "
         f"to 20° moves the median final error from {x1['final_position_error_m']['p50']:.2f} m to "
         f"{y['final_position_error_m']['p50']:.2f} m and the median RMS lateral error from "
         f"{x1['rms_lateral_error_m']['p50']:.2f} m to {y['rms_lateral_error_m']['p50']:.2f} m; raising the "
         f"GPS noise from 1 m to 2 m moves them to {x2['final_position_error_m']['p50']:.2f} m and "
         f"{x2['rms_lateral_error_m']['p50']:.2f} m.\n")

# ---- per figure -------------------------------------------------------------------------------
def counts(d):
    c = d["summary"]["status_counts"]
    return ", ".join(f"{k} {v}" for k, v in c.items() if v)

rows = [("reached / runs", lambda d: f"{d['summary']['reached']} / {d['summary']['runs']}"),
        ("good (<= 1 m, <= 5°)", lambda d: str(good(d))),
        ("statuses", counts),
        ("final position error p50 / p95 / max [m]", lambda d: " / ".join(f(d['summary']['final_position_error_m'][q]) for q in ('p50','p95','max'))),
        ("final heading error p50 / p95 / max [°]", lambda d: " / ".join(f(d['summary']['final_heading_error_deg'][q], 1) for q in ('p50','p95','max'))),
        ("RMS lateral error p50 / p95 [m]", lambda d: " / ".join(f(d['summary']['rms_lateral_error_m'][q]) for q in ('p50','p95'))),
        ("max lateral error p95 / max [m]", lambda d: " / ".join(f(d['summary']['max_lateral_error_m'][q]) for q in ('p95','max'))),
        ("min clearance (all runs) [m]", lambda d: f(d['summary']['min_clearance_m'])),
        ("runs with contact", lambda d: str(d['summary']['contacts'])),
        ("mean duration [s]", lambda d: f(d['summary']['mean_duration_s'], 1))]
for name, fig, what, finding in figs:
    a, b = D[name], D[name + "_ekf"]
    L.append(f"## {fig}: {what}\n")
    L.append(f"**Paper:** {finding}.  ")
    L.append(f"Scenarios: `scenarios/paper/{name}.yaml` (simple), `scenarios/paper/{name}_ekf.yaml` (ekf); "
             f"{runs_n} runs each ({walls.get(name, '?')} s and {walls.get(name + '_ekf', '?')} s wall time on {cores} cores).\n")
    L.append("| | simple (paper) | ekf |\n|---|---|---|")
    for label, fn in rows: L.append(f"| {label} | {fn(a)} | {fn(b)} |")
    L.append("")
    ra = open(os.path.join(out, name + "_rep_seed.txt")).read().strip()
    rb = open(os.path.join(out, name + "_ekf_rep_seed.txt")).read().strip()
    L.append(f"Representative runs (median final error; `--seed {ra}` / `--seed {rb}` reproduce them): "
             "true rear-axle path pink, estimate teal, GPS fixes grey.\n")
    L.append(f"| simple | ekf |\n|---|---|\n| ![{name} simple](img/exp_{name}.png) | ![{name} ekf](img/exp_{name}_ekf.png) |\n")

open("docs/EXPERIMENTS.md", "w").write("\n".join(L) + "\n")
print("wrote docs/EXPERIMENTS.md")
PY
