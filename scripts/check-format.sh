#!/usr/bin/env bash
# Fails when a C++ file of the repository differs from what the repository's .clang-format makes
# of it (clang-format --dry-run --Werror), naming the files. Fix with:
#   git ls-files '*.cpp' '*.hpp' | xargs clang-format -i
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root"
if ! command -v clang-format > /dev/null; then
  echo "check-format: clang-format not found (Debian package clang-format)"; exit 1
fi
mapfile -t files < <(find apps bench examples fuzz include python src tests tools \
  -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) 2> /dev/null | sort)
if ((${#files[@]} == 0)); then echo "check-format: no C++ files under $root"; exit 1; fi
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run --Werror "$f" > /dev/null 2>&1 || bad+=("$f")
done
if ((${#bad[@]} > 0)); then
  printf 'check-format: not formatted with .clang-format: %s\n' "${bad[@]}"
  echo "check-format: ${#bad[@]} of ${#files[@]} files; run: clang-format -i FILE"
  exit 1
fi
echo "check-format: ${#files[@]} files formatted"
