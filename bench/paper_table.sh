#!/usr/bin/env bash
# The paper's method on every BVH file of a folder: frames, channels, initial and final keys,
# iterations, RMS and maximum error per channel kind, seconds; read from the run's summary
# (`keyfit reduce --summary`, docs/summary-format.md).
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
  "$keyfit" reduce "$f" --method paper -o "$out/$name.json" --summary "$out/$name.summary.json" \
    --quiet "$@" > /dev/null
  python3 - "$name" "$out/$name.summary.json" <<'PY'
import json, sys
name, path = sys.argv[1], sys.argv[2]
s = json.load(open(path))
t, m = s["totals"], s["method_figures"]
share = lambda n: f"{n} {100.0 * n / t['samples']:.2f}%"
kind = lambda k: f"{t[k]['rms']:.5g} / {t[k]['max']:.5g}" if t[k]["channels"] else "-"
print(f"| {name} | {s['frames']} | {len(s['channels'])} | {share(m['initial_keys'])} | "
      f"{share(t['keys'])} | {m['iterations_mean']:.1f}, {m['iterations_max']} | "
      f"{kind('rotation')} | {kind('translation')} | {s['seconds']:.3f} |")
PY
done
