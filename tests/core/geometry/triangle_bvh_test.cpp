// Tests of src/core/geometry/triangle_bvh.cpp: the triangle BVH: rays and closest points.
#include "core/geometry/triangle_bvh.h"
#include "core/geometry/adjacency.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <numbers>
#include <random>
#include <set>

namespace fx {
namespace {

TEST(TriangleBvh, RayHitsSphereAtAnalyticDistance) {
  const Mesh s = test::sphere_mesh(1.0, 4);
  const TriangleBvh bvh(s.V, s.F);
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const auto hit = bvh.intersect(Eigen::Vector3d::Zero(), d);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->t, 1.0, 0.01);
    // The hit point is the barycentric combination of the triangle's corners.
    const Eigen::Vector3d p = hit->barycentric(0) * s.V.row(s.F(hit->triangle, 0)).transpose() +
                              hit->barycentric(1) * s.V.row(s.F(hit->triangle, 1)).transpose() +
                              hit->barycentric(2) * s.V.row(s.F(hit->triangle, 2)).transpose();
    EXPECT_NEAR((p - hit->t * d).norm(), 0, 1e-12);
    EXPECT_TRUE(bvh.occluded(Eigen::Vector3d::Zero(), d));
    EXPECT_FALSE(bvh.occluded(Eigen::Vector3d::Zero(), d, 0, 0.9));
    EXPECT_FALSE(bvh.occluded(3 * d, d));  // pointing away, outside
  }
}

// Rays along an axis, through grid vertices and edges whose coordinates are the boxes' faces, with
// +0 and -0 in their other components: every one hits the grid (a slab test taking 0 * inf lost
// those with a -0 whose origin lay on a box's face).
TEST(TriangleBvh, RaysAlongAnAxisThroughBoxFacesHitWhateverTheSignOfZero) {
  const Mesh grid = test::grid_mesh(4);
  const TriangleBvh bvh(grid.V, grid.F);
  int rays = 0;
  for (int i = 0; i <= 8; ++i)
    for (int j = 0; j <= 8; ++j)
      for (const double sx : {0.0, -0.0})
        for (const double sy : {0.0, -0.0})
          for (const double sz : {1.0, -1.0}) {
            const Eigen::Vector3d o(i / 8.0, j / 8.0, sz), d(sx, sy, -sz);
            const auto hit = bvh.intersect(o, d);
            ASSERT_TRUE(hit.has_value()) << "origin " << o.transpose() << " direction " << d.transpose();
            EXPECT_DOUBLE_EQ(hit->t, 1.0);
            EXPECT_TRUE(bvh.occluded(o, d));
            ++rays;
          }
  EXPECT_EQ(rays, 81 * 8);
}

// Oblique rays through points on the edges two triangles share, and through vertices, of a
// turned grid whose coordinates are not exact in binary: each hits (exactly tested barycentric
// bounds let rounding put such a point just outside both triangles).
TEST(TriangleBvh, RaysThroughSharedEdgesAndVerticesOfATurnedGridHit) {
  Mesh grid = test::grid_mesh(10);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (int v = 0; v < grid.vertex_count(); ++v)
    grid.V.row(v) = (R * grid.V.row(v).transpose() + Eigen::Vector3d(0.1, -0.3, 0.7)).transpose();
  const TriangleBvh bvh(grid.V, grid.F);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  const Eigen::Vector3d normal = R.col(2);
  int rays = 0, missed = 0;
  for (int f = 0; f < grid.triangle_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = grid.V.row(grid.F(f, k)), b = grid.V.row(grid.F(f, (k + 1) % 3));
      for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3d p = i == 0 ? a : Eigen::Vector3d(a + unit(rng) * (b - a));
        const Eigen::Vector3d d =
            (-normal + 0.5 * (unit(rng) - 0.5) * R.col(0) + 0.5 * (unit(rng) - 0.5) * R.col(1)).normalized();
        // Only points inside the grid (not on its border, where a ray may rightly miss).
        const Eigen::Vector3d local = R.transpose() * (p - Eigen::Vector3d(0.1, -0.3, 0.7));
        if (local.x() < 1e-6 || local.x() > 1 - 1e-6 || local.y() < 1e-6 || local.y() > 1 - 1e-6) continue;
        ++rays;
        missed += !bvh.intersect(p - d, d).has_value();
      }
    }
  EXPECT_GT(rays, 1000);
  EXPECT_EQ(missed, 0) << "of " << rays;
}

