// Tests of src/core/mesh.cpp: the mesh type.
#include "core/mesh.h"
#include "core/errors.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx {
namespace {

TEST(Mesh, GridQuadsTriangulateTwoPerQuad) {
  const Mesh m = test::grid_mesh(4);
  EXPECT_EQ(m.polygons.count(), 16);
  EXPECT_EQ(m.triangle_count(), 32);
  EXPECT_EQ(m.face_count(), 16);
  EXPECT_NO_THROW(validate(m, "grid"));
  EXPECT_EQ(m.triangle_polygon[3], 1);  // quad 1's second fan triangle
  EXPECT_EQ(m.F.row(3), Eigen::RowVector3i(m.polygons.vertices[4], m.polygons.vertices[6], m.polygons.vertices[7]));
}

TEST(Mesh, KeepAllTrianglesIsIdentity) {
  const Mesh m = test::grid_mesh(3);
  const Mesh k = keep_triangles(m, std::vector<bool>(m.triangle_count(), true));
  EXPECT_EQ(k.polygons, m.polygons);
  EXPECT_EQ(k.F, m.F);
}

TEST(Mesh, KeepTrianglesSplitsOnlyBrokenPolygons) {
  Mesh m = test::grid_mesh(2);  // 4 quads, 8 triangles
  m.groups = {FaceGroup{"", "a", ""}, FaceGroup{"", "b", ""}};
  m.face_group = {0, 1, 0, 1};
  std::vector<bool> keep(8, true);
  keep[3] = false;  // second triangle of quad 1
  const Mesh k = keep_triangles(m, keep);
  ASSERT_EQ(k.polygons.count(), 4);  // 3 quads + 1 triangle
  EXPECT_EQ(k.polygons.size(1), 3);
  EXPECT_EQ(k.triangle_count(), 7);
  EXPECT_EQ(k.face_group, (std::vector<int>{0, 1, 0, 1}));
  EXPECT_EQ(k.F.row(2), m.F.row(2));
  EXPECT_NO_THROW(validate(k, "kept"));
}

TEST(Mesh, RemoveUnreferencedVerticesKeepsOrder) {
  Mesh m = test::cube_mesh();
  std::vector<bool> keep(12, false);
  keep[2] = keep[3] = true;  // top face: vertices 4..7
  Mesh k = keep_triangles(m, keep);
  const auto map = remove_unreferenced_vertices(k);
  EXPECT_EQ(k.vertex_count(), 4);
  EXPECT_EQ(map, (std::vector<int>{-1, -1, -1, -1, 0, 1, 2, 3}));
  EXPECT_EQ(k.V.row(0), m.V.row(4));
  EXPECT_EQ(k.F.row(0), Eigen::RowVector3i(0, 1, 2));
}

TEST(Mesh, ValidateCatchesBadIndices) {
  Mesh m = test::cube_mesh();
  m.F(3, 1) = 8;
  EXPECT_THROW(validate(m, "bad"), InvalidInputError);
}

}  // namespace
}  // namespace fx
