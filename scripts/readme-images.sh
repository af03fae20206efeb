#!/usr/bin/env bash
# Regenerates the pictures of README.md and docs/TRAJECTORY.md in docs/img/ with the CLI, so that
# none is ever made by hand: the plan and the closed-loop drive of each exact-localization
# paper scenario (Figs. 11-14), the built-in demo site, and the small robot on the ROS depot map
# (when ../shared/data or $SITENAV_DATA has it). The noisy experiments' pictures (exp_*.png)
# come from scripts/experiments.sh.
#   scripts/readme-images.sh [SITENAV]      (default build/release/bin/sitenav; `make readme-images`)
set -euo pipefail
cd "$(dirname "$0")/.."
SITENAV=${1:-build/release/bin/sitenav}
IMG=docs/img
[[ -x "$SITENAV" ]] || { echo "readme-images: $SITENAV is not built (make build)" >&2; exit 2; }
mkdir -p "$IMG"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# The plan of each paper scenario, its start and goal read from the scenario file.
pose() {  # scenario key -> x,y,yaw_deg
  python3 - "$1" "$2" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
m = re.search(r"^%s:\s*\{\s*x:\s*([-0-9.]+),\s*y:\s*([-0-9.]+),\s*yaw_deg:\s*([-0-9.]+)\s*\}" % sys.argv[2], text, re.M)
print("%s,%s,%s" % m.groups())
PY
}
for s in fig11_forward_open fig12a_around_obstacle fig12b_passages fig13_parallel fig14_parallel_rotated; do
  scen=scenarios/paper/$s.yaml
  map=scenarios/paper/$(sed -n 's/^map: *//p' "$scen")
  "$SITENAV" plan --map "$map" --start "$(pose "$scen" start)" --goal "$(pose "$scen" goal)" \
    --image "$IMG/plan_$s.png" > /dev/null || true
  "$SITENAV" simulate "$scen" --image "$IMG/sim_$s.png" > /dev/null || true
  echo "readme-images: $IMG/plan_$s.png $IMG/sim_$s.png"
done

# The built-in demo site (make demo draws the same pictures into out/).
"$SITENAV" demo --out-dir "$tmp/demo" > /dev/null
cp "$tmp"/demo/demo_*.png "$IMG/"
echo "readme-images: $IMG/demo_*.png"

# The small robot on a ROS map, as in the README.
data=${SITENAV_DATA:-../shared/data}
if [[ -f "$data/ros_maps/depot.yaml" ]]; then
  "$SITENAV" plan --map "$data/ros_maps/depot.yaml" --vehicle vehicles/small_robot.yaml \
    --start 5,5,0 --goal 11,8,90 --image "$IMG/plan_depot_small_robot.png" > /dev/null || true
  echo "readme-images: $IMG/plan_depot_small_robot.png"
else
  echo "readme-images: $data/ros_maps/depot.yaml not found, plan_depot_small_robot.png left as it is" >&2
fi
