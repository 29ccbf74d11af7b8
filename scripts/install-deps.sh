#!/usr/bin/env bash
# Installs keyfit's build and test dependencies from Debian 12's archive (run as root).
# blender is for the glTF check in a real client (tests/clients/blender_check.sh); chromium
# for the HTML report's check in a browser (tests/clients/report_check.mjs); clang-14
# and libclang-rt-14-dev (libFuzzer's runtime, of the same version) for the fuzz targets
# (scripts/fuzz.sh).
set -euo pipefail
packages=(build-essential cmake libeigen3-dev libfmt-dev libcli11-dev nlohmann-json3-dev
          libgtest-dev libbenchmark-dev nodejs npm blender python3-numpy chromium clang-14
          libclang-rt-14-dev)
# blender runs the glTF client check; its glTF importer needs python3-numpy, which the
# package only recommends.
missing=()
for p in "${packages[@]}"; do
  # A machine's own Node.js (such as NodeSource's, which bundles npm) counts as installed:
  # Debian's npm package would conflict with it.
  case "$p" in nodejs) command -v node >/dev/null 2>&1 && continue ;; npm) command -v npm >/dev/null 2>&1 && continue ;; esac
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  echo "installing: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
# The Node clients (glTF validator, evaluator, size benchmark): clients/package-lock.json.
bash "$(dirname "$0")/install-clients.sh"
