#!/usr/bin/env bash
# Batch benchmark of `keyfit reduce`: a generated library of clips (keyfit sample, different
# seeds and lengths, 120 fps) plus the shared BVH files, reduced in one batch with --jobs 1 and
# --jobs 2. Prints clips and frames a second per job count, the peak memory of the workers
# (from the batch summary) and the time projected for the CMU database (about 2,500 clips,
# 4 million frames at 120 fps). bench/README.md ("Batch") has the figures.
#
#   bash bench/batch_library.sh [KEYFIT] [CLIPS] [WORKDIR] [FORMATS] [JOBS...]
#   bash bench/batch_library.sh build/keyfit 200 /tmp/keyfit-batch-bench json 1 2
set -euo pipefail

keyfit=$(realpath "${1:-build/keyfit}")
clips=${2:-200}
work=${3:-/tmp/keyfit-batch-bench}
formats=${4:-json}
shift $(($# < 4 ? $# : 4))
jobs_list=("$@")
[ ${#jobs_list[@]} -gt 0 ] || jobs_list=(1 2)
here=$(cd "$(dirname "$0")" && pwd)
mocap=${KEYFIT_MOCAP_DIR:-$here/../../shared/mocap}

rm -rf "$work"
mkdir -p "$work/library/generated" "$work/library/shared"
# Lengths of 1 to 8 s (120 to 960 frames), mean 4.5 s: a sample's length cycles with its seed.
for ((i = 1; i <= clips; i++)); do
  seconds=$((1 + (i - 1) % 8))
  "$keyfit" sample "$work/library/generated/clip$(printf %04d "$i").bvh" --seed "$i" \
    --duration "$seconds" > /dev/null
done
if [ -d "$mocap/bvh" ]; then cp "$mocap"/bvh/*.bvh "$work/library/shared/"; fi

echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) before the runs"
for jobs in "${jobs_list[@]}"; do
  start=$(date +%s.%N)
  status=0
  "$keyfit" reduce "$work/library" -o "$work/out-$jobs/" --format "$formats" --jobs "$jobs" -q \
    --summary "$work/batch-$jobs.json" > "$work/table-$jobs.txt" || status=$?
  end=$(date +%s.%N)
  python3 - "$work/batch-$jobs.json" "$jobs" "$start" "$end" "$status" <<'PY'
import json, statistics, sys
path, jobs, start, end, status = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
doc = json.load(open(path))
files = doc["files"]
ok = [f for f in files if f["status"] == "ok"]
frames = sum(f["frames"] for f in ok)
wall = end - start
peak = sorted(f["peak_memory_kib"] for f in ok)
fps = frames / wall
cmu_frames, cmu_clips = 4_000_000, 2500
print(f"--jobs {jobs}: {len(files)} clips ({len(ok)} ok, exit {status}), {frames} frames in "
      f"{wall:.1f} s: {len(ok) / wall:.2f} clips/s, {fps:.0f} frames/s; worker peak memory "
      f"median {statistics.median(peak) / 1024:.1f} MiB, max {peak[-1] / 1024:.1f} MiB; "
      f"CMU ({cmu_clips} clips, {cmu_frames} frames) projected: {cmu_frames / fps / 3600:.2f} h")
PY
done
