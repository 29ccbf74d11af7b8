#!/usr/bin/env bash
# Builds keyfit's libFuzzer targets (tests/fuzz/) and runs each on its seeds for a while.
#
#   scripts/fuzz.sh [TARGET|all] [SECONDS]     e.g. scripts/fuzz.sh bvh_fuzz 1800
#
# Needs clang-14 and libclang-rt-14-dev (scripts/install-deps.sh installs them). The build goes
# to build-fuzz/ (KEYFIT_FUZZ_BUILD to change it); each target works in its own folder under
# KEYFIT_FUZZ_WORK (default /tmp/keyfit-fuzz/TARGET): seeds/ (copied there, never written
# where they come from), corpus/ (what the fuzzer found; kept between runs), crash-*, leak-*,
# timeout-* (inputs that failed) and log.txt. At the end each target's line gives executions,
# executions per second, coverage (cov: edges, ft: features), the corpus and the peak memory
# (libFuzzer's -print_final_stats=1). Exits non-zero when a target found a failing input.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
which_target="${1:-all}"
seconds="${2:-60}"
build="${KEYFIT_FUZZ_BUILD:-$root/build-fuzz}"
work_root="${KEYFIT_FUZZ_WORK:-/tmp/keyfit-fuzz}"
mocap="${KEYFIT_MOCAP_DIR:-$root/../shared/mocap}"
max_len=65536  # bytes; larger seeds are shortened first (shrink_* below)

# One row per target: name, seeds in the repository (tests/fuzz/seeds/...), shared files
# (a glob under $mocap, or - for none), the function that makes seeds of them. A new reader's
# target is one row here and one line in tests/fuzz/CMakeLists.txt.
targets=(
  "bvh_fuzz        bvh        bvh/*.bvh      shrink_bvh"
  "keys_json_fuzz  keys_json  bvh/*.bvh      keys_of_bvh"
  "asf_fuzz        asf        asf-amc/*.asf  shrink_head"
  "amc_fuzz        amc        asf-amc/*.amc  shrink_amc"
  "c3d_fuzz        c3d        c3d/*.c3d      shrink_c3d"
  "gltf_fuzz       gltf       bvh/*.bvh      glb_of_bvh"
)

# A shared BVH as a seed: the hierarchy and its first three frames ("Frames:" adjusted), so a
# seed stays far below max_len and every mutation runs in microseconds.
shrink_bvh() {  # SOURCE DESTINATION
  awk 'BEGIN { motion = 0; n = 0 }
       { sub(/\r$/, "") }
       motion == 0 { print; if (toupper($1) == "MOTION") motion = 1; next }
       motion == 1 && tolower($1) == "frames:" { print "Frames: 3"; next }
       motion == 1 && tolower($1) == "frame" { print; motion = 2; next }
       motion == 2 && NF > 0 && n < 3 { print; n++ }' "$1" >"$2"
}

# A shared AMC as a seed: its header (comments, :FULLY-SPECIFIED, :DEGREES) and its first three
# frames. amc_fuzz reads it against its fixed skeleton, which has CMU's bones and dofs.
shrink_amc() {  # SOURCE DESTINATION
  awk 'BEGIN { n = 0 }
       { sub(/\r$/, "") }
       $1 ~ /^[0-9]+$/ && NF == 1 { n++ }
       n > 3 { exit }
       { print }' "$1" >"$2"
}

# Key files keyfit writes from the shrunk shared BVH files, without the indentation (python3)
# so that they fit in max_len.
keys_of_bvh() {  # SOURCE DESTINATION
  local short="$2.bvh" keys="${2%.*}.json"
  shrink_bvh "$1" "$short"
  "$program" reduce "$short" -o "$keys" -q >/dev/null 2>&1 || true
  rm -f "$short"
  if [ -f "$keys" ] && command -v python3 >/dev/null; then
    python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
json.dump(d, open(sys.argv[1], "w"), separators=(",", ":"))' "$keys" || true
  fi
}

# A shared C3D as a seed: its header, parameters and first three frames (points and analog),
# cut where the fourth frame starts; the reader reads it as a file cut short, with a warning.
# Without python3, or when the header makes no sense, the first max_len bytes.
shrink_c3d() {  # SOURCE DESTINATION
  python3 - "$1" "$2" "$max_len" <<'PY' 2>/dev/null || shrink_head "$1" "$2"
import struct, sys
data = open(sys.argv[1], "rb").read()
processor = data[(data[0] - 1) * 512 + 3]  # 84 Intel, 85 DEC, 86 SGI/MIPS
order = ">" if processor == 86 else "<"
points, analog = struct.unpack(order + "HH", data[2:6])
data_block = struct.unpack(order + "H", data[16:18])[0]
sign = data[{84: 15, 85: 13, 86: 12}[processor]] & 0x80  # of the scale (header words 7-8)
word = 4 if sign else 2
end = (data_block - 1) * 512 + 3 * (4 * points + analog) * word
if end <= 0 or end > int(sys.argv[3]):
    sys.exit(1)
open(sys.argv[2], "wb").write(data[:end])
PY
}

