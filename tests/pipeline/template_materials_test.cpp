// Tests of src/pipeline/template_materials.cpp: a template's material groups as glTF materials.
#include "pipeline/template_materials.h"
#include "core/errors.h"
#include "core/io/mesh_io.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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
  test::write_text(dir.file("pupil.json"), R"({"materials": {"veil": {"pupil_share": 1.5}}})");
  EXPECT_THROW(load_template_materials(neutral, t, {.look_file = dir.file("pupil.json")}), ParseError);
  test::write_text(dir.file("drop.json"), R"({"materials": {"veil": {"drop": "yes"}}})");
  EXPECT_THROW(load_template_materials(neutral, t, {.look_file = dir.file("drop.json")}), ParseError);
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

// An eye made by code: a ball of radius 1 and a shell 0.03 over it that bulges, as a cornea, by
// 0.2 · (1 − θ / θ0) within θ0 = 0.45 rad of +z. Its limbus (where the bulge has fallen to
// kLimbusLevel = 0.15 of its height) is at 0.85 θ0.
std::string eye_template(const test::TempDir& dir, bool with_iris) {
  constexpr double kTheta0 = 0.45;
  std::string obj;
  int base = 1;
  auto add_ball = [&](const std::string& material, double radius, double bulge) {
    constexpr int kRings = 90, kSegments = 120;
    for (int i = 0; i <= kRings; ++i) {
      const double theta = M_PI * i / kRings;
      for (int j = 0; j < kSegments; ++j) {
        const double phi = 2 * M_PI * j / kSegments;
        const double r = radius + bulge * std::max(0.0, 1.0 - theta / kTheta0);
        obj += "v " + std::to_string(r * std::sin(theta) * std::cos(phi)) + " " +
               std::to_string(r * std::sin(theta) * std::sin(phi)) + " " + std::to_string(r * std::cos(theta)) + "\n";
      }
    }
    obj += "usemtl " + material + "\n";
    for (int i = 0; i < kRings; ++i)
      for (int j = 0; j < kSegments; ++j) {
        const int a = base + i * kSegments + j, b = base + i * kSegments + (j + 1) % kSegments;
        const int c = a + kSegments, d = b + kSegments;  // outward: counter-clockwise seen from outside
        if (i > 0) obj += "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(b) + "\n";
        if (i < kRings - 1) obj += "f " + std::to_string(b) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
      }
    base += (kRings + 1) * kSegments;
  };
  add_ball("ball", 1.0, 0.0);
  add_ball("shell", 1.03, 0.2);
  fs::create_directories(dir.path() / "eye");
  test::write_text((dir.path() / "eye/neutral.obj").string(), obj);
  test::write_text(dir.file("eye.json"), with_iris ? R"({"materials": {"shell": {"clear_over": "ball",
      "iris_color": [0.1, 0.2, 0.3], "pupil_color": [0, 0, 0], "pupil_share": 0.35}}})"
                                                   : R"({"materials": {"shell": {"clear_over": "ball"}}})");
  return (dir.path() / "eye").string();
}

