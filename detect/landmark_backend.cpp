#include "detect/landmark_backend.h"

#include "core/errors.h"
#include "detect/geometric_landmarks.h"

namespace fx::detect {

const char* to_string(LandmarkBackend b) { return b == LandmarkBackend::Geometric ? "geometric" : "dlib"; }

std::optional<LandmarkBackend> parse_landmark_backend(const std::string& name) {
  if (name == "dlib") return LandmarkBackend::Dlib;
  if (name == "geometric") return LandmarkBackend::Geometric;
  return std::nullopt;
}

LandmarkResult detect_landmarks_with(LandmarkBackend backend, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                     const DlibFaceModel* model, const std::string& what) {
  if (backend == LandmarkBackend::Geometric) return detect_landmarks_geometric(V, F, {}, what);
  if (!model) throw InvalidInputError(what + ": the dlib landmark backend needs its model loaded");
  return detect_landmarks(V, F, *model, {}, what);
}

}  // namespace fx::detect
