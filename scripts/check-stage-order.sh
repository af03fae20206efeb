#!/usr/bin/env bash
# Fails when an include runs against the documented order of the pipeline's stages
# (docs/ARCHITECTURE.md): a stage may include only itself and the stages before it.
#   core -> grid -> trajectory -> planning -> localization -> tracking -> navigation -> simulation -> io -> render
# (apps/, tests/, bench/, fuzz/ and examples/ stand above every stage.) Internal headers live
# under src/<stage>/ and are included as "<stage>/x.hpp"; they are checked the same way.
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
stages=(core grid trajectory planning localization tracking navigation simulation io render)
declare -A rank
for i in "${!stages[@]}"; do rank[${stages[$i]}]=$i; done
bad=0 checked=0
for stage in "${stages[@]}"; do
  for dir in "$root/include/sitenav/$stage" "$root/src/$stage"; do
    [[ -d "$dir" ]] || continue
    while IFS= read -r -d '' file; do
      checked=$((checked + 1))
      while IFS= read -r line; do
        # "sitenav/<stage>/x.hpp" (installed) or "<stage>/x.hpp" (internal, under src/)
        target=${line#*\"}
        target=${target#sitenav/}
        target=${target%%/*}
        if [[ -z "${rank[$target]+x}" ]]; then
          echo "stage order: ${file#$root/}: includes an unknown stage '$target'"; bad=$((bad + 1))
        elif (( rank[$target] > rank[$stage] )); then
          echo "stage order: ${file#$root/} ($stage) includes $target, a later stage: $line"; bad=$((bad + 1))
        fi
      done < <(grep -oE '#include "(sitenav/)?[a-z_]+/' "$file" || true)
    done < <(find "$dir" -type f \( -name '*.hpp' -o -name '*.cpp' \) -print0)
  done
done
if (( checked == 0 )); then echo "stage order: no source files under $root"; exit 1; fi
if (( bad > 0 )); then echo "stage order: $bad include(s) against the order"; exit 1; fi
echo "stage order: $checked files follow ${stages[*]}"
