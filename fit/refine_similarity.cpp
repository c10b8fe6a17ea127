#include "fit/refine_similarity.h"

#include "core/errors.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Geometry>

#include <cmath>

namespace fx::fit {

namespace {
// r = sqrt(w) (exp(log_s) R(q) x + t − y)
struct PairResidual {
  Eigen::Vector3d x, y;
  double sqrt_w;
  template <class T>
  bool operator()(const T* log_s, const T* q, const T* t, T* r) const {
    const T p[3] = {T(x.x()), T(x.y()), T(x.z())};
    T rp[3];
    // Eigen quaternion storage is (x, y, z, w); ceres::QuaternionRotatePoint wants (w, x, y, z).
    const T qw[4] = {q[3], q[0], q[1], q[2]};
    ceres::UnitQuaternionRotatePoint(qw, p, rp);
    const T s = exp(log_s[0]);
    for (int k = 0; k < 3; ++k) r[k] = T(sqrt_w) * (s * rp[k] + t[k] - T(y(k)));
    return true;
  }
};
}  // namespace

SimilarityFitResult refine_similarity(const Eigen::MatrixX3d& from, const Eigen::MatrixX3d& to, const Similarity& initial,
                                      const Eigen::VectorXd& weights, const SimilarityRefineParams& params) {
  const Eigen::Index n = from.rows();
  if (n < 3 || to.rows() != n) throw InvalidInputError("similarity refinement: needs at least 3 point pairs");
  double log_s = std::log(initial.scale);
  Eigen::Quaterniond q(initial.R);
  q.normalize();
  double quat[4] = {q.x(), q.y(), q.z(), q.w()};
  double t[3] = {initial.t.x(), initial.t.y(), initial.t.z()};

  ceres::Problem problem;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = weights.size() == n ? weights(i) : 1.0;
    if (!(w > 0)) continue;
    auto* cost = new ceres::AutoDiffCostFunction<PairResidual, 3, 1, 4, 3>(
        new PairResidual{from.row(i).transpose(), to.row(i).transpose(), std::sqrt(w)});
    ceres::LossFunction* loss = params.huber_scale > 0 ? new ceres::HuberLoss(params.huber_scale) : nullptr;
    problem.AddResidualBlock(cost, loss, &log_s, quat, t);
  }
  problem.SetManifold(quat, new ceres::EigenQuaternionManifold);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = params.max_iterations;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  SimilarityFitResult r;
  r.similarity.scale = std::exp(log_s);
  r.similarity.R = Eigen::Quaterniond(quat[3], quat[0], quat[1], quat[2]).normalized().toRotationMatrix();
  r.similarity.t = Eigen::Vector3d(t[0], t[1], t[2]);
  r.initial_cost = summary.initial_cost;
  r.final_cost = summary.final_cost;
  r.iterations = static_cast<int>(summary.iterations.size());
  r.converged = summary.termination_type == ceres::CONVERGENCE;
  r.residuals.resize(n);
  for (Eigen::Index i = 0; i < n; ++i)
    r.residuals(i) = (r.similarity.apply(Eigen::Vector3d(from.row(i).transpose())) - to.row(i).transpose()).norm();
  return r;
}

}  // namespace fx::fit
