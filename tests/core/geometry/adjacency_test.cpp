// Tests of src/core/geometry/adjacency.cpp: vertex adjacency.
#include "core/geometry/adjacency.h"
#include "core/geometry/triangle_bvh.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <numbers>
#include <random>
#include <set>

namespace fx {
namespace {

TEST(Adjacency, CubeVertexFacesAndNeighbours) {
  const Mesh c = test::cube_mesh();
  const Adjacency vf = vertex_face_adjacency(c.F, 8);
  int total = 0;
  for (int v = 0; v < 8; ++v) {
    for (int f : vf[v]) EXPECT_TRUE((c.F.row(f).array() == v).any());
    total += static_cast<int>(vf[v].size());
  }
  EXPECT_EQ(total, 36);
  const Adjacency vv = vertex_vertex_adjacency(c.F, 8);
  int edges = 0;
  for (int v = 0; v < 8; ++v) edges += static_cast<int>(vv[v].size());
  EXPECT_EQ(edges, 2 * 18);  // 12 cube edges + 6 face diagonals
  EXPECT_EQ(std::vector<int>(vv[0].begin(), vv[0].end()), (std::vector<int>{1, 2, 3, 4, 5}));
}

}  // namespace
}  // namespace fx
