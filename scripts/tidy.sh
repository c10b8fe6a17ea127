#!/usr/bin/env bash
# Runs clang-tidy (the checks of .clang-tidy) over every source file of the library and the CLI,
# two at a time, from the compile commands of BUILD (default ./build). Exit 1 on any finding.
# Usage: scripts/tidy.sh [BUILD]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
command -v clang-tidy > /dev/null || { echo "tidy: clang-tidy not installed (scripts/setup-debian.sh)"; exit 2; }
[[ -f "$build/compile_commands.json" ]] || { echo "tidy: no $build/compile_commands.json (run scripts/build.sh first)"; exit 2; }
# clang-tidy exits non-zero on findings (every check is an error): the log decides.
git ls-files 'src/*.cpp' 'render/*.cpp' 'detect/*.cpp' 'fit/*.cpp' |
  xargs -P 2 -n 4 clang-tidy -p "$build" --quiet > "$build/tidy.log" 2> /dev/null || true
if grep -E "(warning|error):" "$build/tidy.log"; then
  echo "tidy: findings above (full output in $build/tidy.log)"
  exit 1
fi
echo "tidy: no findings in $(git ls-files 'src/*.cpp' 'render/*.cpp' 'detect/*.cpp' 'fit/*.cpp' | wc -l) files"
