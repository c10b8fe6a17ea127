// Tests of src/core/geometry/exposure.cpp: what a camera outside could see of a surface.
#include "core/geometry/exposure.h"
#include "core/mesh.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx {
namespace {

TEST(Exposure, OutsideOfASphereIsSeenItsInsideIsNot) {
  const Mesh s = test::sphere_mesh(1.0, 2);
  for (double e : vertex_exposure(s.V, s.F, {}, {.directions = 48})) EXPECT_DOUBLE_EQ(e, 1.0);
  // Wound inward, every ray from the surface runs into the sphere and hits it again.
  Eigen::MatrixX3i inward = s.F;
  inward.col(1).swap(inward.col(2));
  for (double e : vertex_exposure(s.V, inward, {}, {.directions = 48})) EXPECT_DOUBLE_EQ(e, 0.0);
}

// A floor under a wide roof (a slot, like the skin between two lips): the floor's middle sees
// little sky, its uncovered rim all of it.
TEST(Exposure, FloorUnderARoofIsHiddenAndOnlyTheAskedVerticesAreMeasured) {
  Mesh floor = test::grid_mesh(10);  // [0,1]^2, facing +z
  Mesh roof = test::grid_mesh(4);
  roof.V.leftCols(2) = roof.V.leftCols(2) * 0.6 + Eigen::MatrixX2d::Constant(roof.V.rows(), 2, 0.2);
  roof.V.col(2).setConstant(0.02);
  Mesh both = test::concatenate(floor, roof);
  const int middle = 5 * 11 + 5, corner = 0, roof_vertex = static_cast<int>(floor.V.rows());
  std::vector<char> which(both.V.rows(), 0);
  which[middle] = which[corner] = which[roof_vertex] = 1;
  const std::vector<double> e = vertex_exposure(both.V, both.F, which);
  EXPECT_LT(e[middle], 0.1);
  EXPECT_GT(e[corner], 0.5);
  EXPECT_DOUBLE_EQ(e[roof_vertex], 1.0);  // the roof's top looks at the sky
  EXPECT_DOUBLE_EQ(e[1], -1.0);           // not asked for
}

// Stopping once a point is known to be exposed above a threshold tells the same points below it.
TEST(Exposure, DecidedAtAThresholdClassifiesExactly) {
  Mesh floor = test::grid_mesh(12);
  Mesh roof = test::grid_mesh(4);
  roof.V.leftCols(2) = roof.V.leftCols(2) * 0.6 + Eigen::MatrixX2d::Constant(roof.V.rows(), 2, 0.2);
  roof.V.col(2).setConstant(0.03);
  const Mesh both = test::concatenate(floor, roof);
  const std::vector<double> full = vertex_exposure(both.V, both.F);
  int below = 0;
  for (double threshold : {0.1, 0.3, 0.6}) {
    const std::vector<double> quick = vertex_exposure(both.V, both.F, {}, {.decided_at = threshold});
    for (std::size_t v = 0; v < full.size(); ++v) {
      EXPECT_EQ(quick[v] < threshold, full[v] < threshold) << v;
      if (full[v] < threshold) {
        EXPECT_DOUBLE_EQ(quick[v], full[v]);  // not stopped: exact
      }
      below += full[v] < threshold;
    }
  }
  EXPECT_GT(below, 0);  // the threshold splits the vertices
}

}  // namespace
}  // namespace fx
