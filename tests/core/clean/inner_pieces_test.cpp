// Tests of src/core/clean/inner_pieces.cpp: telling inner pieces from the skin.
#include "core/clean/inner_pieces.h"
#include "core/clean/clean_mesh.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace fx {
namespace {

TEST(InnerPieces, SphereInsideSphereIsRemovedAsInside) {
  const Mesh head = test::sphere_mesh(10.0, 3);
  const Mesh eye = test::sphere_mesh(4.0, 3, Eigen::Vector3d(2, 1, 0));  // 16 % of the area
  const CleanResult c = clean_mesh(test::concatenate(head, eye));
  ASSERT_EQ(c.report.pieces.size(), 2u);
  EXPECT_EQ(c.report.pieces[1].fate, PieceFate::Inside);
  EXPECT_LT(c.report.pieces[1].openness, 0.01);
  EXPECT_EQ(c.mesh.vertex_count(), head.vertex_count());
  EXPECT_EQ(c.report.removed_piece_triangles, eye.triangle_count());
  for (int v = 0; v < c.mesh.vertex_count(); ++v) EXPECT_EQ(c.vertex_origin[v], v);
}

TEST(InnerPieces, TinyOutsidePieceIsSmallAndLargeOutsidePieceIsSkin) {
  const Mesh head = test::sphere_mesh(10.0, 3);
  const Mesh crumb = test::sphere_mesh(0.5, 1, Eigen::Vector3d(30, 0, 0));
  const Mesh ear = test::sphere_mesh(5.0, 3, Eigen::Vector3d(0, 0, 20));
  const CleanResult c = clean_mesh(test::concatenate(test::concatenate(head, crumb), ear));
  ASSERT_EQ(c.report.pieces.size(), 3u);
  EXPECT_EQ(c.report.pieces[1].fate, PieceFate::Skin);  // the ear, 25 % and in the open
  EXPECT_GT(c.report.pieces[1].openness, 0.35);
  EXPECT_EQ(c.report.pieces[2].fate, PieceFate::Small);
  EXPECT_EQ(c.mesh.triangle_count(), head.triangle_count() + ear.triangle_count());
}

TEST(InnerPieces, CapCutFromASphereStaysSkin) {
  // A sphere split into two unwelded components along z = 0.5: the cap is outer surface.
  const Mesh s = test::sphere_mesh(1.0, 3);
  Mesh split = s;
  Eigen::MatrixX3d V = s.V;
  std::vector<Eigen::RowVector3d> extra;
  Eigen::MatrixX3i F = s.F;
  const int n = s.vertex_count();
  Eigen::MatrixX3d V2(2 * n, 3);
  V2 << V, V;
  for (int f = 0; f < F.rows(); ++f) {
    const double z = (V(F(f, 0), 2) + V(F(f, 1), 2) + V(F(f, 2), 2)) / 3;
    if (z > 0.5) F.row(f) += Eigen::RowVector3i::Constant(n);
  }
  const CleanResult c = clean_mesh(make_mesh(V2, F), {.weld = false});
  ASSERT_EQ(c.report.components, 2);
  EXPECT_EQ(c.report.removed_piece_count, 0);
  EXPECT_EQ(c.mesh.triangle_count(), s.triangle_count());
}

}  // namespace
}  // namespace fx
