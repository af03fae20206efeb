#!/usr/bin/env bash
# Runs a command (a build that runs ThreadSanitizer binaries, ctest) so that ThreadSanitizer can
# map its shadow memory: on kernels whose mmap randomisation is wider than the sanitizer's
# layout allows (vm.mmap_rnd_bits > 28, e.g. 32 on recent distributions) it fails with
# "unexpected memory mapping"; `setarch -R` (no address-space randomisation, inherited by the
# children) avoids it. Where setarch -R is not allowed (some containers' seccomp profiles) the
# command runs as it is.
set -euo pipefail
if (( $# == 0 )); then echo "usage: run-tsan.sh COMMAND [ARG ...]" >&2; exit 2; fi
if setarch "$(uname -m)" -R true 2> /dev/null; then
  exec setarch "$(uname -m)" -R "$@"
fi
bits=$(cat /proc/sys/vm/mmap_rnd_bits 2> /dev/null || echo unknown)
echo "run-tsan.sh: setarch -R is not allowed here; running as is (vm.mmap_rnd_bits: $bits)" >&2
exec "$@"