# Anything else: the first max_len bytes.
# A shared BVH's first frames (shrink_bvh) converted to a .glb.
glb_of_bvh() {  # SOURCE DESTINATION
  shrink_bvh "$1" "$2.bvh" && "$program" convert "$2.bvh" "$2.glb" >/dev/null 2>&1 &&
    mv "$2.glb" "$2"
  rm -f "$2.bvh"
}

shrink_head() {  # SOURCE DESTINATION
  head -c "$max_len" "$1" >"$2"
}

names=()
for row in "${targets[@]}"; do
  read -r name _ <<<"$row"
  names+=("$name")
done
if [ "$which_target" = all ]; then
  selected=("${names[@]}")
elif printf '%s\n' "${names[@]}" | grep -qx -- "$which_target"; then
  selected=("$which_target")
else
  echo "usage: scripts/fuzz.sh [all|${names[*]// /|}] [SECONDS]" >&2
  exit 2
fi

if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DKEYFIT_FUZZ=ON -DKEYFIT_BUILD_TESTS=OFF -DKEYFIT_BUILD_BENCHMARKS=OFF >/dev/null
fi
# The program makes seeds (keys_of_bvh): the normal build's when there is one (scripts/test.sh
# builds it first), else this build's.
program="${KEYFIT_PROGRAM:-$root/build/keyfit}"
build_targets=("${selected[@]}")
if [ ! -x "$program" ]; then
  program="$build/keyfit"
  build_targets+=(keyfit)
fi
cmake --build "$build" -j"$(nproc)" --target "${build_targets[@]}" >"$build/fuzz-build.log" 2>&1 ||
  { tail -40 "$build/fuzz-build.log"; exit 1; }

status=0
summary=()
for row in "${targets[@]}"; do
  read -r name seeds shared make_seed <<<"$row"
  printf '%s\n' "${selected[@]}" | grep -qx -- "$name" || continue
  work="$work_root/$name"
  mkdir -p "$work/seeds" "$work/corpus"
  cp "$root/tests/fuzz/seeds/$seeds"/* "$work/seeds/"
  if [ "$shared" != - ]; then
    for file in "$mocap"/$shared; do
      [ -f "$file" ] || continue
      "$make_seed" "$file" "$work/seeds/shared_$(basename "$file")"
    done
  fi
  dict=()
  [ -f "$root/tests/fuzz/$seeds.dict" ] && dict=(-dict="$root/tests/fuzz/$seeds.dict")
  echo "fuzzing $name for ${seconds}s: $(ls "$work/seeds" | wc -l) seeds, $(ls "$work/corpus" | wc -l) in the corpus"
  # corpus/ first: libFuzzer adds what it finds to the first folder only.
  if nice -n 10 "$build/fuzz/$name" "$work/corpus" "$work/seeds" "${dict[@]}" \
       -max_total_time="$seconds" -max_len="$max_len" -rss_limit_mb=2048 -timeout=10 \
       -print_final_stats=1 -artifact_prefix="$work/" >"$work/log.txt" 2>&1; then
    result=ok
  else
    result="FAILED (see $work/log.txt; inputs: $(ls "$work" | grep -E '^(crash|leak|timeout|oom|slow-unit)-' | tr '\n' ' '))"
    status=1
  fi
  last=$(grep -E '^#[0-9]+' "$work/log.txt" | tail -1 || true)
  stat() { grep -E "^stat::$1:" "$work/log.txt" | awk '{ print $2 }' | tail -1; }
  line="$name: ${seconds}s, $(stat number_of_executed_units) executions, $(stat average_exec_per_sec)/s,"
  line+=" $(sed -E 's/.*(cov: [0-9]+ ft: [0-9]+).*/\1/' <<<"$last"),"
  line+=" corpus $(ls "$work/corpus" | wc -l) files, peak $(stat peak_rss_mb) MB: $result"
  summary+=("$line")
  echo "$line"
done
echo "fuzzing summary:"
printf '  %s\n' "${summary[@]}"
exit $status
