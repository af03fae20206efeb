#!/usr/bin/env bash
# sitenav against its peers (issue 7): runs bench/peers/peer_compare on every problem set and
# summarises the per-run CSV into docs/benchmarks/peers.md. Called by scripts/run-bench.sh.
# Usage: scripts/bench-peers.sh BUILD_DIR [peer_compare flags]
#   Without flags it runs the full default comparison; given flags replace the defaults
#   (--out is always BUILD_DIR/peers/peer_runs.csv), e.g. a quick look:
#   scripts/bench-peers.sh build/bench --site-queries 10 --parallel-variants 1 --budgets 0.1,1
# Defaults (about 15 minutes on one core): sitenav and RRTConnect (all budgets) on 100 site
# queries; RRT* and BIT* with 0.1 s on all 100, 1 s on 50, 5 s on 10 of them (they always use their
# whole budget); 3 variants of each parallel move and all 20 TPCAP cases with every budget for
# everyone; the sitenav block/growth sweep on TPCAP.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:?usage: bench-peers.sh BUILD_DIR [peer_compare flags]}"
shift
bin="$build/bin/peer_compare"
if [[ ! -x "$bin" ]]; then
  echo "bench-peers: $bin not built (OMPL missing? run scripts/install-deps.sh --bench)" >&2
  exit 1
fi
out_dir="$build/peers"
mkdir -p "$out_dir"
"$bin" --self-check
if (($# > 0)); then
  flags=("$@")
else
  flags=(--sets sites,parallel,tpcap --budgets 0.1,1,5 --budget-queries 1=50,5=10
         --site-queries 100 --parallel-variants 3 --tpcap-res 0.1 --tpcap-sweep --seed 1)
fi
csv="$out_dir/peer_runs.csv"
echo "bench-peers: $bin ${flags[*]} --out $csv" >&2
load_start=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo "?")
t0=$(date +%s)
"$bin" "${flags[@]}" --out "$csv"
t1=$(date +%s)
load_end=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo "?")
python3 "$root/scripts/summarize_peers.py" "$csv" "$root/docs/benchmarks/peers.md" \
  --note "The run took $((t1 - t0)) s; load average (1, 5, 15 min) $load_start at its start, $load_end at its end (time-budgeted planners get less done on a busy machine)." \
  --command "scripts/bench-peers.sh $build${*:+ $*}   # (run by make bench) = $bin ${flags[*]} --out $csv"
