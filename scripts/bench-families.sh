#!/usr/bin/env bash
# Issue 28 point 5: sitenav against OMPL RRTConnect and BIT* across machines and resolutions
# (bench/peers/peer_compare --sets indoor,parking,truck,thor_res), summarised per family by
# scripts/summarize_families.py into BUILD_DIR/peers/families.md (and printed).
# Usage: scripts/bench-families.sh BUILD_DIR SET_SEED [peer_compare flags]
#   Tune on some --set-seed values, report on others (held out). Given flags replace the
#   defaults below (--set-seed and --out are always set here). The ROS maps are read from
#   $SITENAV_DATA/ros_maps (default ../shared/data/ros_maps); without them `indoor` has the
#   generated floors only.
# Defaults (520-553 s on the shared 2-core machine at load 4-6): 20 queries per family and cell size over 4 maps;
# RRTConnect with 5 s, BIT* with 1 s on every query and 5 s on the first 10 of each family.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:?usage: bench-families.sh BUILD_DIR SET_SEED [peer_compare flags]}"
seed="${2:?usage: bench-families.sh BUILD_DIR SET_SEED [peer_compare flags]}"
shift 2
bin="$build/bin/peer_compare"
if [[ ! -x "$bin" ]]; then
  echo "bench-families: $bin not built (OMPL missing? run scripts/install-deps.sh --bench)" >&2
  exit 1
fi
export SITENAV_DATA="${SITENAV_DATA:-$root/../shared/data}"
out_dir="$build/peers"
mkdir -p "$out_dir"
"$bin" --self-check --sets indoor
if (($# > 0)); then
  flags=("$@")
else
  flags=(--sets indoor,parking,truck,thor_res --planners sitenav,rrtconnect,bitstar
         --ompl-budgets rrtconnect=5,bitstar=1:5 --budget-queries 5=10 --family-queries 20
         --family-maps 4 --seed 1)
fi
csv="$out_dir/family_runs_$seed.csv"
md="$out_dir/families_$seed.md"
echo "bench-families: $bin ${flags[*]} --set-seed $seed --out $csv" >&2
load_start=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo "?")
t0=$(date +%s)
"$bin" "${flags[@]}" --set-seed "$seed" --out "$csv"
t1=$(date +%s)
load_end=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo "?")
{
  echo "Command: \`scripts/bench-families.sh $build $seed${*:+ $*}\` = \`$bin ${flags[*]} --set-seed $seed --out $csv\`"
  echo
  echo "git $(git -C "$root" rev-parse --short HEAD)$(git -C "$root" diff --quiet HEAD -- bench scripts vehicles src include || echo ' (with uncommitted changes)'); $(nproc) cores, $(uname -sr); $(date -u '+%Y-%m-%d %H:%M UTC'). The run took $((t1 - t0)) s; load average (1, 5, 15 min) $load_start at its start, $load_end at its end."
  echo
  python3 "$root/scripts/summarize_families.py" "$csv"
} > "$md"
cat "$md"
