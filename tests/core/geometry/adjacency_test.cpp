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

// The linear-time edge sort orders as a global sort by (key, face) does, on entries with many
// repeated lower vertices, repeated keys and faces out of order.
TEST(SortEdgeEntries, OrdersAsAGlobalSortByKeyThenFace) {
  struct Entry {
    std::uint64_t key;
    int face;
  };
  std::vector<Entry> entries;
  std::uint32_t state = 12345;
  auto next = [&](std::uint32_t n) {
    state = state * 1664525u + 1013904223u;
    return ((state >> 8) & 0xffffffu) % n;
  };
  for (int i = 0; i < 5000; ++i) {
    const std::uint32_t a = next(300), b = a + 1 + next(40);
    entries.push_back({(std::uint64_t(a) << 32) | b, static_cast<int>(next(1000))});
  }
  std::vector<Entry> expected = entries;
  std::sort(expected.begin(), expected.end(),
            [](const Entry& x, const Entry& y) { return x.key != y.key ? x.key < y.key : x.face < y.face; });
  sort_edge_entries(
      entries, [](const Entry& e) { return e.key; }, [](const Entry& e) { return e.face; });
  ASSERT_EQ(entries.size(), expected.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    EXPECT_EQ(entries[i].key, expected[i].key) << i;
    EXPECT_EQ(entries[i].face, expected[i].face) << i;
  }
  std::vector<Entry> none;
  sort_edge_entries(
      none, [](const Entry& e) { return e.key; }, [](const Entry& e) { return e.face; });
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace fx
