// Tests of src/core/io/obj_io.cpp: OBJ reading and writing.
#include "core/io/obj_io.h"
#include "core/errors.h"
#include "core/io/mesh_io.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace fx {
namespace {

Mesh parse(const std::string& text, const ReadParams& p = {}) { return parse_obj(text, "test.obj", p); }

// Expects a ParseError whose message names the file, the given line and contains `what`.
void expect_parse_error(const std::string& text, int line, const std::string& what) {
  try {
    parse(text);
    FAIL() << "no error for: " << text.substr(0, 60);
  } catch (const ParseError& e) {
    EXPECT_EQ(e.path(), "test.obj");
    if (line > 0) {
      ASSERT_TRUE(e.line().has_value()) << e.what();
      EXPECT_EQ(*e.line(), line) << e.what();
    }
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("test.obj", 0), 0u) << e.what();
  }
}

TEST(ObjRead, VerticesAndTriangle) {
  const Mesh m = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  ASSERT_EQ(m.vertex_count(), 3);
  ASSERT_EQ(m.triangle_count(), 1);
  EXPECT_EQ(m.F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_DOUBLE_EQ(m.V(1, 0), 1.0);
  EXPECT_TRUE(m.face_group.empty());
}

TEST(ObjRead, AllCornerForms) {
  const Mesh m = parse(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
      "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
      "vn 0 0 1\n"
      "f 1 2 3\n"
      "f 1/1 2/2 3/3\n"
      "f 1//1 2//1 3//1\n"
      "f 1/1/1 2/2/1 3/3/1 4/4/1\n");
  ASSERT_EQ(m.polygons.count(), 4);
  EXPECT_EQ(m.triangle_count(), 5);
  ASSERT_TRUE(m.polygons.has_uvs());
  ASSERT_TRUE(m.polygons.has_normals());
  EXPECT_EQ(m.polygons.uvs[0], -1);  // first face had no vt
  EXPECT_EQ(m.polygons.uvs[3], 0);
  EXPECT_EQ(m.polygons.normals[3], -1);
  EXPECT_EQ(m.polygons.normals[6], 0);
  EXPECT_EQ(m.polygons.uvs[12], 3);
  EXPECT_EQ(m.UV.rows(), 4);
  EXPECT_EQ(m.N.rows(), 1);
}

TEST(ObjRead, NegativeIndicesAreRelative) {
  const Mesh m = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nf 1 -2 -1\n");
  EXPECT_EQ(m.F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(m.F.row(1), Eigen::RowVector3i(0, 2, 3));
}

TEST(ObjRead, PolygonsAreFanTriangulated) {
  const Mesh m = parse("v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n");
  ASSERT_EQ(m.triangle_count(), 3);
  EXPECT_EQ(m.F.row(2), Eigen::RowVector3i(0, 3, 4));
  EXPECT_EQ(m.triangle_polygon, (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(m.polygons.size(0), 5);
}

TEST(ObjRead, GroupsObjectsMaterials) {
  const Mesh m = parse(
      "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
      "o head\ng skin\nusemtl M_Face\nf 1 2 3\n"
      "usemtl M_Back\nf 1 2 3\n"
      "g other\nf 1 2 3\nusemtl M_Face\ng skin\nf 1 2 3\n");
  ASSERT_EQ(m.face_group.size(), 4u);
  EXPECT_EQ(m.groups[m.face_group[0]], (FaceGroup{"head", "skin", "M_Face"}));
  EXPECT_EQ(m.groups[m.face_group[1]], (FaceGroup{"head", "skin", "M_Back"}));
  EXPECT_EQ(m.groups[m.face_group[2]], (FaceGroup{"head", "other", "M_Back"}));
  EXPECT_EQ(m.face_group[3], m.face_group[0]);
  EXPECT_EQ(m.material_libraries, std::vector<std::string>{"a.mtl"});
}

TEST(ObjRead, CommentsCrlfNoFinalNewlineExtrasAndIgnoredStatements) {
  const Mesh m = parse(
      "# comment\r\n\r\nv 0 0 0 1.0\r\nv 1 0 0 0.5 0.5 0.5\r\n  v   0 1 0  # trailing\r\n"
      "s 1\r\nl 1 2\r\nvp 0.5\r\nf 1 2 3 # done");
  EXPECT_EQ(m.vertex_count(), 3);
  EXPECT_EQ(m.triangle_count(), 1);
  EXPECT_DOUBLE_EQ(m.V(2, 1), 1.0);
}

TEST(ObjRead, NumberForms) {
  const Mesh m = parse("v 1e-3 -2.5E+2 +3\nv .5 -.25 0\nv 0 0 1\nf 1 2 3\n");
  EXPECT_DOUBLE_EQ(m.V(0, 0), 1e-3);
  EXPECT_DOUBLE_EQ(m.V(0, 1), -250.0);
  EXPECT_DOUBLE_EQ(m.V(0, 2), 3.0);
  EXPECT_DOUBLE_EQ(m.V(1, 0), 0.5);
}

TEST(ObjRead, Utf8NamesAreAccepted) {
  const Mesh m = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\ng visage_été\nf 1 2 3\n");
  EXPECT_EQ(m.groups[m.face_group[0]].group, "visage_été");
}

TEST(ObjRead, RejectsEmptyFile) { expect_parse_error("", 0, "empty file"); }

TEST(ObjRead, RejectsNoVertices) { expect_parse_error("# nothing\n", 0, "no vertices"); }

TEST(ObjRead, RejectsBinaryGarbage) {
  expect_parse_error(std::string("v 0 0 0\n\x01\x02\x00\xff garbage", 20), 2, "binary");
}

TEST(ObjRead, RejectsNonUtf8Junk) { expect_parse_error("v 0 0 0\ng caf\xe9\n", 2, "UTF-8"); }

TEST(ObjRead, RejectsMissingCoordinate) { expect_parse_error("v 0 0\n", 1, "vertex z"); }

TEST(ObjRead, RejectsNonNumericCoordinate) { expect_parse_error("v 0 zero 0\n", 1, "vertex y"); }

TEST(ObjRead, RejectsNaN) { expect_parse_error("v 0 0 0\nv nan 0 0\n", 2, "non-finite"); }

TEST(ObjRead, RejectsInf) { expect_parse_error("v 0 0 0\nv 0 -inf 0\n", 2, "non-finite"); }

TEST(ObjRead, RejectsOverflowingNumber) { expect_parse_error("v 1e999 0 0\n", 1, "non-finite"); }

TEST(ObjRead, AcceptsNaNWhenAllowed) {
  const Mesh m = parse("v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", {.allow_non_finite = true});
  EXPECT_TRUE(std::isnan(m.V(0, 0)));
}

TEST(ObjRead, RejectsIndexZero) { expect_parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", 4, "index 0"); }

TEST(ObjRead, RejectsIndexOutOfRange) {
  expect_parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", 4, "out of range");
  expect_parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", 4, "out of range");
  expect_parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\n", 4, "texture coordinate index");
  expect_parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//2 2//1 3//1\n", 4, "normal index");
}

TEST(ObjRead, RejectsHugeIndex) {
  expect_parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999999\n", 4, "expected a vertex index");
}

TEST(ObjRead, RejectsShortFaces) {
  expect_parse_error("v 0 0 0\nv 1 0 0\nf 1 2\n", 3, "needs at least 3");
  expect_parse_error("v 0 0 0\nf\n", 2, "needs at least 3");
}

TEST(ObjRead, RejectsMalformedCorner) {
  expect_parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n", 4, "unexpected character");
  expect_parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf a b c\n", 4, "expected a vertex index");
}

TEST(ObjRead, ErrorNamesTheFileOnDisk) {
  test::TempDir dir;
  const std::string path = dir.file("broken.obj");
  test::write_text(path, "v 0 0 0\nv 1 0 0\nf 1 2 5\n");
  try {
    read_obj(path);
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":3:", 0), 0u) << e.what();
  }
}

TEST(ObjRead, MissingFileIsIoError) { EXPECT_THROW(read_obj("/nonexistent/x.obj"), IoError); }

TEST(ObjWrite, RoundTripIsExact) {
  const Mesh m = parse(
      "mtllib m.mtl\nv 0.1 0.2 0.30000000000000004\nv 1 0 0\nv 1 1 1e-300\nv 0 1 -7.25\n"
      "vt 0.5 0.25\nvt 1 0\nvt 0.125 1\nvn 0 0 1\n"
      "o obj\ng a\nusemtl X\nf 1/1/1 2/2/1 3/3/1 4/1/1\ng b\nf 1/1 3/3 4/2\nusemtl Y\nf 1 2 3\n");
  const Mesh r = parse(format_obj(m));
  EXPECT_EQ(r.V, m.V);
  EXPECT_EQ(r.F, m.F);
  EXPECT_EQ(r.UV, m.UV);
  EXPECT_EQ(r.N, m.N);
  EXPECT_EQ(r.polygons, m.polygons);
  EXPECT_EQ(r.groups.size(), m.groups.size());
  for (std::size_t f = 0; f < m.face_group.size(); ++f) EXPECT_EQ(r.groups[r.face_group[f]], m.groups[m.face_group[f]]);
  EXPECT_EQ(r.material_libraries, m.material_libraries);
}

TEST(ObjWrite, TriangleMeshWithoutPolygons) {
  const Mesh cube = test::cube_mesh();
  const Mesh r = parse(format_obj(cube));
  EXPECT_EQ(r.V, cube.V);
  EXPECT_EQ(r.F, cube.F);
}

TEST(ObjWrite, AtomicWriteLeavesNoTempFiles) {
  test::TempDir dir;
  const std::string path = dir.file("cube.obj");
  write_obj(test::cube_mesh(), path);
  write_obj(test::cube_mesh(), path);  // overwrite
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) ++files, (void)e;
  EXPECT_EQ(files, 1);
  EXPECT_EQ(read_obj(path).F, test::cube_mesh().F);
}

TEST(ObjWrite, UnwritableFolderIsIoErrorAndWritesNothing) {
  EXPECT_THROW(write_obj(test::cube_mesh(), "/nonexistent-dir/cube.obj"), IoError);
}

TEST(ObjRealData, IctTemplateReadsExactlyAndRoundTrips) {
  FX_REQUIRE_SHARED(shared);
  const std::string path = (shared / "data/ict-facekit/template/neutral.obj").string();
  const Mesh m = read_obj(path);
  EXPECT_EQ(m.vertex_count(), 26719);
  EXPECT_EQ(m.polygons.count(), 26384);
  int quads = 0, tris = 0;
  for (int p = 0; p < m.polygons.count(); ++p) (m.polygons.size(p) == 4 ? quads : tris) += 1;
  EXPECT_EQ(quads, 25836);
  EXPECT_EQ(tris, 548);
  EXPECT_EQ(m.UV.rows(), 28911);
  EXPECT_EQ(m.groups.size(), 12u);
  EXPECT_EQ(m.material_libraries, std::vector<std::string>{"ICTFaceModelMaterial.mtl"});
  // First vertex line of the file: "v 0 -2.48251 11.8387".
  EXPECT_EQ(m.V.row(0), Eigen::RowVector3d(0, -2.48251, 11.8387));
  test::TempDir dir;
  write_mesh(m, dir.file("neutral.obj"));
  const Mesh r = read_obj(dir.file("neutral.obj"));
  EXPECT_EQ(r.V, m.V);
  EXPECT_EQ(r.polygons, m.polygons);
  EXPECT_EQ(r.UV, m.UV);
  EXPECT_EQ(r.face_group, m.face_group);
  EXPECT_EQ(r.groups, m.groups);
}

}  // namespace
}  // namespace fx

