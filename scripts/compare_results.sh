#!/usr/bin/env bash
# The no-change-to-results check: runs two keyfit programs (a reference build and this one) on
# every BVH file of a folder with both methods, with and without given tolerances, in every key
# mode, and compares the key files (.json) and fitted curves (.bvh) they write byte for byte.
#   bash scripts/compare_results.sh REFERENCE_KEYFIT [KEYFIT] [DIR]
# REFERENCE_KEYFIT is, e.g., the build of the commit before a change:
#   git worktree add /tmp/ref HEAD~1 && cmake -S /tmp/ref -B /tmp/ref/build && \
#   cmake --build /tmp/ref/build --target keyfit
# With KEYFIT_REFERENCE_OUTPUTS=DIR the reference's outputs are kept in DIR and reused by later
# runs, so that only this build runs again. Prints one line per difference and a total; exits 1
# when any output differs.
set -euo pipefail
reference=${1:?usage: compare_results.sh REFERENCE_KEYFIT [KEYFIT] [DIR]}
keyfit=${2:-"$(dirname "$0")/../build/keyfit"}
dir=${3:-"$(dirname "$0")/../../shared/mocap/bvh"}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
settings=(
  "auto-channel|--keys channel"
  "auto-joint|--keys joint"
  "auto-pose|--keys pose"
  "auto-hermite|--curve hermite"
  "tol05-channel|--rotation-tolerance 0.5 --translation-tolerance 0.5 --keys channel"
  "tol05-joint|--rotation-tolerance 0.5 --translation-tolerance 0.5 --keys joint"
  "tol05-pose|--rotation-tolerance 0.5 --translation-tolerance 0.5 --keys pose"
  "tol1-hermite|--rotation-tolerance 1 --translation-tolerance 1 --curve hermite"
  "joint2|--joint-tolerance 2"
  "lowpass|--lowpass 8 --despike"
  "paper|--method paper"
)
differ=0
runs=0
for f in "$dir"/*.bvh; do
  name=$(basename "$f" .bvh)
  for entry in "${settings[@]}"; do
    label=${entry%%|*}
    read -r -a args <<< "${entry#*|}"
    for side in ref new; do
      program=$reference
      [ "$side" = new ] && program=$keyfit
      cache=${KEYFIT_REFERENCE_OUTPUTS:-}/$name.$label
      if [ "$side" = ref ] && [ -n "${KEYFIT_REFERENCE_OUTPUTS:-}" ] && [ -f "$cache.summary" ]; then
        for what in json bvh summary; do cp "$cache.$what" "$out/ref.$what" 2>/dev/null || true; done
        continue
      fi
      rm -f "$out/$side.json" "$out/$side.bvh"
      "$program" reduce "$f" "${args[@]}" --quiet -o "$out/$side.json" -o "$out/$side.bvh" \
        > "$out/$side.txt" 2>&1 || echo "exit $?" >> "$out/$side.txt"
      grep -v -e '^time:' -e '^wrote ' "$out/$side.txt" > "$out/$side.summary" || true
      if [ "$side" = ref ] && [ -n "${KEYFIT_REFERENCE_OUTPUTS:-}" ]; then
        mkdir -p "$KEYFIT_REFERENCE_OUTPUTS"
        for what in json bvh summary; do cp "$out/ref.$what" "$cache.$what" 2>/dev/null || true; done
      fi
    done
    runs=$((runs + 1))
    for what in json bvh summary; do
      if ! cmp -s "$out/ref.$what" "$out/new.$what"; then
        detail=""
        if [ "$what" = json ] && [ -s "$out/ref.json" ] && [ -s "$out/new.json" ]; then
          detail=": $(python3 "$(dirname "$0")/compare_keys.py" "$out/ref.json" "$out/new.json")"
        fi
        echo "DIFFERS: $name $label .$what$detail"
        differ=$((differ + 1))
      fi
    done
  done
done
echo "$runs runs, $differ outputs differ"
[ "$differ" -eq 0 ]
