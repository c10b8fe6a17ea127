#include "core/deform/expression_transfer.h"

#include "core/errors.h"
#include "core/geometry/adjacency.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cassert>

namespace fx {

namespace {

// Best rotation R and scale s with s·R·(template edge) ≈ fitted edge over the vertex's star
// (Umeyama without translation: the star's centre is the vertex itself).
Eigen::Matrix3d local_map(const Eigen::MatrixX3d& TV, const Eigen::MatrixX3d& XV, int v, const std::vector<int>& star,
                          const Similarity& S, double max_ratio) {
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double template_sq = 0, fitted_sq = 0;
  for (int u : star) {
    const Eigen::Vector3d a = S.R * (TV.row(u) - TV.row(v)).transpose();  // in the target's orientation
    const Eigen::Vector3d b = (XV.row(u) - XV.row(v)).transpose();
    cov += b * a.transpose();
    template_sq += a.squaredNorm();
    fitted_sq += b.squaredNorm();
  }
  if (star.size() < 2 || template_sq <= 0 || fitted_sq <= 0) return S.scale * S.R;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
  const Eigen::Matrix3d local_rotation = svd.matrixU() * D * svd.matrixV().transpose();
  const double trace = (svd.singularValues().asDiagonal() * D).trace();
  const double ratio = std::clamp(trace / template_sq / S.scale, 1.0 / max_ratio, max_ratio);
  return ratio * S.scale * local_rotation * S.R;
}

}  // namespace

ExpressionTransfer prepare_expression_transfer(const Eigen::MatrixX3d& template_V, const Eigen::MatrixX3i& F,
                                               const Eigen::MatrixX3d& fitted_V, const Similarity& S,
                                               const TransferParams& params) {
  if (template_V.rows() != fitted_V.rows())
    throw InvalidInputError("expression transfer: template has " + std::to_string(template_V.rows()) +
                            " vertices, fitted neutral " + std::to_string(fitted_V.rows()));
  const int nv = static_cast<int>(template_V.rows());
  ExpressionTransfer out;
  out.map.assign(nv, S.scale * S.R);
  if (params.mode == TransferMode::Similarity) return out;

  const Adjacency ring = vertex_vertex_adjacency(F, nv);
  std::vector<int> stamp(nv, -1), star;  // stamp[u] == v: u is in v's star already
  for (int v = 0; v < nv; ++v) {
    // The star of `rings` rings around v (the vertex itself contributes no edge).
    star.clear();
    stamp[v] = v;
    grow_rings(ring, {v}, params.rings, [&](int u) {
      if (stamp[u] == v) return false;
      stamp[u] = v;
      star.push_back(u);
      return true;
    });
    out.map[v] = local_map(template_V, fitted_V, v, star, S, params.max_scale_ratio);
  }
  return out;
}

Eigen::MatrixX3d transfer_motion(const ExpressionTransfer& transfer, const Eigen::MatrixX3d& template_motion) {
  if (static_cast<std::size_t>(template_motion.rows()) != transfer.map.size())
    throw InvalidInputError("expression transfer: motion has " + std::to_string(template_motion.rows()) +
                            " vertices, the fitted neutral " + std::to_string(transfer.map.size()));
  Eigen::MatrixX3d out(template_motion.rows(), 3);
  for (Eigen::Index v = 0; v < template_motion.rows(); ++v)
    out.row(v) = (transfer.map[v] * template_motion.row(v).transpose()).transpose();
  return out;
}

Eigen::MatrixX3d blend_motions(const Eigen::MatrixX3d& neutral, const std::vector<Eigen::MatrixX3d>& motions,
                               const std::vector<double>& weights) {
  assert(motions.size() == weights.size());
  Eigen::MatrixX3d out = neutral;
  for (std::size_t k = 0; k < motions.size(); ++k)
    if (weights[k] != 0) out += weights[k] * motions[k];
  return out;
}

}  // namespace fx
