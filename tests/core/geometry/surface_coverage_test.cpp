// Tests of core/geometry/surface_coverage.cpp: which points a surface covers.
#include "core/geometry/surface_coverage.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx {
namespace {

TEST(SurfaceCoverage, PointsOverTheSurfaceAreCoveredPointsBeyondItsBorderOrOverAHoleAreNot) {
  const Mesh grid = test::grid_mesh(8);  // the unit square in z = 0
  // A hole: the two triangles of one inner cell taken out.
  std::vector<Eigen::Vector3i> kept;
  const Eigen::Vector2d hole(0.5 + 1.0 / 16, 0.5 + 1.0 / 16);  // the centre of cell (4, 4)
  for (Eigen::Index t = 0; t < grid.F.rows(); ++t) {
    const Eigen::Vector3d c = (grid.V.row(grid.F(t, 0)) + grid.V.row(grid.F(t, 1)) + grid.V.row(grid.F(t, 2))) / 3;
    if ((c.head<2>() - hole).cwiseAbs().maxCoeff() > 1.0 / 16) kept.push_back(grid.F.row(t));
  }
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i) F.row(static_cast<Eigen::Index>(i)) = kept[i];
  ASSERT_EQ(F.rows(), grid.F.rows() - 2);
  const SurfaceIndex index(grid.V, F);
  Eigen::MatrixX3d P(5, 3);
  P << 0.3, 0.3, 0.2,            // over the surface, in front
      0.3, 0.7, -5,              // far behind it, still over it
      1.4, 0.5, 0,               // beyond its right border
      -0.2, -0.2, 0.1,           // beyond a corner
      hole.x(), hole.y(), 0.05;  // over the hole
  const SurfaceCoverage c = surface_coverage(index, border_edges(F), P);
  EXPECT_EQ(c.covered, (std::vector<char>{1, 1, 0, 0, 0}));
  EXPECT_NEAR(c.closest[0].distance, 0.2, 1e-12);
  EXPECT_NEAR(c.closest[1].distance, 5, 1e-12);
  EXPECT_NEAR(c.closest[2].distance, 0.4, 1e-12);
  // The same points on the whole grid: only the hole's point changes.
  const SurfaceIndex whole(grid.V, grid.F);
  EXPECT_EQ(surface_coverage(whole, border_edges(grid.F), P).covered, (std::vector<char>{1, 1, 0, 0, 1}));
  // With a reach: the hole (its rim 0.08 from the point) is bridged, the far points are not.
  EXPECT_EQ(surface_coverage(index, border_edges(F), P, 0.1).covered, (std::vector<char>{1, 1, 0, 0, 1}));
  EXPECT_EQ(surface_coverage(index, border_edges(F), P, 0.05).covered, (std::vector<char>{1, 1, 0, 0, 0}));
}

}  // namespace
}  // namespace fx
