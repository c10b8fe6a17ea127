#!/usr/bin/env bash
# Installs what facexfer needs from Debian 12 packages — only the packages that are missing.
# Usage: scripts/setup-debian.sh [--fuzz]   (--fuzz adds clang and its libFuzzer runtime)
set -euo pipefail

PACKAGES=(
  cmake g++ make pkg-config
  libeigen3-dev libnanoflann-dev libceres-dev
  libopencv-dev opencv-data libosmesa6-dev libdlib-dev libdlib-data
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libtinygltf-dev
  python3-numpy python3-scipy python3-open3d  # Debian's python3 for ../shared/tools/score.py and score_foreign.py
  parallel dpkg-dev clang-format clang-tidy   # the shard test (GNU parallel), the .deb test, the layout and tidy checks
  libjs-three chromium python3-pil  # the batch report's 3D viewer (three.js, copied next to it) and its browser test
  nodejs                            # the Khronos glTF validator the tests run on every .glb (tests/validator)
)
if [[ "${1:-}" == "--fuzz" ]]; then PACKAGES+=(clang libclang-rt-14-dev); fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# npm comes with some Node.js builds (which then conflict with Debian's npm package): only when
# the command is missing.
if ! command -v npm > /dev/null && ! dpkg-query -W -f='${Status}' npm 2>/dev/null | grep -q "install ok installed"; then
  missing+=(npm)
fi
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
else
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# The glTF validator, at the version package-lock.json pins (npm registry; an install step, never
# a build or run step).
validator="$(dirname "$0")/../tests/validator"
if [[ ! -f "$validator/node_modules/gltf-validator/package.json" ]]; then
  echo "setup: installing the glTF validator (npm ci in tests/validator)"
  # Not fatal: without it only the validator test fails (and says why), the rest still runs.
  (cd "$validator" && npm ci --no-audit --no-fund --loglevel=error) ||
    echo "setup: npm ci in tests/validator failed; the glTF validator test will fail" >&2
fi
