#include "fit/slide_skin.h"

#include "core/deform/laplacian.h"

#include <algorithm>

namespace fx::fit {

SlideResult slide_skin(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const Eigen::MatrixX3d& rest,
                       const std::vector<char>& snapped, const TargetSurface& target, const FitParams& params) {
  if (!params.slide) {
    SlideResult still;
    still.V = X;
    still.triangle.assign(static_cast<std::size_t>(X.rows()), -1);
    return still;
  }
  return slide_on_surface(X, TF, rest, snapped, target.index, params.slide_params);
}

Eigen::MatrixX3d rebuild_absent(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const Eigen::MatrixX3d& rest,
                                const std::vector<char>& absent) {
  if (std::none_of(absent.begin(), absent.end(), [](char a) { return a != 0; })) return X;
  std::vector<char> known(static_cast<std::size_t>(X.rows()), 1);
  for (Eigen::Index v = 0; v < X.rows(); ++v) known[v] = !absent[v];
  return laplacian_edit(TF, X, known, rest);
}

}  // namespace fx::fit
