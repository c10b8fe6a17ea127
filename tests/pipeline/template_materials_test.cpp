// Tests of src/pipeline/template_materials.cpp: a template's material groups as glTF materials.
#include "pipeline/template_materials.h"
#include "core/errors.h"
#include "core/io/mesh_io.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

namespace fx::pipeline {
namespace {

namespace fs = std::filesystem;

const GlbMaterial& named(const TemplateMaterials& m, const std::string& name) {
  const auto it = std::find_if(m.materials.begin(), m.materials.end(), [&](const GlbMaterial& g) { return g.name == name; });
  EXPECT_NE(it, m.materials.end()) << name;
  return *it;
}

// A folder with a two-group neutral naming `lib` (written or not) beside it.
std::string two_group_template(const test::TempDir& dir, const std::string& mtl) {
  fs::create_directories(dir.path() / "kit" / "template");
  fs::create_directories(dir.path() / "kit" / "materials");
  test::write_text((dir.path() / "kit/template/neutral.obj").string(),
                   "mtllib look.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nusemtl skin\nf 1 2 3\nusemtl veil\nf 2 4 3\n");
  if (!mtl.empty()) test::write_text((dir.path() / "kit/materials/look.mtl").string(), mtl);
  return (dir.path() / "kit/template").string();
}

TEST(TemplateMaterials, FromTheMtlTheLookFileOverridesAndShellModes) {
  test::TempDir dir;
  const std::string t = two_group_template(dir,
                                           "newmtl skin\nKd 0.5 0.4 0.3\nKs 0.7 0.7 0.7\nNs 43\n"
                                           "newmtl veil\nKd 1 1 1\nKs 0 0 0\nNs 18\n");
  const Mesh neutral = read_mesh(t + "/neutral.obj");
  test::write_text(dir.file("look.json"), R"({"materials": {"veil": {"shell": true, "opacity": 0.2}}})");
  const TemplateMaterials m = load_template_materials(neutral, t, {.look_file = dir.file("look.json")});
  EXPECT_EQ(fs::path(m.mtl_path).filename(), "look.mtl");  // found in a folder beside the template's
  ASSERT_EQ(m.materials.size(), 2u);
  EXPECT_TRUE(named(m, "skin").base_color.isApprox(Eigen::Vector3d(0.5, 0.4, 0.3)));
  // Walter et al.: Ns 43 → sqrt(sqrt(2 / 45)) ≈ 0.46 at full specular; no highlight → matte.
  EXPECT_NEAR(named(m, "skin").roughness, std::sqrt(std::sqrt(2.0 / 45.0)), 1e-9);
  EXPECT_NEAR(named(m, "veil").roughness, 1.0, 1e-9);
  EXPECT_EQ(m.shells, std::vector<std::string>{"veil"});
  EXPECT_DOUBLE_EQ(named(m, "veil").opacity, 0.2);
  EXPECT_EQ(m.triangle_material, (std::vector<int>{0, 1}));
  ASSERT_EQ(m.shipped.size(), 1u);
  EXPECT_EQ(m.shipped[0].as, "look.mtl");
  EXPECT_TRUE(m.warnings.empty());

  const TemplateMaterials dropped =
      load_template_materials(neutral, t, {.look_file = dir.file("look.json"), .shells = ShellMode::Drop});
  EXPECT_TRUE(named(dropped, "veil").drop);
  EXPECT_FALSE(named(dropped, "skin").drop);
  const TriangleLooks looks = triangle_looks(dropped, 2, Eigen::Vector3d::Zero());
  EXPECT_EQ(looks.drawn, (std::vector<char>{1, 0}));
  const TemplateMaterials opaque =
      load_template_materials(neutral, t, {.look_file = dir.file("look.json"), .shells = ShellMode::Opaque});
  EXPECT_DOUBLE_EQ(named(opaque, "veil").opacity, 1.0);
  EXPECT_FALSE(named(opaque, "veil").drop);
}

TEST(TemplateMaterials, MissingLibraryIsAWarningMalformedFilesAreErrors) {
  test::TempDir dir;
  const std::string t = two_group_template(dir, "");
  const Mesh neutral = read_mesh(t + "/neutral.obj");
  const TemplateMaterials m = load_template_materials(neutral, t);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("look.mtl"), std::string::npos) << m.warnings[0];
  EXPECT_EQ(m.materials.size(), 2u);  // default colours, one material per group still
  EXPECT_TRUE(m.shipped.empty());
  test::write_text(dir.file("bad.json"), R"({"materials": {"veil": {"opacity": 3}}})");
  try {
    load_template_materials(neutral, t, {.look_file = dir.file("bad.json")});
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
  }
  test::write_text(dir.file("bad.mtl"), "newmtl skin\nKd red\n");
  EXPECT_THROW(load_template_materials(neutral, t, {.mtl_file = dir.file("bad.mtl")}), ParseError);
  EXPECT_THROW(load_template_materials(neutral, t, {.mtl_file = dir.file("none.mtl")}), IoError);
  EXPECT_THROW(parse_shell_mode("translucent"), InvalidInputError);
  EXPECT_EQ(parse_shell_mode("drop"), ShellMode::Drop);
}

TEST(TemplateMaterials, WithoutMaterialGroupsThereAreNone) {
  const Mesh plain = test::sphere_mesh(1, 1);
  const TemplateMaterials m = load_template_materials(plain, ".");
  EXPECT_TRUE(m.materials.empty());
  EXPECT_TRUE(m.warnings.empty());
}

TEST(TemplateMaterials, IctFaceKitHasTwelveGroupsThreeShellsAndClearCorneas) {
  FX_REQUIRE_SHARED(shared);
  const std::string t = (shared / "data/ict-facekit/template").string();
  const TemplateMaterials m = load_template_materials(read_mesh(t + "/neutral.obj"), t);
  EXPECT_EQ(fs::path(m.mtl_path).filename(), "ICTFaceModelMaterial.mtl");
  EXPECT_EQ(m.look_source, "built-in");
  ASSERT_EQ(m.materials.size(), 12u + 2u);  // the groups, then the two clear corneas
  EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();
  EXPECT_EQ(m.materials[12].name, "M_ScleraLeft.clear");
  EXPECT_EQ(m.materials[13].name, "M_ScleraRight.clear");
  // The cornea: the sclera's front, over the iris — a small part of the eyeball, all in front.
  std::vector<int> rest_of_sclera, cornea;
  for (std::size_t f = 0; f < m.triangle_material.size(); ++f) {
    const int k = m.triangle_material[f];
    if (k >= 0 && m.materials[k].name == "M_ScleraLeft") rest_of_sclera.push_back(static_cast<int>(f));
    if (k == 12) cornea.push_back(static_cast<int>(f));
  }
  ASSERT_FALSE(cornea.empty());
  EXPECT_LT(cornea.size(), rest_of_sclera.size());
  const Mesh neutral = read_mesh(t + "/neutral.obj");
  double sclera_z = 0, cornea_z = 0;
  for (int f : rest_of_sclera) sclera_z += neutral.V(neutral.F(f, 0), 2) / rest_of_sclera.size();
  for (int f : cornea) cornea_z += neutral.V(neutral.F(f, 0), 2) / cornea.size();
  EXPECT_GT(cornea_z, sclera_z + 0.5);  // ICT faces +z
  std::vector<std::string> shells = m.shells;
  std::sort(shells.begin(), shells.end());
  EXPECT_EQ(shells, (std::vector<std::string>{"M_EyeBlend", "M_EyeOcclusion", "M_LacrimalFluid"}));
  for (const std::string& s : shells) EXPECT_LT(named(m, s).opacity, 0.5) << s;
  // Sclera: whiter than the skin (ICT's MTL has both at grey 0.6; the built-in look file says).
  const Eigen::Vector3d sclera = named(m, "M_ScleraLeft").base_color, skin = named(m, "M_Face").base_color;
  EXPECT_LT(sclera.maxCoeff() - sclera.minCoeff(), 0.5 * (skin.maxCoeff() - skin.minCoeff()));
  EXPECT_GT(named(m, "M_GumsTongue").base_color.x(), 3 * named(m, "M_GumsTongue").base_color.y());  // the MTL's red
}

}  // namespace
}  // namespace fx::pipeline
