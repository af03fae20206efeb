#!/usr/bin/env bash
# Held-out evaluation of the planner (docs/BENCHMARKS.md "Held-out manoeuvres"): generates the
# manoeuvres of seeds FIRST..LAST (never used while tuning: the tests and the tuning use seeds
# 1-100), plans every query once per process (`sitenav plan`) and every map's queries in one
# batch (`sitenav plan --queries`), and prints a Markdown summary.
# Usage: scripts/heldout-eval.sh BENCH_BUILD_DIR [FIRST LAST] [OUT_DIR]
set -euo pipefail
dir=${1:?bench build dir, e.g. build/bench}
first=${2:-1001}; last=${3:-1030}
out=${4:-$dir/heldout}
cli="$dir/bin/sitenav"
# Optional planner settings for every query (PLANNER_CONFIG=file.yaml).
cfg=(); [[ -n "${PLANNER_CONFIG:-}" ]] && cfg=(--config "$PLANNER_CONFIG")
[[ -x "$cli" ]] || cli="$(dirname "$dir")/release/bin/sitenav"
rm -rf "$out"; mkdir -p "$out"
"$dir/bin/heldout_export" "$out" "$first" "$last" 10 >&2
results="$out/results.csv"
echo "family,seed,mode,index,status,reason,strategy,planning_time_ms,length_m" > "$results"
total=$(($(wc -l < "$out/manifest.csv") - 1)); k=0
while IFS=, read -r family seed map queries; do
  [[ "$family" == family ]] && continue
  k=$((k + 1)); [[ -t 2 ]] && printf '\r%d/%d maps' "$k" "$total" >&2
  # One query per process.
  i=0
  while IFS=, read -r sx sy syaw gx gy gyaw; do
    [[ "$sx" == sx ]] && continue
    "$cli" plan "${cfg[@]}" --map "$out/$map" --start "$sx,$sy,$syaw" --goal "$gx,$gy,$gyaw" -o "$out/one.json" >/dev/null 2>&1 || true
    python3 - "$out/one.json" "$family" "$seed" "$i" >> "$results" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); s = j["stats"]
print(f"{sys.argv[2]},{sys.argv[3]},process,{sys.argv[4]},{j['status']},{j['reason']},{s['strategy']},{s['planning_time_ms']:.3f},{s['length_m']:.3f}")
PY
    i=$((i + 1))
  done < "$out/$queries"
  # The map's queries in one batch (the site prepared once).
  "$cli" plan "${cfg[@]}" --map "$out/$map" --queries "$out/$queries" --csv "$out/batch.csv" >/dev/null 2>&1
  tail -n +2 "$out/batch.csv" | while IFS=, read -r index status reason length ms strategy rest; do
    echo "$family,$seed,batch,$index,$status,$reason,$strategy,$ms,$length"
  done >> "$results"
done < "$out/manifest.csv"
[[ -t 2 ]] && echo >&2
python3 - "$results" "$first" "$last" <<'PY'
import csv, sys, statistics
rows = list(csv.DictReader(open(sys.argv[1])))
def pct(v, p):
    v = sorted(v); return v[min(len(v) - 1, int(round(p / 100 * (len(v) - 1))))] if v else float("nan")
print(f"Held-out seeds {sys.argv[2]}-{sys.argv[3]} (never used while tuning), default settings, time budget 1 s.\n")
print("| family | mode | queries | ok | other statuses | median ms | p95 ms | max ms | strategies of the ok plans |")
print("|---|---|---|---|---|---|---|---|---|")
for fam in ["parallel", "bay", "dead_end", "yard", "all"]:
    for mode in ["process", "batch"]:
        r = [x for x in rows if x["mode"] == mode and (fam == "all" or x["family"] == fam)]
        if not r: continue
        t = [float(x["planning_time_ms"]) for x in r]
        ok = [x for x in r if x["status"] == "ok"]
        other = {}
        for x in r:
            if x["status"] != "ok": other[f"{x['status']}/{x['reason']}"] = other.get(f"{x['status']}/{x['reason']}", 0) + 1
        strat = {}
        for x in ok: strat[x["strategy"]] = strat.get(x["strategy"], 0) + 1
        fmt = lambda d: ", ".join(f"{k} {v}" for k, v in sorted(d.items())) or "-"
        print(f"| {fam} | {mode} | {len(r)} | {len(ok)} | {fmt(other)} | {statistics.median(t):.2f} | {pct(t, 95):.2f} | {max(t):.1f} | {fmt(strat)} |")
PY
