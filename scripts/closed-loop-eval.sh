#!/usr/bin/env bash
# Closed-loop evaluation on generated manoeuvres (issue 13, docs/EXPERIMENTS.md "Held-out
# manoeuvres"): every template of scenarios/heldout on the families parallel, bay, dead_end and
# long_drive, seeds FIRST..LAST, RUNS seeded runs each. Usage:
#   scripts/closed-loop-eval.sh BUILD_DIR FIRST LAST RUNS [OUT.md]
set -euo pipefail
build=${1:?build dir}; first=${2:?first seed}; last=${3:?last seed}; runs=${4:?runs}
out=${5:-/dev/stdout}
root=$(cd "$(dirname "$0")/.." && pwd)
{
  echo "Seeds $first-$last, $runs runs each, git $(git -C "$root" rev-parse --short HEAD)."
  for t in exact correlated_ekf correlated_simple rtk_ekf rtk_simple white1_ekf white5_ekf; do
    tol="--tolerance-m 0.10 --tolerance-deg 1"
    echo; echo "### $t"; echo
    "$build/bin/closed_loop_eval" --template "$root/scenarios/heldout/$t.yaml" \
      --families parallel,bay,dead_end,long_drive --first-seed "$first" --last-seed "$last" \
      --runs "$runs" --threads 2 --time-budget 30 $tol
  done
} > "$out"
