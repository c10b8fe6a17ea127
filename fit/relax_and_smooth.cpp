#include "fit/relax_and_smooth.h"

#include "core/deform/bilateral_smoothing.h"
#include "core/deform/relax_folds.h"

namespace fx::fit {

RelaxedSkin relax_skin(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const Eigen::MatrixX3d& rest,
                       const SkinTriangles& triangles, const std::vector<char>& skin, const std::vector<char>& snapped,
                       const TargetSurface& target, const FitParams& params) {
  RelaxedSkin out;
  out.folded_before = static_cast<int>(folded_triangles(X, TF, triangles.reference_normals, triangles.checked).size());
  if (params.relax && out.folded_before > 0)
    out.V = relax_folds(X, TF, rest, triangles.reference_normals, triangles.checked, skin, snapped, &target.index,
                        params.relax_params)
                .V;
  else
    out.V = X;
  return out;
}

Eigen::MatrixX3d smooth_skin(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const Eigen::MatrixX3d& rest,
                             const SkinTriangles& triangles, const std::vector<char>& skin, const std::vector<char>& snapped,
                             const std::vector<int>& on_triangle, const TargetSurface& target, const FitParams& params) {
  if (!params.smooth) return X;
  Eigen::MatrixX3d Y = bilateral_normal_smoothing(X, TF, skin, params.smoothing);
  for (Eigen::Index v = 0; v < Y.rows(); ++v)
    if (snapped[v]) Y.row(v) = target.index.closest(Y.row(v).transpose(), on_triangle[v]).point.transpose();
  if (params.relax)
    Y = relax_folds(Y, TF, rest, triangles.reference_normals, triangles.checked, skin, snapped, &target.index,
                    params.relax_params)
            .V;
  return Y;
}

}  // namespace fx::fit
