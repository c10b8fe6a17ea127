// Tests of src/core/clean/clean_mesh.cpp: the whole cleaning stage, on made-up and real meshes.
#include "core/clean/clean_mesh.h"
#include "core/clean/connected_components.h"
#include "core/clean/degenerate_triangles.h"
#include "core/clean/inner_pieces.h"
#include "core/errors.h"
#include "core/io/mesh_io.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace fx {
namespace {

TEST(Clean, NothingLeftIsAnError) {
  Eigen::MatrixX3d V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  Eigen::MatrixX3i F(1, 3);
  F << 0, 1, 2;
  EXPECT_THROW(clean_mesh(make_mesh(V, F), {}, "line.obj"), InvalidInputError);
}

TEST(Clean, KeepsQuadsAndUvsWhereWhole) {
  const Mesh g = test::grid_mesh(4);
  const CleanResult c = clean_mesh(g);
  EXPECT_EQ(c.mesh.polygons, g.polygons);
  EXPECT_EQ(c.mesh.V, g.V);
}

// The ict-dev cases with inner pieces: the kept surface must be exactly the remeshed skin.
// The skin is what the unwelded file's largest vertex-connected component holds (the inner
// pieces are appended in the ICT topology: 12,657 vertices, 24,152 triangles).
void expect_exact_skin(const std::string& path, int skin_vertices, int skin_triangles) {
  const Mesh target = read_mesh(path);
  const CleanResult c = clean_mesh(target, {}, path);
  EXPECT_EQ(c.mesh.vertex_count(), skin_vertices) << path;
  EXPECT_EQ(c.mesh.triangle_count(), skin_triangles) << path;
  EXPECT_EQ(c.report.removed_piece_triangles + c.report.degenerate.dropped(), target.triangle_count() - skin_triangles);
  for (const Piece& p : c.report.pieces)
    if (p.fate == PieceFate::Skin) {
      EXPECT_GT(p.area_fraction, 0.99) << "a second piece was kept";
    }
}

TEST(CleanRealData, Ict02PiecesKeepsExactlyTheSkin) {
  FX_REQUIRE_SHARED(shared);
  const std::string path = (shared / "bench/ict-dev/ict-02-pieces-mm/target.ply").string();
  // The same file unwelded: its largest vertex component is the skin, ground truth for this test.
  const Mesh raw = read_mesh(path);
  const Components comps = connected_components(raw.F, raw.vertex_count());
  std::vector<int> tri_count(comps.count, 0);
  for (int c : comps.face_component) ++tri_count[c];
  const int skin_tris = *std::max_element(tri_count.begin(), tri_count.end());
  EXPECT_EQ(skin_tris, 42028);
  expect_exact_skin(path, 21110, 42028);
  // Every kept triangle is a skin triangle of the file (the skin is written first).
  const CleanResult c = clean_mesh(raw);
  for (int t : c.triangle_origin) ASSERT_LT(t, 42028);
}

TEST(CleanRealData, Ict05SoupWeldsToExactlyTheSkin) {
  FX_REQUIRE_SHARED(shared);
  const std::string path = (shared / "bench/ict-dev/ict-05-soup/target.obj").string();
  // 43,160 welded vertices of which 12,657 are inner pieces; 84,896 triangles, 24,152 inner.
  expect_exact_skin(path, 43160 - 12657, 84896 - 24152);
}

TEST(CleanRealData, IctTemplateSkinIsVertices0To14061) {
  FX_REQUIRE_SHARED(shared);
  const Mesh t = read_mesh((shared / "data/ict-facekit/template/neutral.obj").string());
  const CleanResult c = clean_mesh(t, {.weld = false});
  ASSERT_EQ(c.mesh.vertex_count(), 14062);
  for (int v = 0; v < 14062; ++v) ASSERT_EQ(c.vertex_origin[v], v);
  // Quads survive cleaning as quads.
  EXPECT_GT(c.mesh.polygons.count(), 0);
  EXPECT_LT(c.mesh.polygons.count(), c.mesh.triangle_count());
}

}  // namespace
}  // namespace fx
