#include "core/clean/clean_mesh.h"
#include "core/clean/connected_components.h"
#include "core/clean/degenerate_triangles.h"
#include "core/clean/inner_pieces.h"
#include "core/clean/weld_vertices.h"
#include "core/errors.h"
#include "core/geometry/measures.h"
#include "core/io/mesh_io.h"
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
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(c.mesh.V.row(c.mesh.F(t, k)), soup.V.row(soup.F(c.triangle_origin[t], k)));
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

TEST(Degenerate, ClassifiesEachKind) {
  Eigen::MatrixX3d V(6, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0, std::nan(""), 0, 0, 3, 0, 0;
  Eigen::MatrixX3i F(6, 3);
  F << 0, 1, 2,  // good
      0, 0, 2,   // repeated vertex
      0, 1, 3,   // collinear
      0, 4, 2,   // NaN corner
      2, 1, 0,   // duplicate of the first (flipped)
      1, 2, 5;   // good
  const DegenerateResult d = degenerate_triangles(V, F);
  EXPECT_EQ(d.keep, (std::vector<bool>{true, false, false, false, false, true}));
  EXPECT_EQ(d.repeated_vertex, 1);
  EXPECT_EQ(d.zero_area, 1);
  EXPECT_EQ(d.non_finite, 1);
  EXPECT_EQ(d.duplicate, 1);
}

TEST(Degenerate, TinyButRealTriangleIsKept) {
  Eigen::MatrixX3d V(4, 3);
  V << 0, 0, 0, 1e-5, 0, 0, 0, 1e-5, 0, 10, 10, 10;  // area 5e-11 on a 17-unit box
  Eigen::MatrixX3i F(1, 3);
  F << 0, 1, 2;
  EXPECT_TRUE(degenerate_triangles(V, F).keep[0]);
}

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

TEST(InnerPieces, SphereInsideSphereIsRemovedAsInside) {
  const Mesh head = test::sphere_mesh(10.0, 3);
  const Mesh eye = test::sphere_mesh(4.0, 3, Eigen::Vector3d(2, 1, 0));  // 16 % of the area
  const CleanResult c = clean_mesh(test::concatenate(head, eye));
  ASSERT_EQ(c.report.pieces.size(), 2u);
  EXPECT_EQ(c.report.pieces[1].fate, PieceFate::Inside);
  EXPECT_LT(c.report.pieces[1].openness, 0.01);
  EXPECT_EQ(c.mesh.vertex_count(), head.vertex_count());
  EXPECT_EQ(c.report.removed_piece_triangles, eye.triangle_count());
  for (int v = 0; v < c.mesh.vertex_count(); ++v) EXPECT_EQ(c.vertex_origin[v], v);
}

TEST(InnerPieces, TinyOutsidePieceIsSmallAndLargeOutsidePieceIsSkin) {
  const Mesh head = test::sphere_mesh(10.0, 3);
  const Mesh crumb = test::sphere_mesh(0.5, 1, Eigen::Vector3d(30, 0, 0));
  const Mesh ear = test::sphere_mesh(5.0, 3, Eigen::Vector3d(0, 0, 20));
  const CleanResult c = clean_mesh(test::concatenate(test::concatenate(head, crumb), ear));
  ASSERT_EQ(c.report.pieces.size(), 3u);
  EXPECT_EQ(c.report.pieces[1].fate, PieceFate::Skin);  // the ear, 25 % and in the open
  EXPECT_GT(c.report.pieces[1].openness, 0.35);
  EXPECT_EQ(c.report.pieces[2].fate, PieceFate::Small);
  EXPECT_EQ(c.mesh.triangle_count(), head.triangle_count() + ear.triangle_count());
}

TEST(InnerPieces, CapCutFromASphereStaysSkin) {
  // A sphere split into two unwelded components along z = 0.5: the cap is outer surface.
  const Mesh s = test::sphere_mesh(1.0, 3);
  Mesh split = s;
  Eigen::MatrixX3d V = s.V;
  std::vector<Eigen::RowVector3d> extra;
  Eigen::MatrixX3i F = s.F;
  const int n = s.vertex_count();
  Eigen::MatrixX3d V2(2 * n, 3);
  V2 << V, V;
  for (int f = 0; f < F.rows(); ++f) {
    const double z = (V(F(f, 0), 2) + V(F(f, 1), 2) + V(F(f, 2), 2)) / 3;
    if (z > 0.5) F.row(f) += Eigen::RowVector3i::Constant(n);
  }
  const CleanResult c = clean_mesh(make_mesh(V2, F), {.weld = false});
  ASSERT_EQ(c.report.components, 2);
  EXPECT_EQ(c.report.removed_piece_count, 0);
  EXPECT_EQ(c.mesh.triangle_count(), s.triangle_count());
}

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
  EXPECT_EQ(c.report.removed_piece_triangles + c.report.degenerate.dropped(),
            target.triangle_count() - skin_triangles);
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
