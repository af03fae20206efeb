#!/usr/bin/env bash
# The embedded example (examples/embed) and the installed CLI plan the same queries: the same
# status and the same length in metres (three decimals), with the default Thor, with a vehicle
# file whose margin differs from Thor's, with a planner file, and (when ../shared/data is there)
# the 0.5 m robot on the ROS depot map. plan_once refuses numbers that are not plain decimals.
# Usage: check-embed.sh PLAN_ONCE SITENAV
set -euo pipefail
embed=${1:?plan_once}; cli=${2:?sitenav}
root=$(cd "$(dirname "$0")/.." && pwd)
data=${SITENAV_DATA:-$root/../shared/data}
fig14="$root/scenarios/paper/maps/fig14_parallel_rotated.grid"
fig12b="$root/scenarios/paper/maps/fig12b_passages.grid"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
printf 'defaults: thor\nsafety_margin_m: 1.2\n' > "$tmp/wide_thor.yaml"
printf 'gear_change_cost: 5\ntrajectory: { curve_shortcut: false }\n' > "$tmp/paper_only.yaml"
pass=0 fail=0
# check MAP "sx sy syaw gx gy gyaw" [VEHICLE [PLANNER]]
check() {
  local map=$1 q=$2 vehicle=${3:-} planner=${4:-} sx sy syaw gx gy gyaw got want
  read -r sx sy syaw gx gy gyaw <<< "$q"
  local args=() cli_args=()
  if [[ -n "$vehicle" ]]; then args+=("$vehicle"); cli_args+=(--vehicle "$vehicle"); fi
  if [[ -n "$planner" ]]; then args+=("$planner"); cli_args+=(--config "$planner"); fi
  got=$("$embed" "$map" $sx $sy $syaw $gx $gy $gyaw "${args[@]}" || true)
  "$cli" plan --map "$map" --start "$sx,$sy,$syaw" --goal "$gx,$gy,$gyaw" "${cli_args[@]}" \
    -o "$tmp/plan.json" >/dev/null 2>&1 || true
  want=$(python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print("%s %.3f" % (j["status"], j["stats"]["length_m"]))' "$tmp/plan.json")
  if [[ "$got" == "$want" ]]; then pass=$((pass + 1)); echo "embed: $(basename "$map") '$q' ${vehicle:+$(basename "$vehicle") }${planner:+$(basename "$planner") }-> $got"
  else echo "embed: $(basename "$map") '$q' ${vehicle:+$vehicle }${planner:+$planner }: plan_once says '$got', the CLI '$want'"; fail=$((fail + 1)); fi
}
for q in "25 20 0 25 25 180" "25 20 0 40 30 90" "20 20 0 20 20 0" "25 20 0 0.5 0.5 0"; do
  check "$fig14" "$q"
done
# A margin of 1.2 m (Thor's is 0.25 m) changes this plan: 169.5 m instead of 176.0 m.
check "$fig12b" "10 10 0 150 60 90" "$tmp/wide_thor.yaml"
# The paper's method alone (a planner file): 54.0 m instead of 37.6 m.
check "$fig14" "25 20 0 25 25 180" "$root/vehicles/thor.yaml" "$tmp/paper_only.yaml"
if [[ -f "$data/ros_maps/depot.yaml" ]]; then
  # The issue's case: Thor's margins gave 31.467 m here, the robot's own (the CLI's) 33.561 m.
  check "$data/ros_maps/depot.yaml" "2 2 0 28 13 180" "$root/vehicles/small_robot.yaml"
  check "$data/ros_maps/depot.yaml" "5 5 0 11 8 90" "$root/vehicles/small_robot.yaml"
else
  echo "embed: $data/ros_maps/depot.yaml not found, the small-robot depot case skipped"
fi
# Strict numbers: 'abc' is no 0, and the message names the argument.
rc=0; err=$("$embed" "$fig14" abc 20 0 25 25 180 2>&1 >/dev/null) || rc=$?
if [[ $rc -eq 2 && "$err" == *"sx: not a plain decimal number: 'abc'"* ]]; then pass=$((pass + 1))
else echo "embed: plan_once with sx 'abc' exited $rc: $err"; fail=$((fail + 1)); fi
echo "embed: $pass passed, $fail failed"
(( fail == 0 ))
