// Tests of src/core/clean/orient_faces.cpp: consistent, outward winding of closed and open pieces.
#include "core/clean/orient_faces.h"
#include "core/clean/clean_mesh.h"
#include "core/geometry/measures.h"
#include "core/io/mesh_io.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <random>

namespace fx {
namespace {

// Applies the result to F.
Eigen::MatrixX3i applied(Eigen::MatrixX3i F, const OrientResult& r) {
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    if (r.turned[t]) std::swap(F(t, 1), F(t, 2));
  return F;
}

// Fraction of triangles whose normal points away from `centre`.
double outward_fraction(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::Vector3d& centre) {
  const Eigen::MatrixX3d N = face_normals(V, F);
  int out = 0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::Vector3d c = (V.row(F(t, 0)) + V.row(F(t, 1)) + V.row(F(t, 2))).transpose() / 3.0;
    out += N.row(t).dot(c - centre) > 0;
  }
  return static_cast<double>(out) / F.rows();
}

OrientResult orient_all(const Mesh& m) {
  const Components c = connected_components(m.F, m.vertex_count(), Connectivity::ManifoldEdge);
  return orient_outward(m.V, m.F, c, std::vector<char>(c.count, 1));
}

// The upper half of a sphere: an open piece, like a face mask.
Mesh cap() {
  const Mesh s = test::sphere_mesh(1.0, 3);
  std::vector<bool> keep(s.triangle_count());
  for (int t = 0; t < s.triangle_count(); ++t)
    keep[t] = (s.V.row(s.F(t, 0)) + s.V.row(s.F(t, 1)) + s.V.row(s.F(t, 2))).z() > 0.3;
  Mesh m = keep_triangles(s, keep);
  remove_unreferenced_vertices(m);
  return m;
}

TEST(OrientFaces, AnOutwardMeshIsLeftAlone) {
  for (const Mesh& m : {test::sphere_mesh(1.0, 2), cap(), test::grid_mesh(4)}) {
    const OrientResult r = orient_all(m);
    EXPECT_EQ(r.turned_for_consistency, 0);
    EXPECT_EQ(r.turned_outward, 0);
    EXPECT_EQ(std::count(r.turned.begin(), r.turned.end(), 1), 0);
    EXPECT_EQ(r.inconsistent_edges, 0);
  }
}

TEST(OrientFaces, ClosedAndOpenPiecesWoundInwardAreTurnedOutward) {
  for (const Mesh& outward : {test::sphere_mesh(1.0, 2), cap()}) {
    Mesh inward = outward;
    inward.F.col(1).swap(inward.F.col(2));
    const OrientResult r = orient_all(inward);
    EXPECT_EQ(r.pieces_turned_outward, 1);
    EXPECT_EQ(r.turned_outward, inward.triangle_count());
    EXPECT_EQ(applied(inward.F, r), outward.F);
  }
}

TEST(OrientFaces, AMeshHalfOfWhoseTrianglesAreTurnedBecomesConsistentAndOutward) {
  const Mesh s = test::sphere_mesh(1.0, 3);
  Mesh mixed = s;
  std::mt19937 rng(7);
  int turned = 0;
  for (int t = 0; t < mixed.triangle_count(); ++t)
    if (rng() % 2) std::swap(mixed.F(t, 1), mixed.F(t, 2)), ++turned;
  const OrientResult r = orient_all(mixed);
  EXPECT_EQ(applied(mixed.F, r), s.F);
  // The smaller part is turned for consistency, then the whole piece if it was the outward half.
  EXPECT_EQ(r.turned_for_consistency, std::min(turned, s.triangle_count() - turned));
  EXPECT_EQ(r.inconsistent_edges, 0);
}

TEST(OrientFaces, OnlyThePiecesAskedForAreTouched) {
  Mesh a = test::sphere_mesh(1.0, 1), b = test::sphere_mesh(0.3, 1, Eigen::Vector3d(5, 0, 0));
  b.F.col(1).swap(b.F.col(2));
  const Mesh both = test::concatenate(a, b);
  const Components c = connected_components(both.F, both.vertex_count(), Connectivity::ManifoldEdge);
  ASSERT_EQ(c.count, 2);
  std::vector<char> orient(2, 0);
  orient[c.face_component[0]] = 1;  // the outward sphere only
  const OrientResult only_a = orient_outward(both.V, both.F, c, orient);
  EXPECT_EQ(std::count(only_a.turned.begin(), only_a.turned.end(), 1), 0);
  orient.assign(2, 1);
  const OrientResult r = orient_outward(both.V, both.F, c, orient);
  EXPECT_EQ(r.turned_outward, b.triangle_count());
}

TEST(OrientFaces, CleaningReportsWhatItTurnedAndKeepsTheTriangleOrder) {
  Mesh inward = test::grid_mesh(3);  // quads: turned polygons become triangles
  for (int v = 0; v < inward.vertex_count(); ++v)
    inward.V(v, 2) = -0.4 * (std::pow(inward.V(v, 0) - 0.5, 2) + std::pow(inward.V(v, 1) - 0.5, 2));
  // A dome seen from +z, wound towards -z.
  std::vector<char> all(inward.triangle_count(), 1);
  reverse_triangles(inward, all);
  const CleanResult c = clean_mesh(inward, {.weld = false});
  EXPECT_EQ(c.report.pieces_turned_outward, 1);
  EXPECT_EQ(c.report.turned_outward, inward.triangle_count());
  for (int t = 0; t < c.mesh.triangle_count(); ++t) {
    EXPECT_EQ(c.triangle_origin[t], t);
    EXPECT_EQ(c.mesh.F(t, 0), inward.F(t, 0));
    EXPECT_EQ(c.mesh.F(t, 1), inward.F(t, 2));
  }
  EXPECT_EQ(c.mesh.polygons.count(), c.mesh.triangle_count());
  EXPECT_NO_THROW(validate(c.mesh, "cleaned"));
  EXPECT_EQ(clean_mesh(inward, {.weld = false, .orient = false}).report.turned_outward, 0);
}

TEST(OrientFacesRealData, AScanExportedInwardIsTurnedOutward) {
  FX_REQUIRE_SHARED(shared);
  const Mesh scan = read_mesh((shared / "bench/scan-dev/scan-04-flipped-zup/target.obj").string());
  const Eigen::Vector3d centre = scan.V.colwise().mean().transpose();
  ASSERT_LT(outward_fraction(scan.V, scan.F, centre), 0.3);  // as exported: inward
  const CleanResult c = clean_mesh(scan);
  EXPECT_EQ(c.report.pieces_turned_outward, 1);
  EXPECT_GT(outward_fraction(c.mesh.V, c.mesh.F, centre), 0.7);
  // The same scan as exported the right way round is left as it is.
  Mesh outward = scan;
  outward.F.col(1).swap(outward.F.col(2));
  outward.polygons = {};
  outward.triangle_polygon.clear();
  EXPECT_EQ(clean_mesh(outward).report.turned_outward, 0);
}

}  // namespace
}  // namespace fx
