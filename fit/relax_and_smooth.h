// facexfer — stages 8 and 9 of the fit: folds relaxed, the skin smoothed, both keeping the
// snapped skin on the target.
#pragma once

#include "fit/dense_pairs.h"
#include "fit/fit_types.h"
#include "fit/skin_triangles.h"

#include <Eigen/Core>

#include <vector>

namespace fx::fit {

struct RelaxedSkin {
  Eigen::MatrixX3d V;
  int folded_before = 0;  //!< skin triangles folded against the rest shape before
};

//! X's skin triangles folded against the rest shape relaxed (relax_folds, FitParams::
//! relax_params), the `snapped` vertices kept on the target; X itself when none is folded or
//! without FitParams::relax.
RelaxedSkin relax_skin(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const Eigen::MatrixX3d& rest,
                       const SkinTriangles& triangles, const std::vector<char>& skin, const std::vector<char>& snapped,
                       const TargetSurface& target, const FitParams& params);

//! Bilateral-normal smoothing of X's skin (FitParams::smoothing), the `snapped` vertices then
//! re-projected onto the target from their last triangle (`on_triangle`, hints), and what it
//! folded relaxed (with FitParams::relax). X itself without FitParams::smooth.
Eigen::MatrixX3d smooth_skin(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const Eigen::MatrixX3d& rest,
                             const SkinTriangles& triangles, const std::vector<char>& skin, const std::vector<char>& snapped,
                             const std::vector<int>& on_triangle, const TargetSurface& target, const FitParams& params);

}  // namespace fx::fit
