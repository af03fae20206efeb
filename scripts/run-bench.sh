#!/usr/bin/env bash
# Runs every benchmark binary of a bench build (bench_* in DIR/bin, the peers included) and
# writes each one's console and JSON output to DIR/results/. Usage: run-bench.sh build/bench
set -euo pipefail
dir=${1:?bench build dir, e.g. build/bench}
out="$dir/results"
mkdir -p "$out"
n=0
for b in "$dir"/bin/bench_*; do
  [[ -x "$b" && -f "$b" ]] || continue
  name=$(basename "$b")
  echo "bench: $name"
  "$b" --benchmark_out="$out/$name.json" --benchmark_out_format=json | tee "$out/$name.txt"
  n=$((n + 1))
done
bash "$(dirname "${BASH_SOURCE[0]}")/bench-peers.sh" "$dir"  # sitenav vs OMPL -> docs/benchmarks/peers.md
echo "bench: $n binaries, results in $out"
