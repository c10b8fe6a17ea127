// Tests of src/core/geometry/measures.cpp: areas, normals and edge lengths.
#include "core/geometry/measures.h"
#include "core/geometry/bounding_box.h"
#include "core/geometry/triangle_bvh.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <numbers>
#include <random>
#include <set>

namespace fx {
namespace {

TEST(Measures, CubeAreasAndNormals) {
  const Mesh c = test::cube_mesh();
  const Eigen::VectorXd A = face_areas(c.V, c.F);
  for (int f = 0; f < 12; ++f) EXPECT_DOUBLE_EQ(A(f), 0.5);
  EXPECT_DOUBLE_EQ(surface_area(c.V, c.F), 6.0);
  const Eigen::MatrixX3d N = face_normals(c.V, c.F);
  EXPECT_TRUE(N.row(0).isApprox(Eigen::RowVector3d(0, 0, -1)));
  EXPECT_TRUE(N.row(2).isApprox(Eigen::RowVector3d(0, 0, 1)));
  // Every face normal points away from the cube centre.
  for (int f = 0; f < 12; ++f) {
    const Eigen::RowVector3d centroid = (c.V.row(c.F(f, 0)) + c.V.row(c.F(f, 1)) + c.V.row(c.F(f, 2))) / 3;
    EXPECT_GT(N.row(f).dot(centroid - Eigen::RowVector3d(0.5, 0.5, 0.5)), 0) << f;
  }
  const Eigen::MatrixX3d VN = vertex_normals(c.V, c.F);
  for (int v = 0; v < 8; ++v) {
    EXPECT_NEAR(VN.row(v).norm(), 1.0, 1e-12);
    EXPECT_GT(VN.row(v).dot(c.V.row(v) - Eigen::RowVector3d(0.5, 0.5, 0.5)), 0);
  }
}

TEST(Measures, SphereAreaApproachesAnalytic) {
  const Mesh s = test::sphere_mesh(2.0, 4);
  EXPECT_NEAR(surface_area(s.V, s.F), 4 * std::numbers::pi * 4.0, 0.01 * 16 * std::numbers::pi);
  const Eigen::MatrixX3d VN = vertex_normals(s.V, s.F);
  for (int v = 0; v < s.vertex_count(); ++v) EXPECT_GT(VN.row(v).dot(s.V.row(v).normalized()), 0.999);
}

TEST(Measures, EdgeLengths) {
  const Mesh c = test::cube_mesh();
  const Eigen::MatrixX3d L = edge_lengths(c.V, c.F);
  EXPECT_DOUBLE_EQ(L(0, 0), std::sqrt(2.0));  // 0 -> 2 is a diagonal
  EXPECT_DOUBLE_EQ(L(0, 1), 1.0);
}

}  // namespace
}  // namespace fx
