#!/usr/bin/env bash
# README command 2 (and .ci/run): install what is missing, build, run the whole test suite —
# the Release build with ctest -j2, clang-tidy over the sources (.clang-tidy), then the input
# code's tests again under ASan/UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-debian.sh
scripts/build.sh
(cd build && ctest -j2 --output-on-failure --timeout 900)
scripts/tidy.sh build
# Sanitizer pass over the parsers, cleaning and CLI-free core (small: no OpenCV/Ceres targets).
# -O1 with line tables only (-g1) and asserts on: it builds in about half the time of
# RelWithDebInfo (-O2 -g) and its reports still name file and line (docs/testing.md).
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DFACEXFER_SANITIZE=ON \
  -DFACEXFER_CORE_ONLY=ON > /dev/null
cmake --build build-asan -j"$(nproc)"
(cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest -j2 --output-on-failure -L core --timeout 900)
