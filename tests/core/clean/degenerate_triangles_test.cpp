// Tests of src/core/clean/degenerate_triangles.cpp: dropping degenerate triangles.
#include "core/clean/degenerate_triangles.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace fx {
namespace {

TEST(Degenerate, ClassifiesEachKind) {
  Eigen::MatrixX3d V(6, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0, std::nan(""), 0, 0, 3, 0, 0;
  Eigen::MatrixX3i F(6, 3);
  F << 0, 1, 2,  // good
      0, 0, 2,   // repeated vertex
      0, 1, 3,   // collinear
      0, 4, 2,   // NaN corner
      2, 1, 0,   // duplicate of the first (flipped)
      1, 2, 5;   // good
  const DegenerateResult d = degenerate_triangles(V, F);
  EXPECT_EQ(d.keep, (std::vector<bool>{true, false, false, false, false, true}));
  EXPECT_EQ(d.repeated_vertex, 1);
  EXPECT_EQ(d.zero_area, 1);
  EXPECT_EQ(d.non_finite, 1);
  EXPECT_EQ(d.duplicate, 1);
}

TEST(Degenerate, TinyButRealTriangleIsKept) {
  Eigen::MatrixX3d V(4, 3);
  V << 0, 0, 0, 1e-5, 0, 0, 0, 1e-5, 0, 10, 10, 10;  // area 5e-11 on a 17-unit box
  Eigen::MatrixX3i F(1, 3);
  F << 0, 1, 2;
  EXPECT_TRUE(degenerate_triangles(V, F).keep[0]);
}

}  // namespace
}  // namespace fx
