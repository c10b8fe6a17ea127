#!/usr/bin/env bash
# README command 1: install what is missing, build, and run the main job on the built-in default:
# the ICT-FaceKit template (../shared/data) retargeted onto MediaPipe's canonical face, a real
# face of another topology (468 vertices), with automatic landmarks.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-debian.sh
scripts/build.sh
data=${FACEXFER_DATA:-../shared/data}
target="$data/mediapipe-face-geometry/mediapipe/modules/face_geometry/data/canonical_face_model.obj"
mkdir -p out/quickstart
./build/facexfer info
./build/facexfer landmarks "$target" -o out/quickstart/target_landmarks.json --overlay out/quickstart/target_landmarks.png
./build/facexfer fit --target "$target" --out out/quickstart/mediapipe
echo "quickstart: fitted template in out/quickstart/mediapipe/neutral.obj (report.json beside it);"
echo "            landmarks found on the target: out/quickstart/target_landmarks.png"
