// Tests of src/core/deform/rbf_warp.cpp: RBF warps and farthest-point sampling.
#include "core/deform/rbf_warp.h"
#include "core/deform/similarity.h"
#include "core/geometry/closest_point.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

namespace fx {
namespace {

TEST(Rbf, InterpolatesItsCentresExactlyWithoutRegularisation) {
  const Eigen::MatrixX3d C = test::random_points(60, 3);
  const Eigen::MatrixX3d D = test::random_points(60, 4, 0.1);
  for (RbfKernel k : {RbfKernel::Linear, RbfKernel::Cubic, RbfKernel::Gaussian}) {
    const RbfWarp w = fit_rbf(C, D, {.kernel = k, .gaussian_width = 0.8});
    EXPECT_LT((w.displacement(C) - D).cwiseAbs().maxCoeff(), 1e-9) << static_cast<int>(k);
  }
}

TEST(Rbf, ReproducesAnAffineFieldEverywhere) {
  const Eigen::MatrixX3d C = test::random_points(20, 5);
  Eigen::Matrix3d A;
  A << 0.1, -0.2, 0.05, 0.0, 0.3, 0.1, -0.1, 0.0, 0.2;
  const Eigen::RowVector3d b(0.5, -1, 2);
  const auto field = [&](const Eigen::MatrixX3d& X) -> Eigen::MatrixX3d { return (X * A).rowwise() + b; };
  const RbfWarp w = fit_rbf(C, field(C));
  const Eigen::MatrixX3d X = test::random_points(50, 6, 3.0);
  EXPECT_LT((w.displacement(X) - field(X)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Rbf, RegularisationSmoothsAndStaysSolvable) {
  const Eigen::MatrixX3d C = test::random_points(80, 7);
  const Eigen::MatrixX3d D = test::random_points(80, 8, 0.1);
  double previous = 0;
  for (double lambda : {0.01, 0.1, 0.5, 2.0}) {
    const RbfWarp w = fit_rbf(C, D, {.regularization = lambda});
    ASSERT_TRUE(w.weights.allFinite());
    const double residual = (w.displacement(C) - D).norm();
    EXPECT_GT(residual, previous) << lambda;  // more smoothing, less fidelity: monotone
    EXPECT_LT(residual, D.norm() * 1.0001);
    previous = residual;
  }
}

TEST(Rbf, FarthestPointSampleSpreads) {
  const Mesh g = test::grid_mesh(20);
  const auto s = farthest_point_sample(g.V, 4);
  ASSERT_EQ(s.size(), 4u);
  // From corner 0 the farthest point is the opposite corner.
  EXPECT_EQ(g.V.row(s[1]), Eigen::RowVector3d(1, 1, 0));
  std::vector<int> sorted = s;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end());
}

}  // namespace
}  // namespace fx
