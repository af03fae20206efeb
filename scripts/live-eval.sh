#!/usr/bin/env bash
# Evaluation on generated changing sites (issue 16, docs/EXPERIMENTS.md "Changing sites"): the six
# families of navigation/live_scenarios.hpp, seeds FIRST..LAST, RUNS seeded runs each, under the
# localization templates of scenarios/heldout (the mover families also with the movers' plans
# published, and once with a 60 m perception range). Usage:
#   scripts/live-eval.sh BUILD_DIR FIRST LAST RUNS [OUT.md]
set -euo pipefail
build=${1:?build dir}; first=${2:?first seed}; last=${3:?last seed}; runs=${4:?runs}
out=${5:-/dev/stdout}
root=$(cd "$(dirname "$0")/.." && pwd)
{
  echo "Seeds $first-$last, $runs runs each, git $(git -C "$root" rev-parse --short HEAD)."
  for t in exact white1_ekf correlated_ekf rtk_ekf; do
    echo; echo "### $t"; echo
    "$build/bin/live_eval" --template "$root/scenarios/heldout/$t.yaml" --first-seed "$first" \
      --last-seed "$last" --runs "$runs" --threads 2
  done
  for t in exact correlated_ekf; do
    echo; echo "### $t, the movers' plans published"; echo
    "$build/bin/live_eval" --template "$root/scenarios/heldout/$t.yaml" --first-seed "$first" \
      --last-seed "$last" --runs "$runs" --threads 2 --families mover_crossing,mover_along \
      --plans-known
  done
  echo; echo "### exact, perception range 60 m"; echo
  "$build/bin/live_eval" --template "$root/scenarios/heldout/exact.yaml" --first-seed "$first" \
    --last-seed "$last" --runs "$runs" --threads 2 --perception-range-m 60
} > "$out"
