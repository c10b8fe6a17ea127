#include "core/deform/rbf_warp.h"

#include "core/errors.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fx {

namespace {
double kernel(const RbfParams& p, double r) {
  switch (p.kernel) {
    case RbfKernel::Linear: return r;
    case RbfKernel::Cubic: return r * r * r;
    case RbfKernel::Gaussian: return std::exp(-(r * r) / (p.gaussian_width * p.gaussian_width));
  }
  return r;
}
}  // namespace

namespace {
// Σ_c φ(|x − c|) w_c over blocks of points (they stay in cache while every centre passes), the
// distances computed from exact coordinate differences, vectorised by Eigen's array types.
template <class Phi>
void add_kernel_sums(const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& centers, const Eigen::MatrixX3d& weights, Phi phi,
                     Eigen::MatrixX3d& D) {
  constexpr Eigen::Index kBlock = 512;
  for (Eigen::Index start = 0; start < X.rows(); start += kBlock) {
    const Eigen::Index len = std::min(kBlock, X.rows() - start);
    const Eigen::ArrayXd x = X.col(0).segment(start, len), y = X.col(1).segment(start, len),
                         z = X.col(2).segment(start, len);
    Eigen::ArrayXd dx = Eigen::ArrayXd::Zero(len), dy = Eigen::ArrayXd::Zero(len), dz = Eigen::ArrayXd::Zero(len), k(len);
    for (Eigen::Index c = 0; c < centers.rows(); ++c) {
      k = phi(((x - centers(c, 0)).square() + (y - centers(c, 1)).square() + (z - centers(c, 2)).square()));
      dx += k * weights(c, 0);
      dy += k * weights(c, 1);
      dz += k * weights(c, 2);
    }
    D.col(0).segment(start, len).array() += dx;
    D.col(1).segment(start, len).array() += dy;
    D.col(2).segment(start, len).array() += dz;
  }
}
}  // namespace

Eigen::MatrixX3d RbfWarp::displacement(const Eigen::MatrixX3d& X) const {
  Eigen::MatrixX3d D(X.rows(), 3);
  for (Eigen::Index i = 0; i < X.rows(); ++i) D.row(i) = X.row(i) * affine.topRows<3>() + affine.row(3);
  // φ of the squared distance, per kernel.
  switch (params.kernel) {
    case RbfKernel::Linear:
      add_kernel_sums(
          X, centers, weights, [](const auto& r2) { return r2.sqrt(); }, D);
      break;
    case RbfKernel::Cubic:
      add_kernel_sums(
          X, centers, weights, [](const auto& r2) { return r2 * r2.sqrt(); }, D);
      break;
    case RbfKernel::Gaussian: {
      const double inv = 1.0 / (params.gaussian_width * params.gaussian_width);
      add_kernel_sums(
          X, centers, weights, [inv](const auto& r2) { return (-inv * r2).exp(); }, D);
      break;
    }
  }
  return D;
}

RbfWarp fit_rbf(const Eigen::MatrixX3d& centers, const Eigen::MatrixX3d& D, const RbfParams& params) {
  const Eigen::Index n = centers.rows();
  const Eigen::Index m = params.affine ? 4 : 0;
  if (n == 0) throw SolverError("rbf: no centres");
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + m, n + m);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) A(i, j) = A(j, i) = kernel(params, (centers.row(i) - centers.row(j)).norm());
    // Smoothing splines add λ times the Green's function's sign: the biharmonic Green's function
    // in 3D is −r/(8π), so for φ(r) = r the term enters negatively (keeping the system definite
    // on the polynomial-free subspace); r³ and the Gaussian are conditionally positive definite.
    const double sign = params.kernel == RbfKernel::Linear ? -1.0 : 1.0;
    A(i, i) = kernel(params, 0) + sign * params.regularization;
  }
  if (m) {
    A.block(0, n, n, 3) = centers;
    A.block(0, n + 3, n, 1).setOnes();
    A.block(n, 0, m, n) = A.block(0, n, n, m).transpose();
  }
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n + m, 3);
  rhs.topRows(n) = D;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
  const Eigen::MatrixXd x = lu.solve(rhs);
  const double residual = (A * x - rhs).norm(), scale = rhs.norm() + std::numeric_limits<double>::min();
  if (!x.allFinite() || residual > 1e-6 * scale + 1e-12)
    throw SolverError("rbf: singular system (coincident or coplanar centres?)");
  RbfWarp w;
  w.centers = centers;
  w.weights = x.topRows(n);
  if (m) w.affine = x.bottomRows(4);
  w.params = params;
  return w;
}

std::vector<int> farthest_point_sample(const Eigen::MatrixX3d& P, int count, int first) {
  std::vector<int> out;
  if (P.rows() == 0) return out;
  count = std::min<int>(count, static_cast<int>(P.rows()));
  Eigen::VectorXd d = Eigen::VectorXd::Constant(P.rows(), std::numeric_limits<double>::infinity());
  int next = first;
  for (int k = 0; k < count; ++k) {
    out.push_back(next);
    d = d.cwiseMin((P.rowwise() - P.row(next)).rowwise().squaredNorm());
    d.maxCoeff(&next);
  }
  return out;
}

}  // namespace fx
