// Tests of src/core/geometry/closest_point.cpp: exact closest points and their hints.
#include "core/geometry/closest_point.h"
#include "core/deform/similarity.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

namespace fx {
namespace {

TEST(ClosestPoint, MatchesBruteForce) {
  const Mesh s = test::sphere_mesh(2.0, 3, Eigen::Vector3d(1, 0, -1));
  const SurfaceIndex index(s.V, s.F);
  const Eigen::MatrixX3d Q = test::random_points(100, 9, 4.0);
  for (int i = 0; i < Q.rows(); ++i) {
    const Eigen::Vector3d q = Q.row(i).transpose();
    double best = std::numeric_limits<double>::infinity();
    for (int t = 0; t < s.triangle_count(); ++t)
      best =
          std::min(best, closest_point_on_triangle(q, s.V.row(s.F(t, 0)), s.V.row(s.F(t, 1)), s.V.row(s.F(t, 2))).distance);
    const ClosestPoint c = index.closest(q);
    EXPECT_NEAR(c.distance, best, 1e-12);
    EXPECT_NEAR((c.point - q).norm(), c.distance, 1e-12);
    EXPECT_NEAR(c.barycentric.sum(), 1.0, 1e-12);
    EXPECT_GE(c.barycentric.minCoeff(), -1e-12);
  }
}

TEST(ClosestPoint, AHintNeverChangesTheAnswer) {
  // Any hint — the right triangle, a neighbour, one across the sphere, none, out of range —
  // gives exactly the unhinted closest point (same triangle, same point).
  const Mesh s = test::sphere_mesh(2.0, 3, Eigen::Vector3d(1, 0, -1));
  const SurfaceIndex index(s.V, s.F);
  const Eigen::MatrixX3d Q = test::random_points(200, 11, 4.0);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> any(0, s.triangle_count() - 1);
  for (int i = 0; i < Q.rows(); ++i) {
    const Eigen::Vector3d q = Q.row(i).transpose();
    const ClosestPoint exact = index.closest(q);
    for (const int hint : {exact.triangle, any(rng), any(rng), -1, s.triangle_count()}) {
      const ClosestPoint c = index.closest(q, hint);
      EXPECT_EQ(c.triangle, exact.triangle) << "hint " << hint;
      EXPECT_LT((c.point - exact.point).norm(), 1e-12);
    }
  }
}

TEST(NearestCorner, IsTheCornerWithTheLargestWeightTiesToTheLowerOne) {
  Eigen::MatrixX3i F(2, 3);
  F << 0, 1, 2, 3, 2, 1;
  EXPECT_EQ(nearest_corner(F, 0, {0.2, 0.7, 0.1}), 1);
  EXPECT_EQ(nearest_corner(F, 1, {0.2, 0.1, 0.7}), 1);  // corner 2 of triangle 1
  EXPECT_EQ(nearest_corner(F, 1, {0.9, 0.05, 0.05}), 3);
  EXPECT_EQ(nearest_corner(F, 1, {0.5, 0.5, 0.0}), 3);  // a tie: the lower corner
}

}  // namespace
}  // namespace fx
