#!/usr/bin/env bash
# The main job on the built-in sample: install, build, generate the sample, and reduce it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
echo "== building keyfit (Release) ..."
bash scripts/build.sh >/dev/null
out=keyfit-demo
mkdir -p "$out"
echo
echo "== keyfit sample: a generated 10 s walk at 120 fps with capture-like jitter"
./build/keyfit sample "$out/walk.bvh"
echo
echo "== keyfit info (first lines)"
# sed, not head, reads to the end: head could stop keyfit with SIGPIPE under pipefail.
./build/keyfit info "$out/walk.bvh" | sed -n 1,9p
echo
echo "== keyfit reduce, default method: an automatic tolerance from each channel's jitter"
echo "   (one run, each output the keys it needs: Euler keys for .json and .anim, quaternions for .glb)"
./build/keyfit reduce "$out/walk.bvh" -o "$out/walk.keys.json" -o "$out/walk.glb" \
  -o "$out/walk.anim" -o "$out/walk.reduced.bvh" --summary "$out/walk.summary.json" \
  --report "$out/walk.report.html" --quiet
echo
echo "== keyfit convert: every frame of the sample as glTF, for comparison"
./build/keyfit convert "$out/walk.bvh" "$out/walk.dense.glb"
echo
echo "== keyfit reduce, default method within 0.5 degrees and 0.5 units"
./build/keyfit reduce "$out/walk.bvh" -o "$out/walk.tol05.keys.json" \
  --rotation-tolerance 0.5 --translation-tolerance 0.5 --quiet
echo
echo "== keyfit reduce --method paper (Önder et al. 2006)"
./build/keyfit reduce "$out/walk.bvh" --method paper -o "$out/walk.paper.keys.json" \
  -o "$out/walk.paper.bvh" --quiet
echo
echo "== keyfit compare: the sample against its keys, frame by frame (the worst 3 channels)"
./build/keyfit compare "$out/walk.bvh" "$out/walk.keys.json" --top 3
echo
echo "Results are in $(pwd)/$out/:"
echo "  walk.bvh                 the generated sample (input)"
echo "  walk.glb                 the keys as glTF 2.0: open it in any glTF viewer, or in Blender"
echo "                           (File > Import > glTF 2.0, Shading: Flat; docs/gltf.md)"
echo "  walk.dense.glb           every frame as glTF, to compare size: $(stat -c %s "$out/walk.dense.glb") bytes against $(stat -c %s "$out/walk.glb")"
echo "  walk.anim                the keys for Maya's animImport (docs/maya-anim.md)"
echo "  walk.keys.json           keys of the default method (docs/key-file-format.md)"
echo "  walk.summary.json        that run's figures per channel, kind and joint (docs/summary-format.md)"
echo "  walk.report.html         that run as a page to open in a browser (works offline): the summary,"
echo "                           a stick-figure player of data and fit, every channel's curve and keys"
echo "  walk.reduced.bvh         those keys evaluated at every original frame"
echo "  walk.tol05.keys.json     keys within 0.5 degrees / 0.5 units"
echo "  walk.paper.keys.json     keys of the paper's method, and walk.paper.bvh its curves"
