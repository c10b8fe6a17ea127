#include "core/deform/similarity.h"

#include "core/errors.h"

#include <Eigen/LU>
#include <Eigen/SVD>

namespace fx {

Eigen::MatrixX3d Similarity::apply(const Eigen::MatrixX3d& P) const {
  return ((scale * P * R.transpose()).rowwise() + t.transpose());
}

Eigen::MatrixX3d Similarity::apply_linear(const Eigen::MatrixX3d& D) const { return scale * D * R.transpose(); }

Similarity compose(const Similarity& outer, const Similarity& inner) {
  Similarity c;
  c.scale = outer.scale * inner.scale;
  c.R = outer.R * inner.R;
  c.t = outer.scale * (outer.R * inner.t) + outer.t;
  return c;
}

Similarity Similarity::inverse() const {
  Similarity inv;
  inv.scale = 1.0 / scale;
  inv.R = R.transpose();
  inv.t = -inv.scale * (inv.R * t);
  return inv;
}

Similarity umeyama_similarity(const Eigen::MatrixX3d& from, const Eigen::MatrixX3d& to, const Eigen::VectorXd& weights) {
  const Eigen::Index n = from.rows();
  if (n < 3 || to.rows() != n) throw InvalidInputError("similarity: needs at least 3 point pairs, got " + std::to_string(n));
  const Eigen::VectorXd w = weights.size() == n ? weights : Eigen::VectorXd::Ones(n);
  const double W = w.sum();
  if (!(W > 0)) throw InvalidInputError("similarity: weights sum to zero");
  const Eigen::RowVector3d mf = (w.asDiagonal() * from).colwise().sum() / W;
  const Eigen::RowVector3d mt = (w.asDiagonal() * to).colwise().sum() / W;
  const Eigen::MatrixX3d A = from.rowwise() - mf, B = to.rowwise() - mt;
  const Eigen::Matrix3d cov = B.transpose() * w.asDiagonal() * A / W;
  const double var_from = (w.asDiagonal() * A.rowwise().squaredNorm()).sum() / W;
  if (!(var_from > 0)) throw InvalidInputError("similarity: source points coincide");
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d S = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2) = -1;
  if (svd.singularValues()(1) <= 1e-12 * svd.singularValues()(0))
    throw InvalidInputError("similarity: points are collinear");
  Similarity s;
  s.R = svd.matrixU() * S.asDiagonal() * svd.matrixV().transpose();
  s.scale = svd.singularValues().dot(S) / var_from;
  s.t = mt.transpose() - s.scale * s.R * mf.transpose();
  return s;
}

}  // namespace fx