namespace fx {
namespace {

// n significant digits of the largest magnitude, the same absolute precision for every value:
// with 12345.678901234 the largest, 9 digits are 4 decimal places throughout.
TEST(ObjWrite, SignificantDigitsOfTheLargestCoordinateForEveryCoordinate) {
  Mesh m = make_mesh(Eigen::MatrixX3d(3, 3), Eigen::MatrixX3i(1, 3));
  m.V << 1.0 / 3.0, -12345.678901234, 1e-7 / 3.0, 2, 0, -0.00004, 0, 2.5, 0;
  m.F << 0, 1, 2;
  const std::string exact = format_obj(m), short9 = format_obj(m, {.significant_digits = 9});
  EXPECT_NE(short9.find("v 0.3333 -12345.6789 0\nv 2 0 0\nv 0 2.5 0\n"), std::string::npos) << short9;
  EXPECT_LT(short9.size(), exact.size());
  const Mesh back = parse_obj(short9, "short9");
  for (Eigen::Index i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back.V(i, k), m.V(i, k), 0.5e-4 + 1e-12);
  EXPECT_EQ(parse_obj(exact, "exact").V, m.V);  // the default stays bit-exact
  // Small coordinates keep their digits: magnitude 1e-3 gives 11 decimal places.
  Mesh small = m;
  small.V << 1.0 / 3000.0, -0.00123456789012, 0, 0.002, 0, 0, 0, 0.0025, 0;
  const std::string s9 = format_obj(small, {.significant_digits = 9});
  EXPECT_NE(s9.find("v 0.00033333333 -0.00123456789 0\n"), std::string::npos) << s9;
}

}  // namespace
}  // namespace fx

namespace fx {
namespace {

TEST(ObjWrite, FormatterOfOneTopologyEqualsFormatObjForEveryShape) {
  Mesh m = test::grid_mesh(3);
  const ObjFormatter f(m, {.significant_digits = 9});
  EXPECT_EQ(f.format(m.V), format_obj(m, {.significant_digits = 9}));
  Mesh moved = m;
  moved.V.col(2).setConstant(0.5);
  EXPECT_EQ(f.format(moved.V), format_obj(moved, {.significant_digits = 9}));
  EXPECT_THROW(f.format(m.V.topRows(2)), InvalidInputError);
}

}  // namespace
}  // namespace fx
