// Tests of src/core/deform/project_to_surface.cpp: projection onto a target surface.
#include "core/deform/project_to_surface.h"
#include "core/deform/similarity.h"
#include "core/geometry/closest_point.h"
#include "core/geometry/measures.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

namespace fx {
namespace {

TEST(Projection, PointsOnTheSurfaceStayPut) {
  const Mesh s = test::sphere_mesh(1.0, 3);
  const SurfaceIndex index(s.V, s.F);
  const Eigen::MatrixX3d FN = face_normals(s.V, s.F);
  Eigen::MatrixX3d P(s.triangle_count(), 3), N(s.triangle_count(), 3);
  for (int t = 0; t < s.triangle_count(); ++t) {
    P.row(t) = 0.2 * s.V.row(s.F(t, 0)) + 0.3 * s.V.row(s.F(t, 1)) + 0.5 * s.V.row(s.F(t, 2));
    N.row(t) = FN.row(t);
  }
  const ProjectionResult r =
      project_to_surface(P, N, std::vector<char>(P.rows(), 1), index, FN, border_triangles(s.F), {.max_distance = 0.1});
  EXPECT_EQ(r.snapped_count, P.rows());
  EXPECT_LT((r.V - P).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Projection, NormalCompatibilityPicksTheMatchingSide) {
  // Two plates 0.2 apart, facing each other like lips: a point just above the lower plate whose
  // normal points down (an upper-lip vertex) must go to the upper plate, not the nearer one.
  Mesh lower = test::grid_mesh(4), upper = test::grid_mesh(4);
  upper.V.col(2).setConstant(0.2);
  upper.F.col(1).swap(upper.F.col(2));  // facing down
  upper.polygons = {};
  lower.polygons = {};
  const Mesh both = test::concatenate(lower, upper);
  const SurfaceIndex index(both.V, both.F);
  const Eigen::MatrixX3d FN = face_normals(both.V, both.F);
  Eigen::MatrixX3d P(1, 3), N(1, 3);
  P << 0.5, 0.5, 0.05;
  N << 0, 0, -1;
  const auto border = border_triangles(both.F);
  const ProjectionResult r = project_to_surface(P, N, {1}, index, FN, border, {.max_distance = 0.5, .reject_border = false});
  ASSERT_EQ(r.snapped_count, 1);
  EXPECT_NEAR(r.V(0, 2), 0.2, 1e-12);
  // Out of reach: not snapped.
  const ProjectionResult far =
      project_to_surface(P, N, {1}, index, FN, border, {.max_distance = 0.1, .reject_border = false});
  EXPECT_EQ(far.snapped_count, 0);
}

TEST(Projection, NoSnapBesideABorderButNearestVertexModeSnapsToVertices) {
  const Mesh g = test::grid_mesh(4);
  const SurfaceIndex index(g.V, g.F);
  const Eigen::MatrixX3d FN = face_normals(g.V, g.F);
  Eigen::MatrixX3d P(2, 3), N(2, 3);
  P << 1.3, 0.5, 0.0,  // beside the border: a cropped target has nothing there
      0.41, 0.43, 0.1;
  N << 0, 0, 1, 0, 0, 1;
  const auto border = border_triangles(g.F);
  const ProjectionResult r = project_to_surface(P, N, {1, 1}, index, FN, border, {.max_distance = 1.0});
  EXPECT_FALSE(r.snapped[0]);
  EXPECT_TRUE(r.snapped[1]);
  EXPECT_NEAR(r.V(1, 2), 0.0, 1e-12);
  const ProjectionResult v =
      project_to_surface(P, N, {0, 1}, index, FN, border, {.mode = ProjectionMode::NearestVertex, .max_distance = 1.0});
  EXPECT_EQ(v.V.row(1), Eigen::RowVector3d(0.5, 0.5, 0.0));
}

}  // namespace
}  // namespace fx
