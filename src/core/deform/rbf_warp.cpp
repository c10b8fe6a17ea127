#include "core/deform/rbf_warp.h"

#include "core/errors.h"

#include <Eigen/LU>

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

Eigen::MatrixX3d RbfWarp::displacement(const Eigen::MatrixX3d& X) const {
  Eigen::MatrixX3d D(X.rows(), 3);
  const Eigen::Index n = centers.rows();
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const Eigen::RowVector3d x = X.row(i);
    Eigen::RowVector3d d = x * affine.topRows<3>() + affine.row(3);
    for (Eigen::Index c = 0; c < n; ++c) d += kernel(params, (x - centers.row(c)).norm()) * weights.row(c);
    D.row(i) = d;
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
