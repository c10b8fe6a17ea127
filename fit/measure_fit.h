// facexfer — stage 11 of the fit: how the fitted skin lies on the target.
#pragma once

#include "core/deform/similarity.h"
#include "fit/dense_pairs.h"
#include "fit/fit_types.h"
#include "fit/landmark_pairs.h"
#include "fit/skin_triangles.h"

#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace fx::fit {

struct FitMeasures {
  Eigen::VectorXd distance;  //!< per vertex: a skin vertex's distance to the target, NaN for the rest
  //! Mean and largest of those distances over the skin not `absent` (target units).
  double mean_distance = 0, max_distance = 0;
  //! Per landmark pair: the template landmark's surface point on the fit (without one: moved by
  //! `placed`) to the target's point, target units.
  std::vector<std::pair<std::string, double>> landmark_residuals;
  int folded = 0;      //!< skin triangles folded against the rest shape
  int inside_out = 0;  //!< skin triangles lying on the target inside-out (inside_out_count)
};

//! The measures of the fitted X. `on_triangle`: each snapped vertex's last target triangle
//! (hints for the closest points), −1 elsewhere.
FitMeasures measure_fit(const Eigen::MatrixX3d& X, const FitInput& in, const LandmarkPairs& lm,
                        const std::vector<int>& skin_ids, const std::vector<char>& absent,
                        const std::vector<int>& on_triangle, const SkinTriangles& triangles, const TargetSurface& target,
                        const Similarity& placed, double iod, const FitParams& params);

}  // namespace fx::fit
