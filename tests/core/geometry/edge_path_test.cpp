// Tests of src/core/geometry/edge_path.cpp: shortest paths along a mesh's edges.
#include "core/geometry/edge_path.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx {
namespace {

TEST(ShortestEdgePath, RunsAlongTheGridFromEndToEnd) {
  const Mesh grid = test::grid_mesh(4);  // vertex (i, j) at row j * 5 + i
  const Adjacency vv = vertex_vertex_adjacency(grid.F, static_cast<int>(grid.V.rows()));
  // Along the bottom row: the five vertices in order.
  EXPECT_EQ(shortest_edge_path(grid.V, vv, 0, 4), (std::vector<int>{0, 1, 2, 3, 4}));
  // Corner to corner: from 0 to 24, as long as the diagonals allow (each step at most one
  // diagonal of a square), never longer than the walk round the border.
  const std::vector<int> across = shortest_edge_path(grid.V, vv, 0, 24);
  ASSERT_GE(across.size(), 5u);
  EXPECT_EQ(across.front(), 0);
  EXPECT_EQ(across.back(), 24);
  double length = 0;
  for (std::size_t k = 0; k + 1 < across.size(); ++k) {
    EXPECT_NE(std::find(vv[across[k]].begin(), vv[across[k]].end(), across[k + 1]), vv[across[k]].end());
    length += (grid.V.row(across[k + 1]) - grid.V.row(across[k])).norm();
  }
  EXPECT_LT(length, 2.0);  // the border walk is 2
  EXPECT_EQ(shortest_edge_path(grid.V, vv, 7, 7), (std::vector<int>{7}));
}

TEST(ShortestEdgePath, EmptyBetweenPiecesThatDoNotTouch) {
  const Mesh two = test::concatenate(test::grid_mesh(2), test::cube_mesh());
  const Adjacency vv = vertex_vertex_adjacency(two.F, static_cast<int>(two.V.rows()));
  EXPECT_TRUE(shortest_edge_path(two.V, vv, 0, 9).empty());  // 0..8 the grid, 9.. the cube
}

TEST(EdgePathThrough, JoinsTheLegsThroughEachPointOnce) {
  const Mesh grid = test::grid_mesh(4);  // vertex (i, j) at row j * 5 + i
  const Adjacency vv = vertex_vertex_adjacency(grid.F, static_cast<int>(grid.V.rows()));
  // Along the bottom row to its end, then up the right column: each joint once.
  EXPECT_EQ(edge_path_through(grid.V, vv, {0, 2, 4, 14}), (std::vector<int>{0, 1, 2, 3, 4, 9, 14}));
  // Round and back to the start: the first point ends the path again.
  const std::vector<int> loop = edge_path_through(grid.V, vv, {0, 4, 24, 20, 0});
  EXPECT_EQ(loop.front(), 0);
  EXPECT_EQ(loop.back(), 0);
  const Mesh two = test::concatenate(test::grid_mesh(2), test::cube_mesh());
  const Adjacency vv2 = vertex_vertex_adjacency(two.F, static_cast<int>(two.V.rows()));
  EXPECT_TRUE(edge_path_through(two.V, vv2, {0, 8, 9}).empty());  // one leg cannot be walked
}

}  // namespace
}  // namespace fx
