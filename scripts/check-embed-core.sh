#!/usr/bin/env bash
# find_package(sitenav COMPONENTS core) needs Eigen alone and brings C++20: examples/embed_core
# (no CMAKE_CXX_STANDARD of its own) is configured with every dependency of io and render made
# unfindable (CMAKE_DISABLE_FIND_PACKAGE_*), built and run; asking for io the same way must fail
# and name what io needs. Usage: check-embed-core.sh PREFIX BUILD_DIR
set -euo pipefail
prefix=$(cd "${1:?install prefix}" && pwd); build=${2:?build dir}
root=$(cd "$(dirname "$0")/.." && pwd)
no_deps=(-DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON
         -DCMAKE_DISABLE_FIND_PACKAGE_PNG=ON -DCMAKE_DISABLE_FIND_PACKAGE_ZLIB=ON
         -DCMAKE_DISABLE_FIND_PACKAGE_PkgConfig=ON)
rm -rf "$build" "$build-io"
cmake -S "$root/examples/embed_core" -B "$build" -DCMAKE_PREFIX_PATH="$prefix" "${no_deps[@]}" > "$build.log" 2>&1 ||
  { cat "$build.log"; echo "embed-core: find_package(sitenav COMPONENTS core) failed without io's dependencies"; exit 1; }
cmake --build "$build" -- --no-print-directory > "$build.log" 2>&1 ||
  { cat "$build.log"; echo "embed-core: the core-only consumer did not build (C++20 from the target?)"; exit 1; }
out=$("$build/plan_demo")
echo "$out" | sed 's/^/embed-core: /'
[[ $(grep -c ' ok ' <<< "$out") -ge 2 ]] || { echo "embed-core: the demo jobs did not plan"; exit 1; }
if cmake -S "$root/examples/embed_core" -B "$build-io" -DCMAKE_PREFIX_PATH="$prefix" \
     -DSITENAV_COMPONENTS="core;io" "${no_deps[@]}" > "$build-io.log" 2>&1; then
  echo "embed-core: COMPONENTS io was found although its dependencies were disabled"; exit 1
fi
grep -q "component 'io' needs yaml-cpp" "$build-io.log" ||
  { cat "$build-io.log"; echo "embed-core: the io failure does not name its dependencies"; exit 1; }
echo "embed-core: core alone ok (Eigen only, C++20 from the target); io without its dependencies refused"
