#include "fit/measure_fit.h"

#include "core/deform/relax_folds.h"
#include "fit/tuck_cycles.h"

#include <algorithm>
#include <limits>

namespace fx::fit {

FitMeasures measure_fit(const Eigen::MatrixX3d& X, const FitInput& in, const LandmarkPairs& lm,
                        const std::vector<int>& skin_ids, const std::vector<char>& absent,
                        const std::vector<int>& on_triangle, const SkinTriangles& triangles, const TargetSurface& target,
                        const Similarity& placed, double iod, const FitParams& params) {
  FitMeasures r;
  r.folded = static_cast<int>(folded_triangles(X, *in.template_F, triangles.reference_normals, triangles.checked).size());
  r.inside_out = inside_out_count(X, *in.template_F, triangles, target, iod, params);
  double sum = 0;
  r.distance = Eigen::VectorXd::Constant(X.rows(), std::numeric_limits<double>::quiet_NaN());
  int counted = 0;
  for (int v : skin_ids) {
    const double d = target.index.closest(X.row(v).transpose(), on_triangle[v]).distance;
    r.distance(v) = d;
    if (absent[v]) continue;  // behind the target's surface on purpose
    sum += d, ++counted;
    r.max_distance = std::max(r.max_distance, d);
  }
  r.mean_distance = counted == 0 ? 0 : sum / counted;
  const LandmarkSet carried = carry_landmarks(*in.template_landmarks, *in.template_F, X);
  for (std::size_t i = 0; i < lm.names.size(); ++i) {
    const Landmark* c = carried.find(lm.names[i]);
    const Eigen::Vector3d fitted = c ? c->xyz : placed.apply(in.template_landmarks->find(lm.names[i])->xyz);
    const Eigen::Vector3d target_point = lm.to.row(i).transpose();
    r.landmark_residuals.emplace_back(lm.names[i], (fitted - target_point).norm());
  }
  return r;
}

}  // namespace fx::fit
