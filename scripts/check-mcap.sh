#!/usr/bin/env bash
# MCAP logs read back by an independent reader (CTest McapFoxglove): the CLI's `plan --mcap`
# (an ok and a failed plan), `simulate --mcap` (a noisy EKF run; a changing site with a box that
# comes and goes and a mover) and the Python module's to_mcap() write files that Foxglove's
# @mcap/core reads, seeks and CRC-checks and whose every message is valid against
# @foxglove/schemas (tests/mcap/check_mcap.js). A corrupted copy must be refused (the checks
# bite). The npm packages are installed into NODE_DIR first (scripts/npm-test-deps.sh; exit 77 =
# skipped only when npm cannot reach its registry).
# Usage: check-mcap.sh SITENAV NODE_DIR [PYTHONPATH]
set -euo pipefail
cli=${1:?sitenav}; deps=${2:?node folder}; pypath=${3:-}
root=$(cd "$(dirname "$0")/.." && pwd)
rc=0; bash "$root/scripts/npm-test-deps.sh" "$deps" || rc=$?
(( rc == 0 )) || exit $rc
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
check() { NODE_PATH="$deps/node_modules" node "$root/tests/mcap/check_mcap.js" "$@"; }
fig14="$root/scenarios/paper/maps/fig14_parallel_rotated.grid"

"$cli" plan --map "$fig14" --start 25,20,0 --goal 25,25,180 --mcap "$tmp/plan.mcap" > /dev/null
check "$tmp/plan.mcap" /map=1 /plan=1 /tf=1 /machine=1 /events=1 /estimate=0 /movers=0 /boxes=0
"$cli" plan --map "$fig14" --start 4.5,2.5,0 --goal 25,25,180 --mcap "$tmp/failed.mcap" > /dev/null 2>&1 || true
check "$tmp/failed.mcap" /map=1 /plan=1 /events=1

"$cli" simulate "$root/scenarios/paper/fig15a_parallel_gps1_ekf.yaml" --mcap "$tmp/ekf.mcap" > /dev/null || true
check "$tmp/ekf.mcap" /map=1 /plan=1 '/tf>=100' '/machine>=100' '/estimate>=100' '/events>=2' --covariance

cat > "$tmp/changing.yaml" <<YAML
map: $root/scenarios/paper/maps/fig12b_passages.grid
start: { x: 15.0, y: 40.0, yaw_deg: 0 }
goal: { x: 125.0, y: 40.0, yaw_deg: 0 }
localization: { mode: ekf, gps_sigma_m: 0.5 }
simulation: { max_time_s: 600, seed: 2 }
events:
  - { t: 5.0, add_box: { x: 60.0, y: 40.0, yaw_deg: 0, length: 6.0, width: 10.0 } }
  - { t: 200.0, remove_box: 0 }
movers:
  - { length: 8.0, width: 3.0, speed: 2.0, start_t: 5.0, loop: true, path: [[100.0, 5.0], [100.0, 75.0]] }
YAML
"$cli" simulate "$tmp/changing.yaml" --mcap "$tmp/changing.mcap" > /dev/null || true
check "$tmp/changing.mcap" '/plan>=2' '/movers>=100' /boxes=2 '/events>=5' '/tf>=100'

if [[ -n "$pypath" ]]; then
  PYTHONPATH="$pypath" /usr/bin/python3 - "$root" "$tmp" <<'PY'
import math, sys
import sitenav
root, tmp = sys.argv[1], sys.argv[2]
m = sitenav.load_map(f"{root}/scenarios/paper/maps/fig13_parallel.grid")
sitenav.Planner(m).plan((25, 20, 0), (25, 25, math.pi)).to_mcap(f"{tmp}/py_plan.mcap")
r = sitenav.simulate(m, (25, 20, 0), (25, 25, 0), localization={"mode": "ekf", "gps_sigma_m": 1.0},
                     simulation={"seed": 3})
r.to_mcap(f"{tmp}/py_run.mcap")
PY
  check "$tmp/py_plan.mcap" /map=1 /plan=1
  check "$tmp/py_run.mcap" '/tf>=100' '/estimate>=100' --covariance
fi

# The checks bite: a byte changed inside a chunk is a CRC error.
cp "$tmp/ekf.mcap" "$tmp/corrupt.mcap"
size=$(stat -c %s "$tmp/corrupt.mcap")
printf 'X' | dd of="$tmp/corrupt.mcap" bs=1 seek=$((size / 2)) conv=notrunc 2> /dev/null
if check "$tmp/corrupt.mcap" > /dev/null 2>&1; then
  echo "check-mcap: a corrupted file passed the checks"; exit 1
fi
echo "check-mcap: every log read back and valid; a corrupted one refused"
