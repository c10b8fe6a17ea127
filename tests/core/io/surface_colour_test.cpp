// Tests of src/core/io/surface_colour.cpp: base colour images and vertex colours of mesh files.
#include "core/io/surface_colour.h"
#include "core/clean/clean_mesh.h"
#include "core/io/gltf_io.h"
#include "core/io/mesh_io.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace fx {
namespace {

// Bytes standing in for an image: the reader keeps them undecoded, so any will do.
const std::string kFakePng = std::string("\x89PNG\r\n\x1a\n", 8) + "pixels";

// Two quads side by side, each with its own material; UVs per corner.
const char* const kTwoQuads =
    "mtllib looks.mtl\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
    "vt 0 0\nvt 0.5 0\nvt 0.5 1\nvt 0 1\nvt 1 0\nvt 1 1\n"
    "usemtl painted\nf 1/1 2/2 3/3 4/4\n"
    "usemtl plain\nf 2/2 5/5 6/6 3/3\n";

TEST(SurfaceColour, AnObjsMaterialPaintsItsTrianglesWithItsMapAndOpacityDoesNotHideIt) {
  const test::TempDir dir;
  test::write_text(dir.file("head.obj"), kTwoQuads);
  // MeshLab writes `Tr 1` for an opaque material: the map is used all the same.
  test::write_text(dir.file("looks.mtl"), "newmtl painted\nTr 1.000000\nmap_Kd skin.png\nnewmtl plain\nKd 1 0 0\n");
  test::write_text(dir.file("skin.png"), kFakePng);
  const Mesh mesh = read_mesh(dir.file("head.obj"));
  const SurfaceColour c = read_surface_colour(mesh, dir.file("head.obj"));
  ASSERT_EQ(c.images.size(), 1u);
  EXPECT_EQ(c.images[0].bytes, kFakePng);
  EXPECT_EQ(c.images[0].source, dir.file("skin.png"));
  EXPECT_TRUE(c.problems.empty());
  ASSERT_EQ(c.triangle_image.size(), 4u);
  EXPECT_EQ(c.triangle_image, (std::vector<int>{0, 0, -1, -1}));  // the first quad's two triangles
  ASSERT_EQ(c.corner_uv.rows(), 12);
  // Triangle 0 is (1, 2, 3) of the first quad: UVs (0, 0), (0.5, 0), (0.5, 1).
  EXPECT_TRUE(c.corner_uv.row(0).isApprox(Eigen::RowVector2d(0, 0)));
  EXPECT_TRUE(c.corner_uv.row(1).isApprox(Eigen::RowVector2d(0.5, 0)));
  EXPECT_TRUE(c.corner_uv.row(2).isApprox(Eigen::RowVector2d(0.5, 1)));
  EXPECT_EQ(c.vertex_colour.rows(), 0);
}

TEST(SurfaceColour, AMissingTextureOrLibraryIsNamedNotThrown) {
  const test::TempDir dir;
  test::write_text(dir.file("head.obj"), kTwoQuads);
  const Mesh mesh = read_mesh(dir.file("head.obj"));
  SurfaceColour c = read_surface_colour(mesh, dir.file("head.obj"));  // no looks.mtl
  EXPECT_TRUE(c.images.empty());
  ASSERT_EQ(c.problems.size(), 1u);
  EXPECT_NE(c.problems[0].find("looks.mtl"), std::string::npos) << c.problems[0];
  test::write_text(dir.file("looks.mtl"), "newmtl painted\nmap_Kd C:\\scans\\gone.png\n");  // a Windows path
  c = read_surface_colour(mesh, dir.file("head.obj"));
  EXPECT_TRUE(c.images.empty());
  ASSERT_EQ(c.problems.size(), 1u);
  EXPECT_NE(c.problems[0].find("gone.png"), std::string::npos) << c.problems[0];
  EXPECT_EQ(c.problems[0].rfind(dir.file("head.obj"), 0), 0u) << "names the mesh first: " << c.problems[0];
  // The same file name beside the MTL is found whatever folder the exporter wrote.
  test::write_text(dir.file("gone.png"), kFakePng);
  c = read_surface_colour(mesh, dir.file("head.obj"));
  EXPECT_EQ(c.images.size(), 1u);
  EXPECT_TRUE(c.problems.empty());
}

TEST(SurfaceColour, VertexColoursOfObjAndPlyAreReadInZeroToOne) {
  const test::TempDir dir;
  test::write_text(dir.file("c.obj"), "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n");
  const Mesh obj = read_mesh(dir.file("c.obj"));
  ASSERT_EQ(obj.C.rows(), 3);
  EXPECT_TRUE(obj.C.isApprox(Eigen::Matrix3d::Identity()));
  EXPECT_TRUE(read_surface_colour(obj, dir.file("c.obj")).vertex_colour.isApprox(Eigen::Matrix3d::Identity()));
  // 0–255 (some scanners) is scaled; a vertex without a colour means the file has none.
  test::write_text(dir.file("c255.obj"), "v 0 0 0 255 0 0\nv 1 0 0 0 255 0\nv 0 1 0 0 0 255\nf 1 2 3\n");
  EXPECT_TRUE(read_mesh(dir.file("c255.obj")).C.isApprox(Eigen::Matrix3d::Identity()));
  test::write_text(dir.file("some.obj"), "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 0 0 1\nf 1 2 3\n");
  EXPECT_EQ(read_mesh(dir.file("some.obj")).C.rows(), 0);
  test::write_text(dir.file("c.ply"),
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\n"
                   "property list uchar int vertex_indices\nend_header\n"
                   "0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 51\n3 0 1 2\n");
  const Mesh ply = read_mesh(dir.file("c.ply"));
  ASSERT_EQ(ply.C.rows(), 3);
  EXPECT_TRUE(ply.C.row(2).isApprox(Eigen::RowVector3d(0, 0, 0.2)));
}

TEST(SurfaceColour, APlysTextureFileCommentPaintsItsTriangles) {
  const test::TempDir dir;
  test::write_text(dir.file("t.ply"),
                   "ply\nformat ascii 1.0\ncomment TextureFile t.jpg\nelement vertex 3\nproperty float x\n"
                   "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                   "property list uchar float texcoord\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 6 0 0 1 0 0 1\n");
  test::write_text(dir.file("t.jpg"), "\xff\xd8jpeg");
  const Mesh m = read_mesh(dir.file("t.ply"));
  const SurfaceColour c = read_surface_colour(m, dir.file("t.ply"));
  ASSERT_EQ(c.images.size(), 1u);
  EXPECT_EQ(c.triangle_image, std::vector<int>{0});
  EXPECT_TRUE(c.corner_uv.row(1).isApprox(Eigen::RowVector2d(1, 0)));
}

TEST(SurfaceColour, AGlbsEmbeddedBaseColourTextureIsReadForItsPrimitive) {
  const test::TempDir dir;
  test::write_text(dir.file("two.obj"), kTwoQuads);
  test::write_text(dir.file("skin.png"), kFakePng);
  const Mesh mesh = read_mesh(dir.file("two.obj"));
  GlbMaterial painted{.name = "painted", .base_color_image = dir.file("skin.png")};
  GlbMaterial plain{.name = "plain"};
  write_glb(dir.file("two.glb"), mesh, {}, {}, nullptr, {painted, plain});
  const Mesh glb = read_mesh(dir.file("two.glb"));
  const SurfaceColour c = read_surface_colour(glb, dir.file("two.glb"));
  ASSERT_EQ(c.images.size(), 1u);
  EXPECT_EQ(c.images[0].bytes, kFakePng);
  EXPECT_TRUE(c.problems.empty());
  // The painted primitive's triangles take it, with their UVs (the glb stores v downwards: the
  // reader turns it back up).
  ASSERT_EQ(c.triangle_image.size(), 4u);
  EXPECT_EQ(std::count(c.triangle_image.begin(), c.triangle_image.end(), 0), 2);
  for (Eigen::Index t = 0; t < 4; ++t) {
    if (c.triangle_image[t] < 0) continue;
    for (int k = 0; k < 3; ++k) {  // the first quad's UVs are (x / 2, y)
      const Eigen::RowVector3d p = glb.V.row(glb.F(t, k));
      EXPECT_TRUE(c.corner_uv.row(3 * t + k).isApprox(Eigen::RowVector2d(p.x() / 2, p.y()), 1e-6)) << t << " " << k;
    }
  }
}

TEST(SurfaceColour, ColourFollowsCleaningOntoTheWeldedSurface) {
  const test::TempDir dir;
  test::write_text(dir.file("head.obj"), kTwoQuads);
  test::write_text(dir.file("looks.mtl"), "newmtl painted\nmap_Kd skin.png\n");
  test::write_text(dir.file("skin.png"), kFakePng);
  const Mesh mesh = test::to_soup(read_mesh(dir.file("head.obj")));  // every triangle its own corners
  // to_soup keeps neither polygons nor UVs: paint it by hand, as a reader would have.
  SurfaceColour c;
  c.images = {{"skin.png", kFakePng}};
  c.triangle_image = {0, 0, -1, -1};
  c.corner_uv = Eigen::MatrixX2d::Zero(12, 2);
  for (int t = 0; t < 2; ++t)
    for (int k = 0; k < 3; ++k)
      c.corner_uv.row(3 * t + k) = mesh.V.row(mesh.F(t, k)).head<2>() * Eigen::Vector2d(0.5, 1).asDiagonal();
  c.vertex_colour = mesh.V;  // a colour per soup vertex: its position
  const CleanResult cleaned = clean_mesh(mesh);
  ASSERT_LT(cleaned.mesh.V.rows(), mesh.V.rows());  // welded
  const SurfaceColour d = cleaned_surface_colour(c, mesh, cleaned);
  ASSERT_EQ(d.triangle_image.size(), static_cast<std::size_t>(cleaned.mesh.F.rows()));
  ASSERT_EQ(d.vertex_colour.rows(), cleaned.mesh.V.rows());
  EXPECT_TRUE(d.vertex_colour.isApprox(cleaned.mesh.V));
  for (Eigen::Index t = 0; t < cleaned.mesh.F.rows(); ++t) {
    EXPECT_EQ(d.triangle_image[t], c.triangle_image[cleaned.triangle_origin[t]]);
    if (d.triangle_image[t] < 0) continue;
    for (int k = 0; k < 3; ++k) {  // each corner keeps the UV of its place, whatever its order
      const Eigen::RowVector3d p = cleaned.mesh.V.row(cleaned.mesh.F(t, k));
      EXPECT_TRUE(d.corner_uv.row(3 * t + k).isApprox(Eigen::RowVector2d(p.x() / 2, p.y())));
    }
  }
}

TEST(SurfaceColourRealData, TheRealScansObjIsPaintedByItsColourMapAndItsGlbCarriesNone) {
  FX_REQUIRE_SHARED(shared);
  const std::string obj = (shared / "data/lee-perry-smith/LeePerrySmith.obj").string();
  const Mesh mesh = read_mesh(obj);
  const SurfaceColour c = read_surface_colour(mesh, obj);
  ASSERT_EQ(c.images.size(), 1u);
  EXPECT_NE(c.images[0].source.find("Map-COL.jpg"), std::string::npos);
  EXPECT_EQ(static_cast<unsigned char>(c.images[0].bytes[0]), 0xFF);  // JPEG
  const auto painted = std::count_if(c.triangle_image.begin(), c.triangle_image.end(), [](int i) { return i == 0; });
  EXPECT_EQ(painted, mesh.F.rows());
  EXPECT_GE(c.corner_uv.minCoeff(), 0.0);
  EXPECT_LE(c.corner_uv.maxCoeff(), 1.0);
  // The .glb as distributed with three.js names no texture (../shared/docs/field-notes.md).
  const std::string glb = (shared / "data/lee-perry-smith/LeePerrySmith.glb").string();
  const SurfaceColour g = read_surface_colour(read_mesh(glb), glb);
  EXPECT_TRUE(g.images.empty());
  EXPECT_TRUE(g.problems.empty());
}

}  // namespace
}  // namespace fx
