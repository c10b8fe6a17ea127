// Tests of src/core/clean/weld_vertices.cpp: welding coincident vertices (polygon soup into a mesh).
#include "core/clean/weld_vertices.h"
#include "core/clean/clean_mesh.h"
#include "core/geometry/measures.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace fx {
namespace {

TEST(Weld, MeshWithoutDuplicatesMapsToItself) {
  const Mesh s = test::sphere_mesh(1, 2);
  const WeldResult w = weld_vertices(s.V);
  EXPECT_EQ(w.merged, 0);
  EXPECT_EQ(w.V, s.V);
  for (int i = 0; i < s.vertex_count(); ++i) EXPECT_EQ(w.old_to_new[i], i);
}

TEST(Weld, SoupBecomesTheOriginalMesh) {
  const Mesh cube = test::cube_mesh();
  const Mesh soup = test::to_soup(cube);
  ASSERT_EQ(soup.vertex_count(), 36);
  const CleanResult c = clean_mesh(soup);
  EXPECT_EQ(c.report.welded_vertices, 28);
  EXPECT_EQ(c.mesh.vertex_count(), 8);
  EXPECT_EQ(c.report.components, 1);
  EXPECT_NEAR(surface_area(c.mesh.V, c.mesh.F), 6.0, 1e-12);
  // Every output triangle is the input triangle it came from, corner for corner.
  for (int t = 0; t < c.mesh.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(c.mesh.V.row(c.mesh.F(t, k)), soup.V.row(soup.F(c.triangle_origin[t], k)));
}

TEST(Weld, ToleranceIsRelativeToSize) {
  Eigen::MatrixX3d V(3, 3);
  V << 0, 0, 0, 1000, 0, 0, 1000 + 1e-4, 0, 0;  // 1e-7 of the diagonal apart
  EXPECT_EQ(weld_vertices(V).merged, 1);
  EXPECT_EQ(weld_vertices(V, {.relative_tolerance = 1e-9}).merged, 0);
  const WeldResult scaled = weld_vertices(V * 1e-3);
  EXPECT_EQ(scaled.merged, 1);  // same mesh in metres: same answer
}

TEST(Weld, NonFiniteVerticesAreNeverMerged) {
  Eigen::MatrixX3d V(3, 3);
  V << std::nan(""), 0, 0, std::nan(""), 0, 0, 1, 1, 1;
  EXPECT_EQ(weld_vertices(V).merged, 0);
}

}  // namespace
}  // namespace fx
