// Tests of src/core/io/ply_io.cpp: PLY reading and writing.
#include "core/io/ply_io.h"
#include "core/errors.h"
#include "core/io/mesh_io.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstring>

namespace fx {
namespace {

Mesh parse(const std::string& bytes) { return parse_ply(bytes, "test.ply"); }

void expect_parse_error(const std::string& bytes, const std::string& what) {
  try {
    parse(bytes);
    FAIL() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.path(), "test.ply");
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

// Appends the bytes of a value in the requested byte order.
template <class T>
void put(std::string& s, T v, bool big_endian = false) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}

TEST(PlyRead, AsciiWithPolygonAndExtraProperty) {
  const Mesh m = parse(test::kAsciiPlyQuad);
  ASSERT_EQ(m.vertex_count(), 5);
  EXPECT_EQ(m.polygons.count(), 2);
  EXPECT_EQ(m.triangle_count(), 3);
  EXPECT_DOUBLE_EQ(m.V(4, 1), 2.0);
  EXPECT_DOUBLE_EQ(m.V(4, 2), 0.25);
  EXPECT_EQ(m.F.row(2), Eigen::RowVector3i(3, 2, 4));
}

TEST(PlyRead, AsciiCrlfHeader) {
  std::string s = test::kAsciiPlyQuad;
  std::string crlf;
  for (char c : s) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_EQ(parse(crlf).triangle_count(), 3);
}

std::string binary_ply(bool big_endian, bool use_double, bool int_count, const char* index_type) {
  std::string s = "ply\nformat ";
  s += big_endian ? "binary_big_endian" : "binary_little_endian";
  s += " 1.0\nelement vertex 4\n";
  const char* t = use_double ? "double" : "float";
  s += std::string("property ") + t + " x\nproperty " + t + " y\nproperty " + t + " z\n";
  s += "property float nx\n";  // ignored
  s += "element face 2\n";
  s += std::string("property list ") + (int_count ? "int " : "uchar ") + index_type + " vertex_indices\n";
  s += "property int flags\n";                                          // ignored
  s += "element edge 1\nproperty int vertex1\nproperty int vertex2\n";  // skipped element
  s += "end_header\n";
  const double pos[4][3] = {{0, 0, 0}, {1.5, 0, 0}, {1.5, 2.25, 0}, {0, 2.25, -3.125}};
  for (const auto& p : pos) {
    for (double c : p) use_double ? put<double>(s, c, big_endian) : put<float>(s, float(c), big_endian);
    put<float>(s, 0.f, big_endian);
  }
  const int faces[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& f : faces) {
    int_count ? put<std::int32_t>(s, 3, big_endian) : put<std::uint8_t>(s, 3);
    for (int v : f) {
      if (std::string(index_type) == "uint")
        put<std::uint32_t>(s, v, big_endian);
      else if (std::string(index_type) == "ushort")
        put<std::uint16_t>(s, v, big_endian);
      else
        put<std::int32_t>(s, v, big_endian);
    }
    put<std::int32_t>(s, 99, big_endian);
  }
  put<std::int32_t>(s, 0, big_endian), put<std::int32_t>(s, 1, big_endian);
  return s;
}

class PlyBinary : public ::testing::TestWithParam<std::tuple<bool, bool, bool, const char*>> {};

TEST_P(PlyBinary, ReadsAllEncodingsAndTypes) {
  const auto [be, dbl, int_count, index_type] = GetParam();
  const Mesh m = parse(binary_ply(be, dbl, int_count, index_type));
  ASSERT_EQ(m.vertex_count(), 4);
  ASSERT_EQ(m.triangle_count(), 2);
  EXPECT_EQ(m.V.row(3), Eigen::RowVector3d(0, 2.25, -3.125));
  EXPECT_EQ(m.F.row(1), Eigen::RowVector3i(0, 2, 3));
}

INSTANTIATE_TEST_SUITE_P(Encodings, PlyBinary,
                         ::testing::Combine(::testing::Bool(), ::testing::Bool(), ::testing::Bool(),
                                            ::testing::Values("int", "uint", "ushort")));

TEST(PlyRead, RejectsEmpty) { expect_parse_error("", "empty file"); }

TEST(PlyRead, RejectsGarbage) { expect_parse_error(std::string("\x89PNG\r\n\x1a\n\0\0", 10), "not a PLY"); }

TEST(PlyRead, RejectsMissingEndHeader) { expect_parse_error("ply\nformat ascii 1.0\nelement vertex 1\n", "end_header"); }

TEST(PlyRead, RejectsUnknownFormat) {
  expect_parse_error("ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown PLY format");
}

TEST(PlyRead, RejectsUnknownType) {
  expect_parse_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", "unknown property type");
}

TEST(PlyRead, RejectsTruncatedBinary) {
  std::string s = binary_ply(false, false, false, "int");
  s.resize(s.size() - 20);
  expect_parse_error(s, "truncated");
}

TEST(PlyRead, RejectsTruncatedAscii) {
  std::string s = test::kAsciiPlyQuad;
  s.resize(s.size() - 8);
  expect_parse_error(s, "truncated");
}

TEST(PlyRead, RejectsHeaderClaimingTooFewElements) {
  std::string s = test::kAsciiPlyQuad;
  s.replace(s.find("element face 2"), 14, "element face 1");
  expect_parse_error(s, "left over");
}

TEST(PlyRead, RejectsHeaderClaimingTooManyVertices) {
  std::string s = binary_ply(false, false, false, "int");
  s.replace(s.find("element vertex 4"), 16, "element vertex 9");
  EXPECT_THROW(parse(s), ParseError);
}

TEST(PlyRead, RejectsTwoGigabyteClaimBeforeAllocating) {
  expect_parse_error(
      "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n\0\0\0\0",
      "claims");
}

TEST(PlyRead, RejectsCountAboveLimit) {
  expect_parse_error("ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nend_header\n", "limit");
}

TEST(PlyRead, RejectsIndexOutOfRange) {
  std::string s = test::kAsciiPlyQuad;
  s.replace(s.find("3 3 2 4"), 7, "3 3 2 5");
  expect_parse_error(s, "uses vertex 5");
}

TEST(PlyRead, RejectsNegativeIndex) {
  std::string s = test::kAsciiPlyQuad;
  s.replace(s.find("3 3 2 4"), 7, "3 3 2 -1");
  expect_parse_error(s, "vertex index -1");
}

TEST(PlyRead, RejectsShortFace) {
  std::string s = test::kAsciiPlyQuad;
  s.replace(s.find("3 3 2 4"), 7, "2 3 2");
  expect_parse_error(s, "needs at least 3");
}

TEST(PlyRead, RejectsNaN) {
  std::string s = test::kAsciiPlyQuad;
  s.replace(s.find("0.5 2 0.25"), 10, "0.5 nan 0.25");
  expect_parse_error(s, "non-finite");
}

TEST(PlyRead, RejectsMissingXyz) {
  expect_parse_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n", "lacks x");
}

TEST(PlyRead, RejectsNoVertices) {
  expect_parse_error(
      "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
      "no vertices");
}

TEST(PlyWrite, RoundTripAllEncodings) {
  Mesh m = test::grid_mesh(3);
  m.V(5, 2) = 0.1 + 0.2;  // a value float32 cannot hold exactly
  m.UV.resize(m.vertex_count(), 2);
  for (int v = 0; v < m.vertex_count(); ++v) m.UV.row(v) << m.V(v, 0), 1 - m.V(v, 1);
  m.polygons.uvs = m.polygons.vertices;
  for (PlyEncoding enc : {PlyEncoding::BinaryLittleEndian, PlyEncoding::BinaryBigEndian, PlyEncoding::Ascii}) {
    const Mesh r = parse(format_ply(m, {.ply_encoding = enc}));
    EXPECT_EQ(r.V, m.V);
    EXPECT_EQ(r.polygons.vertices, m.polygons.vertices);
    EXPECT_EQ(r.polygons.offsets, m.polygons.offsets);
    EXPECT_EQ(r.F, m.F);
    ASSERT_TRUE(r.polygons.has_uvs());
    for (std::size_t c = 0; c < m.polygons.uvs.size(); ++c)
      EXPECT_EQ(r.UV.row(r.polygons.uvs[c]), m.UV.row(m.polygons.uvs[c]));
  }
  const Mesh f = parse(format_ply(m, {.ply_double = false}));
  EXPECT_NEAR(f.V(5, 2), 0.3, 1e-7);
  EXPECT_NE(f.V(5, 2), m.V(5, 2));
}

TEST(PlyWrite, ViaWriteMeshByExtension) {
  test::TempDir dir;
  write_mesh(test::cube_mesh(), dir.file("c.PLY"));
  const Mesh r = read_mesh(dir.file("c.PLY"));
  EXPECT_EQ(r.F, test::cube_mesh().F);
  EXPECT_THROW(write_mesh(test::cube_mesh(), dir.file("c.stl")), InvalidInputError);
}

TEST(PlyRealData, BinaryTargetsRead) {
  FX_REQUIRE_SHARED(shared);
  const Mesh m = read_ply((shared / "bench/ict-dev/ict-02-pieces-mm/target.ply").string());
  EXPECT_EQ(m.vertex_count(), 33767);
  EXPECT_EQ(m.triangle_count(), 66180);
  const Mesh n = read_ply((shared / "bench/ict-dev/ict-07-noisy-scan/target.ply").string());
  EXPECT_EQ(n.vertex_count(), 41181);
  EXPECT_EQ(n.triangle_count(), 81621);
}

}  // namespace
}  // namespace fx
