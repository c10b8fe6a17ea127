// Tests of src/core/geometry/boundary_loops.cpp: boundary loops and non-manifold edges.
#include "core/geometry/boundary_loops.h"
#include "core/geometry/adjacency.h"
#include "core/geometry/triangle_bvh.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <Eigen/Geometry>

#include <numbers>
#include <random>
#include <set>

namespace fx {
namespace {

TEST(BoundaryLoops, ClosedMeshHasNone) {
  const Mesh s = test::sphere_mesh(1, 2);
  EXPECT_TRUE(boundary_loops(s.F).empty());
  const EdgeTopology t = edge_topology(s.F);
  EXPECT_EQ(t.boundary_edges, 0);
  EXPECT_EQ(t.non_manifold_edges, 0);
  EXPECT_EQ(t.interior_edges, s.triangle_count() * 3 / 2);
}

TEST(BoundaryLoops, GridHasOneLoopAroundIt) {
  const Mesh g = test::grid_mesh(5);
  const auto loops = boundary_loops(g.F);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 20u);
  for (int v : loops[0]) {
    const double x = g.V(v, 0), y = g.V(v, 1);
    EXPECT_TRUE(x == 0 || x == 1 || y == 0 || y == 1);
  }
  EXPECT_EQ(edge_topology(g.F).boundary_edges, 20);
}

TEST(BoundaryLoops, CountsNonManifoldEdges) {
  Eigen::MatrixX3d V(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
  Eigen::MatrixX3i F(3, 3);
  F << 0, 1, 2, 1, 0, 3, 0, 1, 4;  // edge 0-1 used three times
  EXPECT_EQ(edge_topology(F).non_manifold_edges, 1);
}

TEST(BorderEdges, AClosedMeshHasNoneAGridHasItsRim) {
  const Mesh cube = test::cube_mesh();
  for (unsigned char b : border_edges(cube.F)) EXPECT_EQ(b, 0);
  const Mesh grid = test::grid_mesh(4);  // 4 × 4 cells, two triangles each
  int border = 0;
  for (unsigned char b : border_edges(grid.F)) border += (b & 1) + (b >> 1 & 1) + (b >> 2 & 1);
  EXPECT_EQ(border, 4 * 4);  // the rim: four sides of four cells
  const std::vector<char> rim = border_vertices(grid.F, static_cast<int>(grid.V.rows()));
  EXPECT_EQ(std::count(rim.begin(), rim.end(), 1), 4 * 4);  // the 16 vertices around a 5 × 5 grid
  EXPECT_EQ(rim[6], 0);                                     // (1, 1) is inside
  // A degenerate triangle: its collapsed edge is skipped, its other two are one edge used twice.
  Eigen::MatrixX3i F(3, 3);
  F << 0, 1, 2, 0, 2, 1, 3, 3, 4;
  EXPECT_EQ(border_edges(F), (std::vector<unsigned char>{0, 0, 0}));
  EXPECT_EQ(border_vertices(F, 5), (std::vector<char>{0, 0, 0, 0, 0}));
}

}  // namespace
}  // namespace fx
