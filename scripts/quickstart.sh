#!/usr/bin/env bash
# README command 1: install what is missing, build, and run the main job on the built-in default:
# a batch retarget of the ICT-FaceKit template (../shared/data) onto a real photogrammetry head
# scan — Lee Perry-Smith by Infinite Realities (CC BY 3.0), read from its .glb — with automatic
# landmarks, all 53 expressions, a .glb, a preview and the batch summary and report page.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-debian.sh
scripts/build.sh
data=$(realpath "${FACEXFER_DATA:-../shared/data}")
scan="$data/lee-perry-smith/LeePerrySmith.glb"
mkdir -p out/quickstart
./build/facexfer info "$scan"
./build/facexfer landmarks "$scan" -o out/quickstart/lee-perry-smith_landmarks.json \
  --overlay out/quickstart/lee-perry-smith_landmarks.png
echo "$scan,,lee-perry-smith" > out/quickstart/targets.csv
status=0
./build/facexfer batch --targets out/quickstart/targets.csv --out out/quickstart/batch -j 2 --sweep 20 --no-resume || status=$?
echo "quickstart: out/quickstart/batch/lee-perry-smith/ (neutral.obj, expressions/, lee-perry-smith.glb, preview.png, report.json);"
echo "            summary out/quickstart/batch/summary.csv, page out/quickstart/batch/report.html;"
echo "            landmarks overlay out/quickstart/lee-perry-smith_landmarks.png"
echo "            (head scan: Lee Perry-Smith, Infinite Realities, CC BY 3.0 — see $data/lee-perry-smith/LeePerrySmith_License.txt)"
exit $status
