// Tests of src/core/deform/bilateral_smoothing.cpp: bilateral-normal smoothing.
#include "core/deform/bilateral_smoothing.h"
#include "core/deform/similarity.h"
#include "core/errors.h"
#include "core/geometry/closest_point.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

namespace fx {
namespace {

TEST(BilateralSmoothing, DenoisesButKeepsAsharpCrease) {
  // A roof: two planes meeting at 90 degrees along x = 0.5, finely triangulated, with noise.
  Mesh g = test::grid_mesh(24);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.004);
  Eigen::MatrixX3d clean = g.V;
  for (int v = 0; v < g.vertex_count(); ++v) clean(v, 2) = 0.5 - std::abs(g.V(v, 0) - 0.5);
  Eigen::MatrixX3d noisy = clean;
  for (int v = 0; v < g.vertex_count(); ++v) noisy(v, 2) += noise(rng);
  const std::vector<char> movable(g.vertex_count(), 1);
  const Eigen::MatrixX3d smooth = bilateral_normal_smoothing(noisy, g.F, movable);
  auto plane_error = [&](const Eigen::MatrixX3d& X) {
    double e = 0;
    for (int v = 0; v < g.vertex_count(); ++v) e += std::abs(X(v, 2) - (0.5 - std::abs(X(v, 0) - 0.5)));
    return e / g.vertex_count();
  };
  EXPECT_LT(plane_error(smooth), 0.5 * plane_error(noisy));
  // Crease kept: the ridge line stays at the apex height (an isotropic smoother rounds it off).
  double ridge = 0;
  int n = 0;
  for (int v = 0; v < g.vertex_count(); ++v)
    if (std::abs(g.V(v, 0) - 0.5) < 1e-9 && g.V(v, 1) > 0.1 && g.V(v, 1) < 0.9) ridge += smooth(v, 2), ++n;
  EXPECT_NEAR(ridge / n, 0.5, 0.004);
  // A clean roof stays (the 90° crease's range weight, exp(-8), lets only a trace leak across).
  EXPECT_LT((bilateral_normal_smoothing(clean, g.F, movable) - clean).cwiseAbs().maxCoeff(), 1e-4);
  // Nothing movable, nothing moves.
  EXPECT_EQ(bilateral_normal_smoothing(noisy, g.F, std::vector<char>(g.vertex_count(), 0)), noisy);
}

}  // namespace
}  // namespace fx
