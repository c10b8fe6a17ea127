#include "fit/landmark_pairs.h"

#include "core/errors.h"

#include <algorithm>
#include <cmath>

namespace fx::fit {

namespace {
// iBUG-68 ranges: the jaw line 0–16, the brows 17–26.
constexpr int kLastJawPoint = 16, kFirstBrowPoint = 17, kLastBrowPoint = 26;
}  // namespace

LandmarkPairs pair_landmarks(const FitInput& in, const FitParams& params) {
  std::vector<std::string> names;
  std::vector<Eigen::Vector3d> a, b;
  std::vector<double> w;
  for (const Landmark& t : in.target_landmarks->points) {
    const auto k = ibug_index(t.name);
    if (params.landmark_pairs.ignore_jaw_contour && k && *k <= kLastJawPoint) continue;
    if (params.landmark_pairs.ignore_brows && k && *k >= kFirstBrowPoint && *k <= kLastBrowPoint) continue;
    if (t.confidence >= 0 && t.confidence < params.landmark_pairs.min_confidence) continue;
    if (const Landmark* s = in.template_landmarks->find(t.name)) {
      names.push_back(t.name), a.push_back(s->xyz), b.push_back(t.xyz);
      // A confidence is known when ≥ 0; the floor keeps every pair in the fit.
      const auto trust = [](double c) { return c >= 0 ? std::max(c, 0.05) : 1.0; };
      w.push_back(params.landmark_pairs.confidence_weights ? trust(t.confidence) * trust(s->confidence) : 1.0);
    }
  }
  if (names.size() < kMinLandmarkPairs)
    throw InvalidInputError("fit: only " + std::to_string(names.size()) +
                            " landmark pairs shared by template and target (need 4)");
  LandmarkPairs p{std::move(names), Eigen::MatrixX3d(a.size(), 3), Eigen::MatrixX3d(b.size(), 3),
                  Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()))};
  for (std::size_t i = 0; i < a.size(); ++i) p.from.row(i) = a[i].transpose(), p.to.row(i) = b[i].transpose();
  p.weight /= p.weight.mean();
  return p;
}

// The template's outer eye-corner distance, or a stand-in from the landmarks' spread.
double template_interocular(const LandmarkSet& landmarks, const Eigen::MatrixX3d& from) {
  if (const Landmark* ro = landmarks.find("right_eye_outer"), *lo = landmarks.find("left_eye_outer"); ro && lo)
    return (ro->xyz - lo->xyz).norm();
  return 0.5 * std::sqrt((from.rowwise() - from.colwise().mean()).rowwise().squaredNorm().mean());
}

}  // namespace fx::fit
