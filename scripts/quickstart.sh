#!/usr/bin/env bash
# README command 1: install what is missing, build, and run the main job on the built-in default:
# a batch retarget of the ICT-FaceKit template (../shared/data) onto the MediaPipe faces in
# ../shared/data (real faces of another topology: low-resolution masks with open boundaries),
# automatic landmarks, all 53 expressions, a .glb per target and the batch summary.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-debian.sh
scripts/build.sh
data=${FACEXFER_DATA:-../shared/data}
targets="$data/mediapipe-face-geometry/mediapipe/modules/face_geometry/data"
mkdir -p out/quickstart
./build/facexfer info
./build/facexfer landmarks "$targets/canonical_face_model.obj" -o out/quickstart/canonical_landmarks.json \
  --overlay out/quickstart/canonical_landmarks.png
status=0
./build/facexfer batch --targets "$targets" --out out/quickstart/batch -j 2 --sweep 20 || status=$?
echo "quickstart: per target out/quickstart/batch/<name>/ (neutral.obj, expressions/, <name>.glb, report.json);"
echo "            summary out/quickstart/batch/summary.csv; landmarks overlay out/quickstart/canonical_landmarks.png"
exit $status
