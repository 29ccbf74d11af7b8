#!/usr/bin/env bash
# Runs Blender's Graph Editor Decimate (error mode) on BVH captures for keyfit's quality
# benchmark, one Blender process per file and tolerance (bench/blender_decimate.py), and
# collects the JSON results in one folder for `keyfit_quality --blender-results DIR`.
#
#   bench/run_blender.sh [-o DIR] [-t 0.5,1.0] [-j JOBS] [FILE.bvh ...]
#
#   -o DIR     results folder (default: blender-results in the current folder); a result that
#              already exists is kept, so an interrupted run resumes
#   -t LIST    tolerances, degrees on rotations and file units on translations (default 0.5,1.0)
#   -j JOBS    Blender processes at once (default 1; Blender's decimate is single-threaded)
#   FILE ...   BVH files (default: every .bvh in $KEYFIT_MOCAP_DIR/bvh, where KEYFIT_MOCAP_DIR
#              defaults to ../shared/mocap beside the repository)
#
# BLENDER names the program (default: blender). Debian 12: apt-get install blender (3.4.1).
# Each run's Blender output goes to DIR/NAME_TOL.log next to DIR/NAME_TOL.json.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
script="$here/blender_decimate.py"
blender="${BLENDER:-blender}"
mocap="${KEYFIT_MOCAP_DIR:-$here/../../shared/mocap}"
out="blender-results"
tolerances="0.5,1.0"
jobs=1

usage() { sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; }

while getopts "o:t:j:h" option; do
  case "$option" in
    o) out="$OPTARG" ;;
    t) tolerances="$OPTARG" ;;
    j) jobs="$OPTARG" ;;
    h) usage; exit 0 ;;
    *) usage >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))

if ! command -v "$blender" >/dev/null 2>&1; then
  echo "run_blender.sh: '$blender' is not installed (Debian: apt-get install blender); nothing run" >&2
  exit 1
fi
if ! [[ "$jobs" =~ ^[1-9][0-9]*$ ]]; then
  echo "run_blender.sh: -j expects a positive number of processes, got '$jobs'" >&2
  exit 2
fi

files=("$@")
if [ ${#files[@]} -eq 0 ]; then
  shopt -s nullglob
  files=("$mocap"/bvh/*.bvh)
  shopt -u nullglob
  if [ ${#files[@]} -eq 0 ]; then
    echo "run_blender.sh: no .bvh files in $mocap/bvh (set KEYFIT_MOCAP_DIR or name files)" >&2
    exit 1
  fi
fi

mkdir -p "$out"
IFS=',' read -r -a tolerance_list <<< "$tolerances"

# One line per run: input, tolerance, result path.
runs=()
for file in "${files[@]}"; do
  [ -f "$file" ] || { echo "run_blender.sh: no such file: $file" >&2; exit 1; }
  name="$(basename "$file" .bvh)"
  for tolerance in "${tolerance_list[@]}"; do
    result="$out/${name}_${tolerance}.json"
    if [ -s "$result" ]; then
      echo "kept   $result"
      continue
    fi
    runs+=("$file"$'\t'"$tolerance"$'\t'"$result")
  done
done

run_one() {
  local file tolerance result
  IFS=$'\t' read -r file tolerance result <<< "$1"
  local log="${result%.json}.log"
  local start=$SECONDS
  if "$blender" -b --factory-startup --python "$script" -- "$file" "$tolerance" "$result" \
      > "$log" 2>&1 && [ -s "$result" ]; then
    echo "done   $result ($((SECONDS - start)) s): $(grep '^blender_decimate:' "$log" || true)"
  else
    echo "FAILED $result: see $log" >&2
    return 1
  fi
}
export -f run_one
export blender script

status=0
if [ ${#runs[@]} -gt 0 ]; then
  printf '%s\0' "${runs[@]}" | xargs -0 -n 1 -P "$jobs" bash -c 'run_one "$1"' _ || status=1
fi
echo "results in $out: keyfit_quality --methods blender --blender-results $out"
exit $status
