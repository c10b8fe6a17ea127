#!/usr/bin/env bash
# Runs clang-tidy (the checks of .clang-tidy) over every source file of the library and the CLI,
# two at a time, from the compile commands of BUILD (default ./build). Exit 1 on any finding.
# Usage: scripts/tidy.sh [BUILD]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[[ -f "$build/compile_commands.json" ]] || { echo "tidy: no $build/compile_commands.json (run scripts/build.sh first)"; exit 2; }
git ls-files 'src/*.cpp' 'render/*.cpp' 'detect/*.cpp' 'preview/*.cpp' 'fit/*.cpp' |
  xargs -P 2 -n 4 clang-tidy -p "$build" --quiet 2> /dev/null | tee "$build/tidy.log" | grep -E "(warning|error):" && exit 1
echo "tidy: no findings"
