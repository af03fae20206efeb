#!/usr/bin/env bash
# The embedded example (examples/embed) and the installed CLI plan the same queries: the same
# status and the same length in metres (three decimals). Usage: check-embed.sh PLAN_ONCE SITENAV
set -euo pipefail
embed=${1:?plan_once}; cli=${2:?sitenav}
root=$(cd "$(dirname "$0")/.." && pwd)
map="$root/scenarios/paper/maps/fig14_parallel_rotated.grid"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
for q in "25 20 0 25 25 180" "25 20 0 40 30 90" "20 20 0 20 20 0" "25 20 0 0.5 0.5 0"; do
  read -r sx sy syaw gx gy gyaw <<< "$q"
  got=$("$embed" "$map" $sx $sy $syaw $gx $gy $gyaw || true)
  "$cli" plan --map "$map" --start "$sx,$sy,$syaw" --goal "$gx,$gy,$gyaw" -o "$tmp/plan.json" >/dev/null 2>&1 || true
  want=$(python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print("%s %.3f" % (j["status"], j["stats"]["length_m"]))' "$tmp/plan.json")
  if [[ "$got" == "$want" ]]; then pass=$((pass + 1)); else
    echo "embed: '$q': plan_once says '$got', the CLI '$want'"; fail=$((fail + 1)); fi
done
echo "embed: $pass passed, $fail failed"
(( fail == 0 ))
