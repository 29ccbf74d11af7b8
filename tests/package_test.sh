#!/usr/bin/env bash
# The package as a user gets it: installs this build into a temporary prefix, builds the
# consumer project in examples/ against it with find_package(keyfit), and runs it on the
# built-in sample and on a shared capture.
#   bash tests/package_test.sh BUILD_DIR SOURCE_DIR [MOCAP_DIR]
set -euo pipefail
build=$1
source=$2
mocap=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
for f in include/keyfit/reduce.h lib/cmake/keyfit/keyfitConfig.cmake bin/keyfit lib/libkeyfit.a; do
  [ -e "$tmp/prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done
"$tmp/prefix/bin/keyfit" --version
cmake -S "$source/examples" -B "$tmp/example" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$tmp/prefix" > "$tmp/configure.log" || { cat "$tmp/configure.log"; exit 1; }
cmake --build "$tmp/example" -j2 > "$tmp/build.log" || { cat "$tmp/build.log"; exit 1; }

expect() {  # expect TEXT FILE: fail unless FILE contains TEXT
  grep -qF -- "$1" "$2" || { echo "missing '$1' in:"; head -n 20 "$2"; exit 1; }
}
"$tmp/example/reduce_summary" > "$tmp/sample.txt"
head -n 5 "$tmp/sample.txt"
expect "(built-in sample): 66 channels, 1200 frames" "$tmp/sample.txt"
expect '"format": "keyfit.summary"' "$tmp/sample.txt"
if [ -n "$mocap" ] && [ -f "$mocap/bvh/cmu_131_01.bvh" ]; then
  "$tmp/example/reduce_summary" "$mocap/bvh/cmu_131_01.bvh" 0.5 > "$tmp/capture.txt"
  head -n 5 "$tmp/capture.txt"
  expect "cmu_131_01.bvh: 96 channels, 994 frames" "$tmp/capture.txt"
  expect "rotation: rms" "$tmp/capture.txt"
fi
if "$tmp/example/reduce_summary" "$tmp/missing.bvh" > /dev/null 2> "$tmp/error.txt"; then
  echo "a missing file did not fail"; exit 1
fi
expect "missing.bvh" "$tmp/error.txt"
echo "the consumer project builds and runs against the installed package"
