#!/usr/bin/env bash
# The paper's method on every BVH file of a folder: frames, channels, initial and final keys,
# iterations, RMS and maximum error per channel kind, seconds.
#   bash bench/paper_table.sh [DIR] [extra keyfit reduce options]
set -euo pipefail
dir=${1:-"$(dirname "$0")/../../shared/mocap/bvh"}
shift || true
keyfit=${KEYFIT:-"$(dirname "$0")/../build/keyfit"}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '| file | frames | channels | initial keys | final keys | iterations (mean, max) | rotation rms / max (deg) | translation rms / max (units) | seconds |\n'
printf '|---|---|---|---|---|---|---|---|---|\n'
for f in "$dir"/*.bvh; do
  name=$(basename "$f" .bvh)
  "$keyfit" reduce "$f" --method paper -o "$out/$name.json" --quiet "$@" > "$out/$name.txt"
  awk -v name="$name" '
    /^channels:/ { channels=$2; frames=substr($3,2) }
    /^initial keys:/ { initial=$3 " " $4 }
    /^keys:/ { keys=$2 " " $3 }
    /^iterations:/ { iter=$2 ", " $7 }
    /^rotation:/ { rot=$3 " / " $6 }
    /^translation:/ { tra=$3 " / " $6 }
    /^time:/ { t=$2 }
    END { printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", name, frames, channels, initial, keys, iter, rot, tra, t }
  ' "$out/$name.txt" | sed 's/(//g; s/)//g'
done
