// Tests of src/core/io/gltf_io.cpp: the .glb writer and reader, read back with tinygltf (a standard glTF loader).
#include "core/io/gltf_io.h"
#include "core/errors.h"
#include "core/io/mesh_io.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <filesystem>

namespace fx {
namespace {

namespace fs = std::filesystem;

// A quad split in two with a UV seam: vertex 1 and 2 carry two UVs each.
Mesh seamed_mesh(const test::TempDir& dir) {
  test::write_text(dir.file("seam.obj"),
                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
                   "vt 0 0\nvt 0.5 0\nvt 0.5 1\nvt 0 1\nvt 0.6 0\nvt 0.6 1\nvt 1 0\nvt 1 1\n"
                   "f 1/1 2/2 3/3 4/4\nf 2/5 5/7 6/8 3/6\n");
  return read_mesh(dir.file("seam.obj"));
}

TEST(Glb, RoundTripsMeshMorphTargetsNamesAndAnimation) {
  test::TempDir dir;
  const Mesh m = seamed_mesh(dir);
  std::vector<Eigen::MatrixX3d> deltas = {Eigen::MatrixX3d::Zero(6, 3), Eigen::MatrixX3d::Zero(6, 3)};
  deltas[0](1, 2) = 0.5;  // on the seam: both glTF copies must move
  deltas[1].col(0).setConstant(-0.25);
  MorphAnimation anim;
  anim.times = {0, 0.5, 1};
  anim.weights = Eigen::MatrixXd(3, 2);
  anim.weights << 0, 0, 1, 0.5, 0, 1;
  write_glb(dir.file("face.glb"), m, {"jawOpen", "smile_L"}, deltas, &anim);

  const GlbContents g = read_glb(dir.file("face.glb"));
  EXPECT_EQ(g.source_vertex_count, 6);
  ASSERT_EQ(g.V.rows(), 8);  // two seam copies
  EXPECT_LT((g.V.topRows(6) - m.V).cwiseAbs().maxCoeff(), 1e-6);
  ASSERT_EQ(g.F.rows(), m.F.rows());
  for (Eigen::Index t = 0; t < g.F.rows(); ++t)
    for (int k = 0; k < 3; ++k) EXPECT_LT((g.V.row(g.F(t, k)) - m.V.row(m.F(t, k))).norm(), 1e-6);
  EXPECT_EQ(g.target_names, (std::vector<std::string>{"jawOpen", "smile_L"}));
  ASSERT_EQ(g.deltas.size(), 2u);
  for (Eigen::Index i = 0; i < g.V.rows(); ++i) {
    const bool on_vertex_1 = (g.V.row(i) - m.V.row(1)).norm() < 1e-9;
    EXPECT_NEAR(g.deltas[0](i, 2), on_vertex_1 ? 0.5 : 0.0, 1e-7) << i;
    EXPECT_NEAR(g.deltas[1](i, 0), -0.25, 1e-7);
  }
  // UVs: glTF's v is flipped; each triangle corner keeps its own UV across the seam.
  ASSERT_EQ(g.UV.rows(), 8);
  EXPECT_NEAR(g.UV(g.F(2, 0), 0), 0.6, 1e-6);  // second quad's first corner (vertex 2, vt 5)
  EXPECT_NEAR(g.UV(g.F(0, 1), 0), 0.5, 1e-6);  // first quad's vertex 2 (vt 2)
  EXPECT_NEAR(g.UV(g.F(0, 2), 1), 0.0, 1e-6);  // vt 3: v = 1 → 0
  ASSERT_EQ(g.animations.size(), 1u);
  EXPECT_EQ(g.animations[0].times, anim.times);
  EXPECT_LT((g.animations[0].weights - anim.weights).cwiseAbs().maxCoeff(), 1e-7);
}

// Three groups by material (two quads each in their own group, one triangle without a group).
Mesh grouped_mesh(const test::TempDir& dir) {
  test::write_text(dir.file("groups.obj"),
                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 3 0 0\n"
                   "f 5 7 6\n"
                   "usemtl skin\nf 1 2 3 4\nusemtl shell\nf 2 5 6 3\nusemtl sclera\nf 5 7 6\nusemtl skin\nf 1 3 4\n");
  return read_mesh(dir.file("groups.obj"));
}

TEST(Glb, OnePrimitivePerMaterialSharingVerticesAndMorphTargets) {
  test::TempDir dir;
  const Mesh m = grouped_mesh(dir);
  ASSERT_EQ(m.F.rows(), 7);
  std::vector<Eigen::MatrixX3d> deltas = {Eigen::MatrixX3d::Zero(7, 3)};
  deltas[0](4, 2) = 1.0;
  const std::vector<GlbMaterial> looks = {{.name = "sclera", .base_color = {0.9, 0.9, 0.85}, .roughness = 0.3},
                                          {.name = "shell", .opacity = 0.1}};
  write_glb(dir.file("groups.glb"), m, {"lift"}, deltas, nullptr, looks);
  const GlbContents g = read_glb(dir.file("groups.glb"));
  // Order of first use; the ungrouped first triangle counts as the first named material (skin).
  ASSERT_EQ(g.primitives.size(), 3u);
  EXPECT_EQ(g.primitives[0].material, "skin");
  EXPECT_EQ(g.primitives[1].material, "shell");
  EXPECT_EQ(g.primitives[2].material, "sclera");
  EXPECT_EQ(g.primitives[0].triangles, 1 + 2 + 1);
  EXPECT_EQ(g.primitives[1].triangles, 2);
  EXPECT_EQ(g.primitives[2].triangles, 1);
  EXPECT_FALSE(g.primitives[0].blend);  // named nowhere in `looks`: a default, opaque skin
  EXPECT_TRUE(g.primitives[1].blend);
  EXPECT_NEAR(g.primitives[1].base_color[3], 0.1, 1e-9);
  EXPECT_NEAR(g.primitives[2].base_color[0], 0.9, 1e-9);
  for (const GlbPrimitive& p : g.primitives) EXPECT_EQ(p.targets, 1) << p.material;
  EXPECT_EQ(g.F.rows(), 7);  // every primitive reads the one shared vertex set
  EXPECT_EQ(g.target_names, (std::vector<std::string>{"lift"}));
  EXPECT_NEAR(g.deltas[0](4, 2), 1.0, 1e-7);
}

TEST(Glb, EveryNormalIsUnitAlsoWithoutATriangle) {
  test::TempDir dir;
  // Vertex 3 is in no triangle and vertices 4-6 only in a degenerate one: glTF still needs unit normals.
  Mesh m = make_mesh((Eigen::MatrixX3d(7, 3) << 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5, 2, 0, 0, 3, 0, 0, 4, 0, 0).finished(),
                     (Eigen::MatrixX3i(2, 3) << 0, 1, 2, 4, 5, 6).finished());
  write_glb(dir.file("n.glb"), m, {}, {});
  const GlbContents g = read_glb(dir.file("n.glb"));
  ASSERT_EQ(g.N.rows(), 7);
  for (Eigen::Index v = 0; v < g.N.rows(); ++v) EXPECT_NEAR(g.N.row(v).norm(), 1.0, 1e-6) << v;
  EXPECT_NEAR(g.N(0, 2), 1.0, 1e-6);  // the real triangle's normal
}

TEST(Glb, DroppedMaterialsLeaveTheFile) {
  test::TempDir dir;
  const Mesh m = grouped_mesh(dir);
  write_glb(dir.file("dropped.glb"), m, {}, {}, nullptr, {{.name = "shell", .drop = true}});
  const GlbContents g = read_glb(dir.file("dropped.glb"));
  ASSERT_EQ(g.primitives.size(), 2u);
  for (const GlbPrimitive& p : g.primitives) EXPECT_NE(p.material, "shell");
  EXPECT_EQ(g.F.rows(), 5);
  EXPECT_EQ(g.V.rows(), 7);  // the vertices stay: the first #V glTF vertices are the mesh's
  EXPECT_THROW(
      write_glb(dir.file("none.glb"), m, {}, {}, nullptr,
                {{.name = "skin", .drop = true}, {.name = "shell", .drop = true}, {.name = "sclera", .drop = true}}),
      InvalidInputError);
}

TEST(Glb, EmbedsAMaterialImageAndNamesAMissingOne) {
  test::TempDir dir;
  const Mesh m = seamed_mesh(dir);
  // The smallest valid PNG: 1 × 1, one grey pixel.
  const unsigned char png[] = {0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48,
                               0x44, 0x52, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x00, 0x00, 0x00,
                               0x00, 0x3a, 0x7e, 0x9b, 0x55, 0x00, 0x00, 0x00, 0x0a, 0x49, 0x44, 0x41, 0x54, 0x78,
                               0x9c, 0x63, 0x68, 0x00, 0x00, 0x00, 0x82, 0x00, 0x81, 0x77, 0xcd, 0x72, 0xb6, 0x00,
                               0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
  test::write_text(dir.file("grey.png"), std::string(reinterpret_cast<const char*>(png), sizeof png));
  Mesh named = m;
  named.groups = {{.material = "skin"}};
  named.face_group.assign(named.polygons.empty() ? named.F.rows() : named.polygons.count(), 0);
  write_glb(dir.file("tex.glb"), named, {}, {}, nullptr, {{.name = "skin", .base_color_image = dir.file("grey.png")}});
  const GlbContents g = read_glb(dir.file("tex.glb"));
  ASSERT_EQ(g.primitives.size(), 1u);
  EXPECT_TRUE(g.primitives[0].textured);
  try {
    write_glb(dir.file("tex2.glb"), named, {}, {}, nullptr, {{.name = "skin", .base_color_image = dir.file("gone.png")}});
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("gone.png"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.file("tex2.glb")));
}

TEST(Glb, WithoutTargetsOrUvsIsStillValid) {
  test::TempDir dir;
  const Mesh m = test::sphere_mesh(1, 1);
  write_glb(dir.file("plain.glb"), m, {}, {});
  const GlbContents g = read_glb(dir.file("plain.glb"));
  EXPECT_EQ(g.V.rows(), m.V.rows());
  EXPECT_EQ(g.UV.rows(), 0);
  EXPECT_TRUE(g.deltas.empty());
  EXPECT_TRUE(g.animations.empty());
}

TEST(Glb, MismatchesAreRejectedAndNothingIsWritten) {
  test::TempDir dir;
  const Mesh m = test::sphere_mesh(1, 1);
  EXPECT_THROW(write_glb(dir.file("a.glb"), m, {"a"}, {}), InvalidInputError);
  EXPECT_THROW(write_glb(dir.file("a.glb"), m, {"a"}, {Eigen::MatrixX3d::Zero(3, 3)}), InvalidInputError);
  MorphAnimation bad;
  bad.times = {0};
  bad.weights = Eigen::MatrixXd::Zero(2, 1);
  EXPECT_THROW(write_glb(dir.file("a.glb"), m, {"a"}, {Eigen::MatrixX3d::Zero(m.V.rows(), 3)}, &bad), InvalidInputError);
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(Glb, ReadingGarbageIsAParseErrorNamingTheFile) {
  test::TempDir dir;
  test::write_text(dir.file("junk.glb"), "glTF but not really");
  try {
    read_glb(dir.file("junk.glb"));
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.glb"), std::string::npos);
  }
}

// A .gltf with its buffer embedded: one triangle (normal +z), no indices, under a node that
// translates, mirrors x and scales, itself the child of a node that translates again.
constexpr const char* kMirroredTriangleGltf = R"({
  "asset": {"version": "2.0"}, "scene": 1,
  "scenes": [{"nodes": []}, {"nodes": [1]}],
  "nodes": [{"mesh": 0, "translation": [1, 2, 3], "scale": [-1, 2, 1]}, {"children": [0], "translation": [10, 0, 0]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
  "materials": [{"name": "skin"}],
  "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
  "bufferViews": [{"buffer": 0, "byteLength": 36}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}]
})";

TEST(GltfTarget, DefaultSceneInWorldCoordinatesWithMirroringUndoneInTheWinding) {
  test::TempDir dir;
  test::write_text(dir.file("tri.gltf"), kMirroredTriangleGltf);
  const Mesh m = read_mesh(dir.file("tri.gltf"));
  ASSERT_EQ(m.V.rows(), 3);
  ASSERT_EQ(m.F.rows(), 1);
  // world = translate(10,0,0) · translate(1,2,3) · scale(-1,2,1)
  EXPECT_TRUE(m.V.row(0).isApprox(Eigen::RowVector3d(11, 2, 3)));
  EXPECT_TRUE(m.V.row(1).isApprox(Eigen::RowVector3d(10, 2, 3)));
  EXPECT_TRUE(m.V.row(2).isApprox(Eigen::RowVector3d(11, 4, 3)));
  const Eigen::Vector3d a = m.V.row(m.F(0, 0)), b = m.V.row(m.F(0, 1)), c = m.V.row(m.F(0, 2));
  EXPECT_GT((b - a).cross(c - a).z(), 0) << "a mirroring node must not turn the surface inside-out";
  ASSERT_EQ(m.groups.size(), 1u);
  EXPECT_EQ(m.groups[0].material, "skin");
  EXPECT_NO_THROW(validate(m, "tri.gltf"));
}

TEST(GltfTarget, GlbWrittenByFacexferReadsBackAsTheSameSurface) {
  test::TempDir dir;
  const Mesh m = seamed_mesh(dir);
  write_glb(dir.file("seam.glb"), m, {}, {});
  const Mesh back = read_mesh(dir.file("seam.glb"));
  ASSERT_GE(back.V.rows(), m.V.rows());  // seam copies come after the mesh's own vertices
  EXPECT_TRUE(back.V.topRows(m.V.rows()).isApprox(m.V, 1e-6));
  ASSERT_EQ(back.F.rows(), m.F.rows());
  for (Eigen::Index t = 0; t < m.F.rows(); ++t)
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(back.V.row(back.F(t, k)).isApprox(m.V.row(m.F(t, k)), 1e-6));
  EXPECT_EQ(back.UV.rows(), back.V.rows());
  EXPECT_TRUE(is_mesh_path("a/B.GLB") && is_mesh_path("c.gltf"));
}

TEST(GltfTarget, NoTrianglesOrNotGltfIsAParseErrorNamingTheFile) {
  test::TempDir dir;
  std::string points = kMirroredTriangleGltf;
  points.replace(points.find(R"("material": 0)"), 13, R"("mode": 0)");  // points carry no surface
  test::write_text(dir.file("points.gltf"), points);
  test::write_text(dir.file("junk.gltf"), "{ not json");
  for (const char* name : {"points.gltf", "junk.gltf"}) {
    try {
      read_mesh(dir.file(name));
      FAIL() << name;
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

TEST(GltfTarget, RealScanGlbMatchesItsObj) {
  FX_REQUIRE_SHARED(shared);
  const fs::path dir = shared / "data" / "lee-perry-smith";
  const Mesh glb = read_mesh((dir / "LeePerrySmith.glb").string());
  const Mesh obj = read_mesh((dir / "LeePerrySmith.obj").string());
  EXPECT_GT(glb.F.rows(), 10000);
  // The same head: equal bounding boxes (the default scene holds only the head, not the camera).
  const Eigen::RowVector3d lo_g = glb.V.colwise().minCoeff(), hi_g = glb.V.colwise().maxCoeff();
  const Eigen::RowVector3d lo_o = obj.V.colwise().minCoeff(), hi_o = obj.V.colwise().maxCoeff();
  const double diagonal = (hi_o - lo_o).norm();
  EXPECT_LT((lo_g - lo_o).norm(), 1e-3 * diagonal);
  EXPECT_LT((hi_g - hi_o).norm(), 1e-3 * diagonal);
}

}  // namespace
}  // namespace fx
