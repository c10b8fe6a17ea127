#include "fit/warps.h"

#include "core/deform/rbf_warp.h"
#include "core/geometry/measures.h"

namespace fx::fit {

namespace {
constexpr std::size_t kMinRbfPairs = 8;  // fewer: the level stops
}  // namespace

Eigen::MatrixX3d warp_by_landmarks(Eigen::MatrixX3d X, const LandmarkPairs& lm, const Similarity& S, double iod,
                                   const FitParams& params) {
  const Eigen::MatrixX3d c = S.apply(lm.from);
  const bool sparse = static_cast<int>(lm.names.size()) < params.warps.sparse_landmark_count;
  const RbfKernel kernel = sparse ? RbfKernel::Gaussian : params.warps.landmark_kernel;
  const bool gaussian = kernel == RbfKernel::Gaussian;
  const double lambda = sparse ? params.warps.sparse_landmark_regularization : params.warps.landmark_regularization_iod;
  const RbfWarp w = fit_rbf(c, lm.to - c,
                            {.kernel = kernel,
                             .regularization = lambda * (gaussian ? 1.0 : iod),
                             .gaussian_width = params.warps.landmark_gaussian_width_iod * iod,
                             .affine = !gaussian});
  X += w.displacement(X);
  return X;
}

Eigen::MatrixX3d warp_densely(Eigen::MatrixX3d X, const Eigen::MatrixX3d& TV, const Eigen::MatrixX3i& TF,
                              const std::vector<int>& skin_ids, const TargetSurface& target, double iod,
                              const FitParams& params) {
  const int levels = static_cast<int>(params.warps.rbf_levels.size());
  for (int level = 0; level < levels; ++level) {
    const double f = levels > 1 ? static_cast<double>(level) / (levels - 1) : 1.0;
    const double gate = iod * (params.warps.gate_first_iod * (1 - f) + params.warps.gate_last_iod * f);
    const std::vector<int> centres = spread_on_template(TV, skin_ids, params.warps.rbf_levels[level]);
    for (int it = 0; it < params.warps.iterations_per_level; ++it) {
      const Eigen::MatrixX3d N = vertex_normals(X, TF);
      const Pairs p = dense_pairs(X, N, centres, target, gate);
      if (p.index.size() < kMinRbfPairs) break;
      const RbfWarp w = fit_rbf(p.from, p.to - p.from, {.regularization = params.warps.dense_regularization_iod * iod});
      X += w.displacement(X);
    }
  }
  return X;
}

RestShape rest_on_warp(const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& warped, const std::vector<int>& pulling,
                       const Similarity& placed) {
  if (pulling.size() < kMinLandmarkPairs) return {rest, placed};
  Eigen::MatrixX3d from(pulling.size(), 3), to(pulling.size(), 3);
  for (std::size_t i = 0; i < pulling.size(); ++i) from.row(i) = rest.row(pulling[i]), to.row(i) = warped.row(pulling[i]);
  const Similarity onto_warp = umeyama_similarity(from, to);
  return {onto_warp.apply(rest), compose(onto_warp, placed)};
}

}  // namespace fx::fit
