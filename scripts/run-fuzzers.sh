#!/usr/bin/env bash
# Runs every libFuzzer target in DIR for SECONDS each, starting from fuzz/corpus/<target>.
set -euo pipefail
dir=${1:?fuzzer dir}; secs=${2:-5}
root=$(cd "$(dirname "$0")/.." && pwd)
n=0
for f in "$dir"/fuzz_*; do
  [[ -x "$f" ]] || continue
  name=$(basename "$f")
  corpus_seed="$root/fuzz/corpus/${name#fuzz_}"
  work=$(mktemp -d)
  [[ -d "$corpus_seed" ]] && cp -r "$corpus_seed"/. "$work"/
  echo "fuzz: $name for ${secs}s"
  "$f" -max_total_time="$secs" -max_len=65536 -rss_limit_mb=2048 -timeout=10 "$work" \
      > "$work.log" 2>&1 || { tail -n 40 "$work.log"; echo "fuzz: $name FAILED"; exit 1; }
  tail -n 1 "$work.log"
  rm -rf "$work" "$work.log"
  n=$((n + 1))
done
echo "fuzz: $n passed, 0 failed"
