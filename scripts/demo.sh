#!/usr/bin/env bash
# The main job on the built-in sample: install, build, generate the sample, and run keyfit on it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh >/dev/null
out=keyfit-demo
mkdir -p "$out"
echo "== keyfit sample: a generated 10 s walk at 120 fps with capture-like jitter"
./build/keyfit sample "$out/walk.bvh"
echo
echo "== keyfit info"
./build/keyfit info "$out/walk.bvh" | head -n 12
echo "   ..."
echo
echo "== keyfit convert (a dense BVH copy)"
./build/keyfit convert "$out/walk.bvh" "$out/walk-copy.bvh"
echo
echo "results are in $(pwd)/$out/"
ls -l "$out"