// Each triangle's angle from +z (radians) among those of material `name`.
std::vector<double> angles_of(const Mesh& mesh, const TemplateMaterials& m, const std::string& name) {
  std::vector<double> out;
  for (std::size_t t = 0; t < m.triangle_material.size(); ++t) {
    const int k = m.triangle_material[t];
    if (k < 0 || m.materials[k].name != name) continue;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int j = 0; j < 3; ++j) g += mesh.V.row(mesh.F(static_cast<Eigen::Index>(t), j)).transpose() / 3.0;
    out.push_back(std::acos(g.normalized().z()));
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(TemplateMaterials, ClearCorneaIrisAndPupilFollowTheBulgeOfAnEyeMadeByCode) {
  test::TempDir dir;
  const std::string t = eye_template(dir, true);
  const Mesh neutral = read_mesh(t + "/neutral.obj");
  const TemplateMaterials m = load_template_materials(neutral, t, {.look_file = dir.file("eye.json")});
  ASSERT_EQ(m.materials.size(), 5u);  // ball, shell, shell.clear, ball.iris, ball.pupil
  EXPECT_TRUE(named(m, "ball.iris").base_color.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_TRUE(named(m, "ball.pupil").base_color.isZero());
  constexpr double kLimbus = 0.85 * 0.45, kStep = M_PI / 90;  // the construction's limbus; ring spacing
  const std::vector<double> iris = angles_of(neutral, m, "ball.iris");
  const std::vector<double> pupil = angles_of(neutral, m, "ball.pupil");
  const std::vector<double> clear = angles_of(neutral, m, "shell.clear");
  const std::vector<double> sclera = angles_of(neutral, m, "shell");
  ASSERT_FALSE(iris.empty());
  ASSERT_FALSE(pupil.empty());
  ASSERT_FALSE(clear.empty());
  // The iris: a ring from the pupil out to the limbus (within a ring of the mesh).
  EXPECT_NEAR(iris.back(), kLimbus, 1.5 * kStep);
  EXPECT_NEAR(iris.front(), 0.35 * kLimbus, 1.5 * kStep);
  // The pupil: the middle, and the far half of the ball (seen through an opening in an iris).
  for (double a : pupil) EXPECT_TRUE(a < 0.35 * kLimbus + kStep || a > M_PI / 2) << a;
  // The clear cap: a round cap reaching 15 % past the limbus; the rest of the shell stays opaque.
  EXPECT_NEAR(clear.back(), 1.15 * kLimbus, 1.5 * kStep);
  EXPECT_LT(clear.front(), kStep);
  EXPECT_GT(sclera.front(), clear.back() - 1e-9);

  // Without iris_color: the clear cap only, the ball keeps its own colour.
  const std::string plain = eye_template(dir, false);
  const TemplateMaterials n =
      load_template_materials(read_mesh(plain + "/neutral.obj"), plain, {.look_file = dir.file("eye.json")});
  EXPECT_EQ(n.materials.size(), 3u);
}

TEST(TemplateMaterials, IctFaceKitHasTwelveGroupsThreeShellsClearCorneasIrisesAndNoLashes) {
  FX_REQUIRE_SHARED(shared);
  const std::string t = (shared / "data/ict-facekit/template").string();
  const Mesh neutral = read_mesh(t + "/neutral.obj");
  const TemplateMaterials m = load_template_materials(neutral, t);
  EXPECT_EQ(fs::path(m.mtl_path).filename(), "ICTFaceModelMaterial.mtl");
  EXPECT_EQ(m.look_source, "built-in");
  ASSERT_EQ(m.materials.size(), 12u + 2u * 3u);  // the groups, then per eye its clear cornea, iris and pupil
  EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();
  EXPECT_EQ(m.materials[12].name, "M_ScleraLeft.clear");
  EXPECT_EQ(m.materials[13].name, "M_IrisLeft.iris");
  EXPECT_EQ(m.materials[14].name, "M_IrisLeft.pupil");
  EXPECT_EQ(m.materials[15].name, "M_ScleraRight.clear");
  // Lash cards, meant for an alpha texture ICT does not ship, are left out (they drew dark bands).
  EXPECT_TRUE(named(m, "M_EyeLashes").drop);
  // The cornea: the sclera's front, over the iris — a small part of the eyeball, all in front;
  // the iris a disc beneath it, its pupil in the middle.
  auto of = [&](const std::string& name) {
    std::vector<int> out;
    for (std::size_t f = 0; f < m.triangle_material.size(); ++f) {
      const int k = m.triangle_material[f];
      if (k >= 0 && m.materials[k].name == name) out.push_back(static_cast<int>(f));
    }
    return out;
  };
  auto mean = [&](const std::vector<int>& triangles) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int f : triangles) g += neutral.V.row(neutral.F(f, 0)).transpose() / static_cast<double>(triangles.size());
    return g;
  };
  auto spread = [&](const std::vector<int>& triangles) {  // largest distance from their mean, across z
    const Eigen::Vector3d g = mean(triangles);
    double r = 0;
    for (int f : triangles) r = std::max(r, (neutral.V.row(neutral.F(f, 0)).transpose() - g).head<2>().norm());
    return r;
  };
  const std::vector<int> rest_of_sclera = of("M_ScleraLeft"), cornea = of("M_ScleraLeft.clear");
  ASSERT_FALSE(cornea.empty());
  EXPECT_LT(cornea.size(), rest_of_sclera.size());
  EXPECT_GT(mean(cornea).z(), mean(rest_of_sclera).z() + 0.5);  // ICT faces +z
  std::vector<int> iris = of("M_IrisLeft.iris"), front_pupil;
  for (int f : of("M_IrisLeft.pupil"))
    if (neutral.V(neutral.F(f, 0), 2) > mean(iris).z() - 0.3) front_pupil.push_back(f);
  ASSERT_FALSE(iris.empty());
  ASSERT_FALSE(front_pupil.empty());
  // An iris about a third of the eyeball across (ICT's ball: 2.8 cm; a human's is 2.4 with an
  // iris of 1.2, but ICT's opening is the size of a human one, 3 cm, so its iris is 40 % of it).
  EXPECT_GT(spread(iris) / spread(rest_of_sclera), 0.25);
  EXPECT_LT(spread(iris) / spread(rest_of_sclera), 0.5);
  EXPECT_LT(spread(front_pupil), 0.5 * spread(iris));
  EXPECT_LT((mean(front_pupil) - mean(iris)).head<2>().norm(), 0.05);
  std::vector<std::string> shells = m.shells;
  std::sort(shells.begin(), shells.end());
  EXPECT_EQ(shells, (std::vector<std::string>{"M_EyeBlend", "M_EyeOcclusion", "M_LacrimalFluid"}));
  for (const std::string& s : shells) EXPECT_LT(named(m, s).opacity, 0.5) << s;
  // Sclera: whiter than the skin (ICT's MTL has both at grey 0.6; the built-in look file says).
  const Eigen::Vector3d sclera = named(m, "M_ScleraLeft").base_color, skin = named(m, "M_Face").base_color;
  EXPECT_LT(sclera.maxCoeff() - sclera.minCoeff(), 0.5 * (skin.maxCoeff() - skin.minCoeff()));
  EXPECT_GT(named(m, "M_GumsTongue").base_color.x(), 3 * named(m, "M_GumsTongue").base_color.y());  // the MTL's red
  // The iris a colour, not black, and unlike the skin.
  const Eigen::Vector3d irises = named(m, "M_IrisLeft.iris").base_color;
  EXPECT_GT(irises.maxCoeff(), 0.1);
  EXPECT_GT(irises.z(), irises.x());
}

}  // namespace
}  // namespace fx::pipeline
