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
  //! Ceres iterations, at most.
  int max_iterations = 100;
};

struct SimilarityFitResult {
  //! Maps `from` onto `to`.
  Similarity similarity;
  Eigen::VectorXd residuals;  //!< per pair, |s R from + t − to| (unweighted)
  //! Ceres cost (½ Σ ρ) at `initial`.
  double initial_cost = 0;
  //! Ceres cost at the result.
  double final_cost = 0;
  //! Ceres iterations run.
  int iterations = 0;
  //! Ceres reported convergence (not an iteration limit).
  bool converged = false;
};

//! Minimises Σ ρ(wᵢ |s R xᵢ + t − yᵢ|²) over log-scale, rotation (quaternion on its manifold) and
//! translation, starting from `initial` (e.g. Umeyama; scale > 0). `weights`: one per pair, pairs
//! with weight ≤ 0 are left out; any other size means all 1. Throws InvalidInputError for < 3
//! pairs or when `from` and `to` differ in row count.
SimilarityFitResult refine_similarity(const Eigen::MatrixX3d& from, const Eigen::MatrixX3d& to, const Similarity& initial,
                                      const Eigen::VectorXd& weights = Eigen::VectorXd(),
                                      const SimilarityRefineParams& params = {});

}  // namespace fx::fit
