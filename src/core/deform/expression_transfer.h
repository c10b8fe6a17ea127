// facexfer — carry template expressions onto a fitted neutral (Noh & Neumann, "Expression
// cloning", SIGGRAPH 2001: motion vectors transferred with local scale and orientation; the seed
// paper's §D "proportional" transfer is the global special case).
#pragma once

#include "core/deform/similarity.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace fx {

enum class TransferMode {
  //! Every motion vector rotated and scaled by the fitted similarity (template → target frame).
  Similarity,
  //! Each motion rotated and scaled by the local frame change between the similarity-placed
  //! template and the fitted neutral around its vertex (best rotation of the vertex's edge star,
  //! as in ARAP's local step, Sorkine & Alexa 2007), for targets whose shape differs strongly.
  LocalFrames,
};

struct TransferParams {
  //! How a motion is carried into the target frame.
  TransferMode mode = TransferMode::Similarity;
  //! LocalFrames: rings of neighbours whose edges define a vertex's frame (1 = one-ring). Two
  //! rings steady the frame on small, noisy triangles.
  int rings = 2;
  //! LocalFrames: clamp of the local scale relative to the similarity's scale (a vertex squeezed
  //! by the fit must not amplify its motion without bound).
  double max_scale_ratio = 2.0;
};

//! Per-vertex linear maps taking a template-frame motion vector to the target frame, prepared
//! once per target and applied to every expression.
struct ExpressionTransfer {
  std::vector<Eigen::Matrix3d> map;  //!< per vertex: scale · rotation
};

//! Prepares the per-vertex maps. `template_V`/`F` the template neutral, `fitted_V` the fitted
//! neutral (same topology: same vertex count, F indexes both), `S` the fitted template → target
//! similarity. With TransferMode::Similarity every map is S.scale · S.R. Throws InvalidInputError
//! when template_V and fitted_V differ in vertex count.
ExpressionTransfer prepare_expression_transfer(const Eigen::MatrixX3d& template_V, const Eigen::MatrixX3i& F,
                                               const Eigen::MatrixX3d& fitted_V, const Similarity& S,
                                               const TransferParams& params = {});

//! The target-frame motion (target units) for a template-frame motion (expression − neutral, per
//! vertex, template units). Throws InvalidInputError when the motion's row count is not the
//! transfer's vertex count.
Eigen::MatrixX3d transfer_motion(const ExpressionTransfer& transfer, const Eigen::MatrixX3d& template_motion);

//! neutral + Σ_k weights[k] · motions[k] (blendshape interpolation; weights outside [0, 1] allowed).
//! Preconditions: one weight per motion, every motion with the neutral's row count.
Eigen::MatrixX3d blend_motions(const Eigen::MatrixX3d& neutral, const std::vector<Eigen::MatrixX3d>& motions,
                               const std::vector<double>& weights);

}  // namespace fx
