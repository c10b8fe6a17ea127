// Tests of src/core/deform/tuck_behind_target.cpp: triangles lying on a target inside-out go behind it.
#include "core/deform/tuck_behind_target.h"
#include "core/geometry/measures.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx {
namespace {

// A strip folded back under itself along x = 1 (like a lip's outer and inner surface): the upper
// layer faces +z, the lower one (`depth` below) faces -z. Columns 0..n upper, n+1..2n lower.
Mesh folded_strip(int n, int rows, double depth) {
  Mesh m;
  const int cols = 2 * n + 1;
  m.V.resize(static_cast<Eigen::Index>(cols) * (rows + 1), 3);
  for (int i = 0; i < cols; ++i)
    for (int j = 0; j <= rows; ++j) {
      const bool upper = i <= n;
      const double x = upper ? static_cast<double>(i) / n : 2.0 - static_cast<double>(i) / n;
      m.V.row(i * (rows + 1) + j) << x, static_cast<double>(j) / rows, upper ? 0.0 : -depth;
    }
  m.F.resize(2 * (cols - 1) * rows, 3);
  int t = 0;
  for (int i = 0; i + 1 < cols; ++i)
    for (int j = 0; j < rows; ++j) {
      const int a = i * (rows + 1) + j, b = (i + 1) * (rows + 1) + j;
      m.F.row(t++) << a, b, b + 1;
      m.F.row(t++) << a, b + 1, a + 1;
    }
  return m;
}

// The target: a plane z = 0 facing +z, wider than the strip.
Mesh target_plane() {
  Mesh p = test::grid_mesh(12);
  p.V.leftCols(2) = p.V.leftCols(2) * 3.0 - Eigen::MatrixX2d::Ones(p.V.rows(), 2);
  p.F = p.F.eval();
  return p;
}

TEST(InsideOutOnTarget, OnlyTrianglesOnTheSurfaceFacingAgainstItCount) {
  const Mesh plane = target_plane();
  const SurfaceIndex index(plane.V, plane.F);
  const Eigen::MatrixX3d normals = face_normals(plane.V, plane.F);
  Mesh copy = test::grid_mesh(4);
  const std::vector<char> all(copy.F.rows(), 1);
  EXPECT_TRUE(inside_out_on_target(copy.V, copy.F, all, index, normals, 0.01).empty());
  Eigen::MatrixX3i turned = copy.F;
  turned.col(1).swap(turned.col(2));
  EXPECT_EQ(inside_out_on_target(copy.V, turned, all, index, normals, 0.01).size(), static_cast<std::size_t>(copy.F.rows()));
  Eigen::MatrixX3d lifted = copy.V;
  lifted.col(2).setConstant(0.05);  // off the surface: not lying on it
  EXPECT_TRUE(inside_out_on_target(lifted, turned, all, index, normals, 0.01).empty());
  std::vector<char> none(copy.F.rows(), 0);
  EXPECT_TRUE(inside_out_on_target(copy.V, turned, none, index, normals, 0.01).empty());
}

TEST(TuckBehindTarget, APressedInnerLayerGoesBackBehindTheSurfaceAndTheOuterStays) {
  const int n = 6, rows = 4;
  const Mesh rest = folded_strip(n, rows, 0.2);
  Mesh pressed = rest;
  pressed.V.col(2).setZero();  // both layers flattened onto the target
  const Mesh plane = target_plane();
  const SurfaceIndex index(plane.V, plane.F);
  const Eigen::MatrixX3d normals = face_normals(plane.V, plane.F);
  const std::vector<char> checked(rest.F.rows(), 1), movable(rest.V.rows(), 1);
  const TuckParams params{.on_surface = 0.01, .other_layer = 0.01, .margin = 0.02, .rounds = 4};
  const TuckResult r = tuck_behind_target(pressed.V, pressed.F, rest.V, checked, movable, index, normals, params);
  EXPECT_GT(r.inside_out_before, 2 * (n - 1) * rows);  // the lower layer and the turn
  EXPECT_EQ(r.inside_out_after, 0);
  EXPECT_EQ(r.moved, static_cast<int>(r.freed.size()));
  for (int i = n + 1; i <= 2 * n; ++i)
    for (int j = 0; j <= rows; ++j) EXPECT_LT(r.V(i * (rows + 1) + j, 2), -0.01) << "lower layer column " << i;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= rows; ++j) EXPECT_EQ(r.V.row(i * (rows + 1) + j), pressed.V.row(i * (rows + 1) + j));
  // Identity: nothing inside-out, nothing moves.
  const TuckResult none = tuck_behind_target(rest.V, rest.F, rest.V, checked, movable, index, normals, params);
  EXPECT_EQ(none.inside_out_before, 0);
  EXPECT_EQ(none.moved, 0);
  EXPECT_EQ(none.V, rest.V);
}

}  // namespace
}  // namespace fx
