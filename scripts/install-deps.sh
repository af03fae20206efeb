#!/usr/bin/env bash
# Installs the Debian packages sitenav needs; idempotent (does nothing when all are present).
# Usage: scripts/install-deps.sh [--bench]   (--bench adds the peer libraries OMPL and Boost Graph)
set -euo pipefail
pkgs=(cmake make g++ clang clang-format lld pkg-config libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev
      libcli11-dev libcairo2-dev fonts-dejavu-core libpng-dev zlib1g-dev libgtest-dev libgmock-dev libbenchmark-dev
      python3 python3-dev pybind11-dev python3-numpy python3-pytest python3-jsonschema)
# Node and npm for the MCAP read-back test (an independent reader from npm): Debian's packages
# unless a node is installed already (e.g. NodeSource's, which carries its own npm).
command -v node > /dev/null || pkgs+=(nodejs)
command -v npm > /dev/null || pkgs+=(npm)
if [[ "${1:-}" == "--bench" ]]; then
  pkgs+=(libompl-dev libboost-graph-dev)
fi
missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} == 0)); then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
if [[ $(id -u) -eq 0 ]]; then SUDO=(); else SUDO=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -qq
"${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
