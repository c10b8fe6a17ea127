// facexfer — robust similarity refinement with Ceres.
#pragma once

#include "core/deform/similarity.h"

#include <Eigen/Core>

namespace fx::fit {

struct SimilarityRefineParams {
  //! Huber loss scale in mesh units of `to`: residuals beyond it count linearly, so a few bad
  //! pairs (a misplaced landmark, a wrong closest point) cannot drag the fit. ≤ 0: plain least
  //! squares.
  double huber_scale = 0.0;
  int max_iterations = 100;
};

struct SimilarityFitResult {
  Similarity similarity;
  Eigen::VectorXd residuals;  //!< per pair, |s R from + t − to| (unweighted)
  double initial_cost = 0;
  double final_cost = 0;
  int iterations = 0;
  bool converged = false;
};

//! Minimises Σ wᵢ ρ(|s R xᵢ + t − yᵢ|²) over log-scale, rotation (quaternion on its manifold) and
//! translation, starting from `initial` (e.g. Umeyama). Throws InvalidInputError for < 3 pairs.
SimilarityFitResult refine_similarity(const Eigen::MatrixX3d& from, const Eigen::MatrixX3d& to,
                                      const Similarity& initial,
                                      const Eigen::VectorXd& weights = Eigen::VectorXd(),
                                      const SimilarityRefineParams& params = {});

}  // namespace fx::fit
