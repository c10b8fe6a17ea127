#!/usr/bin/env bash
# Builds the libFuzzer targets with clang + ASan/UBSan and runs each for SECONDS (default 120).
# Usage: scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-120}
scripts/setup-debian.sh --fuzz
CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFACEXFER_FUZZ=ON \
  -DFACEXFER_CORE_ONLY=ON -DFACEXFER_BUILD_TESTS=ON > /dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_obj fuzz_ply
for t in obj ply; do
  mkdir -p build-fuzz/corpus-$t
  echo "fuzz: $t for ${seconds}s"
  build-fuzz/tests/fuzz/fuzz_$t build-fuzz/corpus-$t tests/fuzz/corpus/$t \
    -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    2>&1 | tail -n 12
done
