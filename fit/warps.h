// facexfer — stage 2 of the fit: the similarity-placed template warped onto the target by RBFs.
#pragma once

#include "core/deform/similarity.h"
#include "fit/dense_pairs.h"
#include "fit/fit_types.h"
#include "fit/landmark_pairs.h"

#include <Eigen/Core>

#include <vector>

namespace fx::fit {

//! X (the similarity-placed template) warped by an RBF through the landmark pairs: the kernel
//! WarpStageParams::landmark_kernel, or a local Gaussian for fewer than
//! WarpStageParams::sparse_landmark_count pairs. `iod` in target units.
Eigen::MatrixX3d warp_by_landmarks(Eigen::MatrixX3d X, const LandmarkPairs& lm, const Similarity& S, double iod,
                                   const FitParams& params);

//! X warped coarse to fine (WarpStageParams::rbf_levels) by RBFs pulling `skin_ids` samples to their
//! closest target points, the gate shrinking from WarpStageParams::gate_first_iod to gate_last_iod.
//! The samples (RBF centres) are spread over the template's own shape TV (spread_on_template), not
//! over the shape being warped, whose picks would follow every rounding of the levels before:
//! farthest-point sampling is full of ties on a left–right symmetric template (docs/algorithms.md).
Eigen::MatrixX3d warp_densely(Eigen::MatrixX3d X, const Eigen::MatrixX3d& TV, const Eigen::MatrixX3i& TF,
                              const std::vector<int>& skin_ids, const TargetSurface& target, double iod,
                              const FitParams& params);

//! The rest shape the slide restores and folds are judged against, and its placement.
struct RestShape {
  Eigen::MatrixX3d V;
  Similarity similarity;  //!< template → target (FitResult::rest_similarity)
};

//! `rest` (placed by `placed`) moved by the similarity that best maps it onto the densely warped
//! template `warped` over the skin that pulled the warp (`pulling`; Umeyama), or left as it is
//! with fewer than kMinLandmarkPairs (WarpStageParams::place_rest_on_dense_warp).
RestShape rest_on_warp(const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& warped, const std::vector<int>& pulling,
                       const Similarity& placed);

}  // namespace fx::fit