TEST(TriangleBvh, ClosestHitAmongSeveral) {
  const Mesh a = test::sphere_mesh(1.0, 2), b = test::sphere_mesh(2.0, 2);
  const Mesh both = test::concatenate(a, b);
  const TriangleBvh bvh(both.V, both.F);
  const auto hit = bvh.intersect(Eigen::Vector3d(0, 0, -5), Eigen::Vector3d(0, 0, 1));
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 3.0, 0.05);
  EXPECT_GE(hit->triangle, a.triangle_count());
}

// Branch and bound must return what testing every triangle returns, also on a mesh whose
// triangles differ in size by orders of magnitude and with a filter and a distance limit.
TEST(TriangleBvh, ClosestPointMatchesBruteForceWithFilterAndLimit) {
  Mesh big = test::sphere_mesh(1.0, 4);
  Mesh coarse = test::sphere_mesh(3.0, 0, Eigen::Vector3d(0.5, 0, 0));  // 20 huge triangles
  const Mesh both = test::concatenate(big, coarse);
  const TriangleBvh bvh(both.V, both.F);
  auto even = [](int t) { return t % 2 == 0; };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-4, 4);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    double all = std::numeric_limits<double>::infinity(), filtered = all;
    int all_t = -1;
    for (int t = 0; t < both.triangle_count(); ++t) {
      const double d =
          closest_point_on_triangle(q, both.V.row(both.F(t, 0)), both.V.row(both.F(t, 1)), both.V.row(both.F(t, 2)))
              .distance;
      if (d < all) all = d, all_t = t;
      if (even(t)) filtered = std::min(filtered, d);
    }
    const ClosestPoint c = bvh.closest(q);
    EXPECT_NEAR(c.distance, all, 1e-12);
    EXPECT_NEAR(closest_point_on_triangle(q, both.V.row(both.F(c.triangle, 0)), both.V.row(both.F(c.triangle, 1)),
                                          both.V.row(both.F(c.triangle, 2)))
                    .distance,
                all, 1e-12)
        << all_t;
    EXPECT_NEAR((c.point - q).norm(), c.distance, 1e-12);
    const ClosestPoint f = bvh.closest(q, std::numeric_limits<double>::infinity(), even);
    EXPECT_NEAR(f.distance, filtered, 1e-12);
    EXPECT_TRUE(even(f.triangle));
    // A limit below the nearest distance finds nothing; one above it finds the same point.
    EXPECT_EQ(bvh.closest(q, 0.5 * all).triangle, -1);
    EXPECT_NEAR(bvh.closest(q, 1.01 * all).distance, all, 1e-12);
  }
}

// Built on several threads (subtrees appended after the left ones, their child indices shifted),
// the hierarchy is the serial one: every query answers the same, to the bit, and a few of them
// agree with testing every triangle. 327,680 triangles: nested parallel splits at four threads.
TEST(TriangleBvh, BuiltOnThreadsAnswersExactlyAsBuiltOnOne) {
  const Mesh sphere = test::sphere_mesh(1.0, 7, Eigen::Vector3d(0.1, -0.2, 0.3));
  ASSERT_GT(sphere.triangle_count(), 4 * 65536);
  const TriangleBvh serial(sphere.V, sphere.F, 1), parallel(sphere.V, sphere.F, 4), odd(sphere.V, sphere.F, 3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng)), d(u(rng), u(rng), u(rng));
    const ClosestPoint a = serial.closest(q), b = parallel.closest(q), c = odd.closest(q);
    ASSERT_GE(a.triangle, 0);
    EXPECT_EQ(a.triangle, b.triangle);
    EXPECT_EQ(a.triangle, c.triangle);
    EXPECT_EQ(a.distance, b.distance);
    EXPECT_EQ(a.distance, c.distance);
    const std::optional<RayHit> ha = serial.intersect(q, d), hb = parallel.intersect(q, d);
    ASSERT_EQ(ha.has_value(), hb.has_value());
    if (ha) {
      EXPECT_EQ(ha->triangle, hb->triangle);
      EXPECT_EQ(ha->t, hb->t);
    }
    EXPECT_EQ(serial.occluded(q, d), parallel.occluded(q, d));
    if (i % 100 == 0) {
      double all = std::numeric_limits<double>::infinity();
      for (int t = 0; t < sphere.triangle_count(); ++t)
        all = std::min(all, closest_point_on_triangle(q, sphere.V.row(sphere.F(t, 0)), sphere.V.row(sphere.F(t, 1)),
                                                      sphere.V.row(sphere.F(t, 2)))
                                .distance);
      EXPECT_NEAR(b.distance, all, 1e-12);
    }
  }
}

}  // namespace
}  // namespace fx
