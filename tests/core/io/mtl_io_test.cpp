// Tests of src/core/io/mtl_io.cpp: Wavefront material libraries.
#include "core/io/mtl_io.h"
#include "core/errors.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx {
namespace {

TEST(Mtl, ReadsColoursShininessOpacityAndMaps) {
  const std::vector<MtlMaterial> m = parse_mtl(
      "# two materials\r\n"
      "newmtl M_Face\nillum 4\nKd 0.60 0.50 0.40\nKa 0 0 0\nKs 0.05 0.05 0.05\nNs 18.00\nTf 1 1 1\n"
      "newmtl glass\n  Kd 0.3\nTr 0.75\nmap_Kd -s 1 1 1 -bm 0.5 textures/glass.png\n"
      "newmtl veil\nd -halo 0.25\nmap_Kd -clamp on -o 0.5 my skin.jpg\n",
      "test.mtl");
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].name, "M_Face");
  EXPECT_TRUE(m[0].diffuse.isApprox(Eigen::Vector3d(0.6, 0.5, 0.4)));
  EXPECT_TRUE(m[0].specular.isApprox(Eigen::Vector3d::Constant(0.05)));
  EXPECT_DOUBLE_EQ(m[0].shininess, 18.0);
  EXPECT_DOUBLE_EQ(m[0].opacity, 1.0);
  EXPECT_TRUE(m[0].diffuse_map.empty());
  EXPECT_TRUE(m[1].diffuse.isApprox(Eigen::Vector3d::Constant(0.3)));  // one value: grey
  EXPECT_DOUBLE_EQ(m[1].opacity, 0.25);
  EXPECT_EQ(m[1].diffuse_map, "textures/glass.png");
  EXPECT_DOUBLE_EQ(m[2].opacity, 0.25);
  EXPECT_EQ(m[2].diffuse_map, "my skin.jpg");  // options of one and of fewer than three numbers; a blank in the name
}

TEST(Mtl, ErrorsNameTheFileAndLine) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"Kd 1 1 1\n", "before any newmtl"},
      {"newmtl a\nKd 1 x 1\n", "Kd"},
      {"newmtl a\nKd 1.5 1 1\n", "outside"},
      {"newmtl a\nd 2\n", "outside"},
      {"newmtl\n", "without a name"},
      {"newmtl a\nnewmtl a\n", "twice"},
      {"newmtl a\nmap_Kd -s 1 1 1\n", "file name"},
  };
  for (const auto& [text, problem] : bad) {
    try {
      parse_mtl(text, "bad.mtl");
      FAIL() << text;
    } catch (const ParseError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("bad.mtl:"), std::string::npos) << what;
      EXPECT_NE(what.find(problem), std::string::npos) << what;
      EXPECT_TRUE(e.line().has_value()) << what;
    }
  }
}

TEST(Mtl, ReadsTheIctTemplatesLibrary) {
  FX_REQUIRE_SHARED(shared);
  const std::vector<MtlMaterial> m = read_mtl((shared / "data/ict-facekit/FaceXModel/ICTFaceModelMaterial.mtl").string());
  ASSERT_EQ(m.size(), 12u);
  int gums = 0;
  for (const MtlMaterial& x : m)
    if (x.name == "M_GumsTongue") {
      ++gums;
      EXPECT_GT(x.diffuse.x(), 3 * x.diffuse.y());  // red
    }
  EXPECT_EQ(gums, 1);
  EXPECT_THROW(read_mtl((shared / "data/no-such.mtl").string()), IoError);
}

}  // namespace
}  // namespace fx
