#!/usr/bin/env bash
# Installs the npm packages of the MCAP read-back test (tests/mcap/package.json, pinned by its
# package-lock.json) into DIR with `npm ci`, once: a stamp of the lock file's hash makes it a
# no-op until the lock changes. Exit 77 (CTest: skipped) with a clear message only when npm
# cannot reach its registry; any other failure fails. Usage: npm-test-deps.sh DIR
set -uo pipefail
dir=${1:?install folder}
root=$(cd "$(dirname "$0")/.." && pwd)
lock="$root/tests/mcap/package-lock.json"
stamp="$dir/.lock.sha256"
want=$(sha256sum "$lock" | cut -d' ' -f1)
if [[ -f "$stamp" && "$(cat "$stamp")" == "$want" && -d "$dir/node_modules/@mcap/core" ]]; then
  exit 0
fi
for tool in node npm; do
  command -v "$tool" > /dev/null || { echo "npm-test-deps: $tool not found (scripts/install-deps.sh installs it)"; exit 1; }
done
mkdir -p "$dir"
cp "$root/tests/mcap/package.json" "$lock" "$dir/"
if ! (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error > "$dir/npm-ci.log" 2>&1); then
  if ! timeout 60 npm ping > /dev/null 2>&1; then
    echo "npm-test-deps: SKIPPED: npm cannot reach its registry ($(npm config get registry)); see $dir/npm-ci.log"
    exit 77
  fi
  cat "$dir/npm-ci.log"
  echo "npm-test-deps: npm ci failed in $dir although the registry answers"
  exit 1
fi
echo "$want" > "$stamp"
echo "npm-test-deps: installed $(cd "$dir" && ls node_modules | tr '\n' ' ')into $dir"
