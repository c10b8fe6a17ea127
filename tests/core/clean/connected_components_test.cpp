// Tests of src/core/clean/connected_components.cpp: connected components over vertices or manifold edges.
#include "core/clean/connected_components.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace fx {
namespace {

TEST(Components, VertexAndManifoldEdgeConnectivity) {
  // Two triangles sharing only a vertex (bow-tie): one component by vertex, two by edge.
  Eigen::MatrixX3i F(2, 3);
  F << 0, 1, 2, 0, 3, 4;
  EXPECT_EQ(connected_components(F, 5).count, 1);
  EXPECT_EQ(connected_components(F, 5, Connectivity::ManifoldEdge).count, 2);
  // A fin: a third triangle on an interior edge splits the edge-connected pieces.
  Eigen::MatrixX3i G(3, 3);
  G << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  EXPECT_EQ(connected_components(G, 5, Connectivity::ManifoldEdge).count, 3);
  const Components s = connected_components(test::concatenate(test::cube_mesh(), test::cube_mesh()).F, 17);
  EXPECT_EQ(s.count, 2);
  EXPECT_EQ(s.vertex_component[16], -1);  // unused vertex
  EXPECT_EQ(s.vertex_component[9], 1);
}

}  // namespace
}  // namespace fx
