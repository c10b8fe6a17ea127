// Tests of src/core/geometry/adjacency.cpp: vertex adjacency.
#include "core/geometry/adjacency.h"
#include "core/geometry/triangle_bvh.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <array>
#include <map>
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

TEST(MarkedPieces, ConnectedPiecesOfTheMarkedVerticesInOrder) {
  const Mesh grid = test::grid_mesh(3);  // vertex (i, j) at j * 4 + i
  const Adjacency vv = vertex_vertex_adjacency(grid.F, static_cast<int>(grid.V.rows()));
  std::vector<char> marked(grid.V.rows(), 0);
  for (int v : {0, 1, 4, 3, 7, 15}) marked[v] = 1;  // a corner's three, the next corner's two, the far corner
  const std::vector<std::vector<int>> pieces = marked_pieces(vv, marked);
  ASSERT_EQ(pieces.size(), 3u);
  EXPECT_EQ(pieces[0].front(), 0);  // from its lowest id, breadth first
  EXPECT_EQ((std::set<int>(pieces[0].begin(), pieces[0].end())), (std::set<int>{0, 1, 4}));
  EXPECT_EQ((std::set<int>(pieces[1].begin(), pieces[1].end())), (std::set<int>{3, 7}));
  EXPECT_EQ(pieces[2], std::vector<int>{15});
  EXPECT_TRUE(marked_pieces(vv, std::vector<char>(grid.V.rows(), 0)).empty());
}

}  // namespace
}  // namespace fx

namespace fx {
namespace {

// Every edge once, in ascending (lo, hi), with all its uses in ascending (face, corner), as a map
// over all half-edges gives them; on random triangles over few vertices (edges used by one, two
// and many triangles, some triangles degenerate).
TEST(ForEachEdge, VisitsEveryEdgeInOrderWithAllItsUses) {
  Eigen::MatrixX3i F(400, 3);
  std::uint32_t state = 12345;
  auto next = [&](std::uint32_t n) {
    state = state * 1664525u + 1013904223u;
    return static_cast<int>(((state >> 8) & 0xffffffu) % n);
  };
  for (Eigen::Index t = 0; t < F.rows(); ++t) F.row(t) << next(60), next(60), next(60);
  std::map<std::pair<int, int>, std::vector<std::array<int, 4>>> expected;
  for (int t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = F(t, (k + 1) % 3), b = F(t, (k + 2) % 3);
      if (a != b) expected[{std::min(a, b), std::max(a, b)}].push_back({t, k, a, b});
    }
  std::vector<std::pair<std::pair<int, int>, std::vector<std::array<int, 4>>>> seen;
  for_each_edge(F, [&](int lo, int hi, std::span<const EdgeUse> uses) {
    auto& e = seen.emplace_back(std::make_pair(lo, hi), std::vector<std::array<int, 4>>{});
    for (const EdgeUse& u : uses) e.second.push_back({u.face, u.corner, u.from, u.to});
  });
  ASSERT_EQ(seen.size(), expected.size());
  std::size_t i = 0;
  for (const auto& [edge, uses] : expected) {
    EXPECT_EQ(seen[i].first, edge) << i;
    EXPECT_EQ(seen[i].second, uses) << i;
    ++i;
  }
  int visits = 0;
  for_each_edge(Eigen::MatrixX3i(0, 3), [&](int, int, std::span<const EdgeUse>) { ++visits; });
  EXPECT_EQ(visits, 0);
}

}  // namespace
}  // namespace fx
