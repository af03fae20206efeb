#!/usr/bin/env bash
# sitenav against its peers (issue 7): runs bench/peers/peer_compare on every problem set and
# summarises the per-run CSV into docs/benchmarks/peers.md. Called by scripts/run-bench.sh.
# Usage: scripts/bench-peers.sh BUILD_DIR [extra peer_compare flags, e.g. --site-queries 10]
# The defaults keep the whole run near 15 minutes on one core: 100 site queries with the 0.1 s and
# 1 s budgets, the first 20 of them also with 5 s; 5 variants of each parallel move; all 20 TPCAP
# cases with every budget.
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
args=(--out "$out_dir/peer_runs.csv" --sets sites,parallel,tpcap --budgets 0.1,1,5 --slow-from 5
      --site-queries 100 --site-slow 20 --parallel-variants 5 --tpcap-res 0.1 --seed 1 "$@")
echo "bench-peers: $bin ${args[*]}" >&2
"$bin" "${args[@]}"
python3 "$root/scripts/summarize_peers.py" "$out_dir/peer_runs.csv" "$root/docs/benchmarks/peers.md" \
  --command "make bench  # = scripts/bench-peers.sh $build $*, i.e. peer_compare ${args[*]}"
