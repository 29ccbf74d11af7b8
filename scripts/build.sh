#!/usr/bin/env bash
# Configures and builds keyfit in build/ (Release): the library, build/keyfit, tests, benchmarks.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
