#!/usr/bin/env bash
# The installed package, as another project uses it: `cmake --install` into a fresh prefix, the
# files a user expects there, a consumer project (consumer/) configured with find_package(facexfer)
# and built against it, run on a real case; then `cpack -G DEB` and the package's contents.
# usage: install_test.sh BUILD_DIR SOURCE_DIR SHARED_DIR      (exit 77: skipped, no shared data)
set -euo pipefail
build=$(cd "$1" && pwd); source=$(cd "$2" && pwd); shared=$3
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }
for f in bin/facexfer lib/cmake/facexfer/facexferConfig.cmake lib/cmake/facexfer/facexferConfigVersion.cmake \
         lib/cmake/facexfer/facexferTargets.cmake include/facexfer/core/config.h include/facexfer/core/mesh.h \
         include/facexfer/pipeline/target.h include/facexfer/fit/fit_template.h include/facexfer/render/camera.h \
         include/facexfer/detect/overlay.h include/facexfer/detect/face_landmarks.h \
         lib/libfacexfer_core.a lib/libfacexfer_pipeline.a share/doc/facexfer/LICENSE; do
  [[ -e "$work/prefix/$f" ]] || fail "not installed: $f"
done
for f in detect/drawing.h detect/face_geometry.h; do  # internal: expose OpenCV / internals
  [[ ! -e "$work/prefix/include/facexfer/$f" ]] || fail "internal header installed: $f"
done
version=$("$work/prefix/bin/facexfer" --version)
[[ "$version" == "facexfer "* ]] || fail "installed binary: $version"
echo "ok   installed: $version"

cmake -S "$source/tests/install/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/consumer.log" 2>&1 || { cat "$work/consumer.log"; fail "consumer configure"; }
cmake --build "$work/consumer" -j2 >> "$work/consumer.log" 2>&1 || { tail -30 "$work/consumer.log"; fail "consumer build"; }
echo "ok   consumer project built against the installed package"

if [[ -d "$shared/bench/ict-dev" ]]; then
  case_dir="$shared/bench/ict-dev/ict-04-coarse-zup"
  "$work/consumer/consumer" "$shared/data/ict-facekit/template" "$case_dir/target.obj" "$case_dir/manual_landmarks.pp" ||
    fail "consumer run"
  echo "ok   consumer fitted a real case"
elif [[ -n "${CI:-}" ]]; then
  fail "CI is set but the shared data is missing at $shared"
fi

(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" > cpack.log 2>&1) || { cat "$work/cpack.log"; fail "cpack -G DEB"; }
deb=$(ls "$work"/facexfer_*.deb)
dpkg-deb -c "$deb" > "$work/contents"
grep -q '\./usr/bin/facexfer$' "$work/contents" || fail "the package has no /usr/bin/facexfer"
grep -q 'usr/lib/cmake/facexfer/facexferConfig.cmake' "$work/contents" || fail "the package has no CMake config"
depends=$(dpkg-deb -f "$deb" Depends)
for d in libdlib-data opencv-data libosmesa6; do
  [[ "$depends" == *"$d"* ]] || fail "the package does not depend on $d: $depends"
done
echo "ok   $(basename "$deb"): depends on $depends"
[[ -d "$shared/bench/ict-dev" ]] || exit 77
