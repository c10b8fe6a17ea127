// Tests of src/core/deform/close_lips.cpp: a template's lips closed on a target whose lips are one
// surface.
#include "core/deform/close_lips.h"
#include "core/geometry/measures.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx {
namespace {

// Two lips in the plane z = 0, 11 columns each (x = 0..10): the upper lip's rows at y = 0.5 (its
// contact line), 1.5, 2.5, 3.5, the lower lip's mirrored, joined at the corners L = (−1, 0) and
// R = (11, 0). The mouth between them stands open by 1.
struct Lips {
  static constexpr int kColumns = 11, kRows = 4;
  Mesh mesh;
  std::vector<char> skin;
  int left = 0, right = 0;
  static int at(int lip, int row, int column) { return (lip * kRows + row) * kColumns + column; }  // lip 0 upper
  Lips() {
    const int n = 2 * kRows * kColumns;
    mesh.V.resize(n + 2, 3);
    for (int lip = 0; lip < 2; ++lip)
      for (int row = 0; row < kRows; ++row)
        for (int c = 0; c < kColumns; ++c) mesh.V.row(at(lip, row, c)) << c, (lip == 0 ? 1 : -1) * (0.5 + row), 0;
    left = n, right = n + 1;
    mesh.V.row(left) << -1, 0, 0;
    mesh.V.row(right) << kColumns, 0, 0;
    std::vector<Eigen::Vector3i> tris;
    for (int lip = 0; lip < 2; ++lip)
      for (int row = 0; row + 1 < kRows; ++row)
        for (int c = 0; c + 1 < kColumns; ++c) {
          const int a = at(lip, row, c), b = a + 1, d = at(lip, row + 1, c), e = d + 1;
          tris.emplace_back(a, b, e);
          tris.emplace_back(a, e, d);
        }
    tris.emplace_back(left, at(0, 0, 0), at(1, 0, 0));
    tris.emplace_back(right, at(1, 0, kColumns - 1), at(0, 0, kColumns - 1));
    mesh.F.resize(static_cast<Eigen::Index>(tris.size()), 3);
    for (std::size_t t = 0; t < tris.size(); ++t) mesh.F.row(static_cast<Eigen::Index>(t)) = tris[t].transpose();
    skin.assign(mesh.V.rows(), 1);
  }
  // iBUG 60–67 order: a corner, three on the upper line, the other corner, three on the lower.
  std::array<int, 8> inner_lip() const {
    return {left, at(0, 0, 2), at(0, 0, 5), at(0, 0, 8), right, at(1, 0, 8), at(1, 0, 5), at(1, 0, 2)};
  }
};

// The target: a plane z = `height` facing +z, wider than the lips, with what close_lips reads.
struct TargetPlane {
  Mesh mesh;
  SurfaceIndex index;
  Eigen::MatrixX3d normals;
  static Mesh plane(double height) {
    Mesh p = test::grid_mesh(4);
    p.V.leftCols(2) = p.V.leftCols(2) * 30.0 - Eigen::MatrixX2d::Constant(p.V.rows(), 2, 15.0);
    p.V.col(2).setConstant(height);
    return p;
  }
  explicit TargetPlane(double height = 0)
      : mesh(plane(height)), index(mesh.V, mesh.F), normals(face_normals(mesh.V, mesh.F)) {}
};

// close_lips on the lips themselves (their rest shape as they are) against `target`.
LipClosure close(const Lips& lips, const std::vector<char>& absent, const TargetPlane& target,
                 const LipClosureParams& params = {}) {
  return close_lips(lips.mesh.V, lips.mesh.F, lips.mesh.V, lips.skin, absent, lips.inner_lip(), target.index, target.normals,
                    params);
}

TEST(CloseLips, WhereTheInnerLipsAreAbsentTheContactLinesMeetBehindTheSurface) {
  const Lips lips;
  const TargetPlane target;
  std::vector<char> absent(lips.mesh.V.rows(), 0);
  absent[Lips::at(0, 1, 5)] = 1;  // an inner-lip vertex beside the upper line is absent
  const LipClosure r = close(lips, absent, target, {.rings = 2, .depth = 0.1});
  ASSERT_TRUE(r.closed);
  for (int c = 0; c < Lips::kColumns; ++c) {
    const Eigen::RowVector3d up = r.V.row(Lips::at(0, 0, c)), down = r.V.row(Lips::at(1, 0, c));
    EXPECT_LT((up - down).norm(), 1e-9) << c;  // each meets the one facing it
    EXPECT_NEAR(up.z(), -0.1, 1e-9) << c;      // at the surface, `depth` behind it
    EXPECT_NEAR(up.x(), c, 1e-9) << c;
    EXPECT_NEAR(up.y(), 0, 1e-9) << c;
    // Beyond the rings rebuilt around the lines the lips stay where they were.
    EXPECT_LT((r.V.row(Lips::at(0, 3, c)) - lips.mesh.V.row(Lips::at(0, 3, c))).norm(), 1e-12);
  }
  // The lines, the corners and the two rows beside each line moved; the outer rows did not.
  EXPECT_EQ(r.moved.size(), static_cast<std::size_t>(2 * 3 * Lips::kColumns + 2));
  // The rows between are rebuilt in the rest's shape: the upper lip's second row keeps its
  // spacing to the third.
  EXPECT_GT(r.V(Lips::at(0, 1, 5), 1), r.V(Lips::at(0, 0, 5), 1));
  EXPECT_LT(r.V(Lips::at(0, 1, 5), 1), r.V(Lips::at(0, 2, 5), 1));
}

TEST(CloseLips, LipsWhoseInnerPartsThePresentTargetHasStayApart) {
  const Lips lips;
  const TargetPlane target;
  std::vector<char> absent(lips.mesh.V.rows(), 0);
  const LipClosure r = close(lips, absent, target, {});
  EXPECT_FALSE(r.closed);
  EXPECT_TRUE(r.moved.empty());
  EXPECT_EQ(r.V, lips.mesh.V);
  // An absent vertex farther than `absent_reach` rings from the lines does not close them.
  absent[Lips::at(0, 3, 5)] = 1;  // 3 rings from the upper line
  EXPECT_FALSE(close(lips, absent, target, {.absent_reach = 2}).closed);
  // A mouth standing open: the target's surface lies 2 behind the lips' midpoints, beyond the
  // seam's reach of 1; within a reach of 3 they close.
  const TargetPlane far(-2.0);
  std::vector<char> beside(lips.mesh.V.rows(), 0);
  beside[Lips::at(0, 1, 5)] = 1;
  EXPECT_FALSE(close(lips, beside, far, {.max_seam_distance = 1.0}).closed);
  EXPECT_TRUE(close(lips, beside, far, {.max_seam_distance = 3.0}).closed);
  // Points that no edge path joins: nothing to close.
  std::array<int, 8> broken = lips.inner_lip();
  Mesh apart = lips.mesh;
  apart.F.conservativeResize(apart.F.rows() - 2, 3);  // the corner triangles gone: the lips do not meet
  absent[Lips::at(0, 1, 5)] = 1;
  EXPECT_FALSE(close_lips(apart.V, apart.F, apart.V, lips.skin, absent, broken, target.index, target.normals, {}).closed);
}

}  // namespace
}  // namespace fx
