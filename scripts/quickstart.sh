#!/usr/bin/env bash
# README command 1: install what is missing, build, and run the main job on the built-in default.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-debian.sh
scripts/build.sh
mkdir -p out/quickstart
# Main job (until the fit pipeline lands): load, clean and summarise the ICT-FaceKit template
# found in ../shared/data, and write its cleaned skin.
./build/facexfer info
./build/facexfer clean -o out/quickstart/template_skin.obj --report out/quickstart/template_skin.json -q
echo "quickstart: wrote out/quickstart/template_skin.obj and template_skin.json"
