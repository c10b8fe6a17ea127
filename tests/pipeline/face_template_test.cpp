// The template: loading, its checks, and its automatically detected landmarks' cache.
#include "pipeline/face_template.h"
#include "core/errors.h"
#include "core/geometry/point_triangle.h"
#include "core/io/mesh_io.h"
#include "detect/dlib_face_model.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace fx::pipeline {
namespace {

namespace fs = std::filesystem;

TEST(Template, RejectsAnExpressionOfAnotherTopology) {
  test::TempDir dir;
  fs::create_directories(dir.path() / "expressions");
  write_mesh(test::sphere_mesh(1, 2), dir.file("neutral.obj"));
  write_mesh(test::sphere_mesh(1, 1), (dir.path() / "expressions" / "smile.obj").string());
  test::write_text(dir.file("landmarks.json"), R"({"landmarks": {"nose_tip": 0, "chin": 1, "a": 2, "b": 3}})");
  try {
    load_template(dir.path().string());
    FAIL();
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("smile.obj"), std::string::npos) << e.what();
  }
  fs::remove(dir.path() / "expressions" / "smile.obj");
  const FaceTemplate t = load_template(dir.path().string());
  EXPECT_EQ(t.landmarks.points.size(), 4u);
  EXPECT_TRUE(std::all_of(t.skin.begin(), t.skin.end(), [](char c) { return c == 1; }));
}

TEST(Template, MissingNeutralOrLandmarksAreClearErrors) {
  test::TempDir dir;
  EXPECT_THROW(load_template(dir.path().string()), InvalidInputError);
  write_mesh(test::sphere_mesh(1, 1), dir.file("neutral.ply"));
  EXPECT_THROW(load_template(dir.path().string()), InvalidInputError);  // no landmarks
  EXPECT_THROW(load_template("/nonexistent/template"), IoError);
}

// The contacts ICT-FaceKit's expressions make, found once with the template: the blinks' lids
// meet, the mouth's contacts are left out, the lashes ride on the lids and the mouth socket (one
// of whose vertices moves on a blink) on nothing.
TEST(TemplateContacts, TheBlinksCloseTheLidsAndOnlyPiecesTouchingThemRide) {
  FX_REQUIRE_SHARED(shared);
  const FaceTemplate t = load_template((shared / "data/ict-facekit/template").string());
  const TemplateContacts& c = t.contacts;
  ASSERT_GT(c.params.touching, 0);
  ASSERT_EQ(c.pairs.size(), t.expressions.size());
  const auto pairs_of = [&](const std::string& name) {
    const auto it = std::find(t.expression_names.begin(), t.expression_names.end(), name);
    EXPECT_NE(it, t.expression_names.end()) << name;
    return c.pairs.at(static_cast<std::size_t>(it - t.expression_names.begin()));
  };
  EXPECT_GT(pairs_of("eyeBlink_L").size(), 20u);
  EXPECT_GT(pairs_of("eyeBlink_R").size(), 20u);
  EXPECT_TRUE(pairs_of("jawOpen").empty());
  EXPECT_TRUE(pairs_of("mouthClose").empty());  // the lips' contacts are not kept

  const Eigen::Vector3d mouth =
      0.5 * (t.landmarks.find("right_mouth_corner")->xyz + t.landmarks.find("left_mouth_corner")->xyz);
  const double iod = (t.landmarks.find("right_eye_outer")->xyz - t.landmarks.find("left_eye_outer")->xyz).norm();
  int riding = 0;
  for (Eigen::Index v = 0; v < t.neutral.V.rows(); ++v) {
    if (c.anchors[v] < 0) continue;
    ++riding;
    ASSERT_FALSE(t.skin[v]) << v;
    ASSERT_TRUE(c.region[c.anchors[v]]) << v;
    // Within a lash's length of the lid it rides on.
    EXPECT_LT((t.neutral.V.row(v) - t.neutral.V.row(c.anchors[v])).norm(), 0.15 * iod) << v;
    EXPECT_GT((t.neutral.V.row(v).transpose() - mouth).norm(), 0.5 * iod) << v;
  }
  EXPECT_GT(riding, 1000);  // twelve lashes of 114 vertices, the tear lines and the occlusion shells

  // Without the eyes' landmarks nothing is found, and a template without expressions has none.
  FaceTemplate blind = t;
  blind.landmarks = {};
  EXPECT_EQ(find_template_contacts(blind).params.touching, 0);
  FaceTemplate still = t;
  still.expressions.clear();
  EXPECT_TRUE(find_template_contacts(still).pairs.empty());
}

// ICT-FaceKit is left–right symmetric: nearly every skin vertex has a mirror image, the images
// pair up, and each right-side landmark's vertex has its left counterpart's as its image.
TEST(Template, MirrorImagesPairTheFacesSidesAndItsLeftAndRightLandmarks) {
  FX_REQUIRE_SHARED(shared);
  const FaceTemplate t = load_template((shared / "data/ict-facekit/template").string(), {.load_expressions = false});
  ASSERT_EQ(t.mirror.size(), static_cast<std::size_t>(t.neutral.vertex_count()));
  int skin = 0, imaged = 0, paired = 0;
  for (std::size_t v = 0; v < t.mirror.size(); ++v) {
    if (!t.skin[v]) continue;
    ++skin;
    const int m = t.mirror[v];
    if (m < 0) continue;
    ++imaged;
    paired += t.mirror[m] == static_cast<int>(v);
    EXPECT_NEAR(t.neutral.V(m, 0), -t.neutral.V(static_cast<Eigen::Index>(v), 0), 0.01);  // ICT's plane is x = 0
  }
  EXPECT_GT(imaged, 99 * skin / 100);
  EXPECT_GT(paired, 99 * imaged / 100);
  auto vertex_of = [&](const std::string& name) {
    const Landmark* l = t.landmarks.find(name);
    if (!l || l->triangle < 0) {
      ADD_FAILURE() << name << " is not a landmark on the template's triangles";
      return -1;
    }
    return nearest_corner(t.neutral.F, l->triangle, l->barycentric);
  };
  for (const auto& [right, left] : {std::pair{"right_eye_outer", "left_eye_outer"},
                                    {"right_mouth_corner", "left_mouth_corner"},
                                    {"ibug68_00", "ibug68_16"},
                                    {"ibug68_17", "ibug68_26"},
                                    {"ibug68_31", "ibug68_35"}}) {
    const int r = vertex_of(right), l = vertex_of(left);
    if (r >= 0 && l >= 0) {
      EXPECT_EQ(t.mirror[r], l) << right;
    }
  }
}

TEST(TemplateCache, DetectedTemplateLandmarksAreKeptAndReadBackExactly) {
  FX_REQUIRE_SHARED(shared);
  test::TempDir cache;
  const detect::DlibFaceModel model;
  FaceTemplate a = load_template((shared / "data/ict-facekit/template").string(), {.load_expressions = false});
  FaceTemplate b = a;
  EXPECT_FALSE(
      detect_template_landmarks(a, detect::LandmarkBackend::Dlib, &model, cache.path().string()));  // detected, then kept
  ASSERT_GE(a.auto_landmarks.points.size(), 60u);
  EXPECT_TRUE(detect_template_landmarks(b, detect::LandmarkBackend::Dlib, &model, cache.path().string()));  // read back
  ASSERT_EQ(b.auto_landmarks.points.size(), a.auto_landmarks.points.size());
  for (std::size_t i = 0; i < a.auto_landmarks.points.size(); ++i) {
    const Landmark &x = a.auto_landmarks.points[i], &y = b.auto_landmarks.points[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.xyz, y.xyz);  // bit for bit
    EXPECT_EQ(x.triangle, y.triangle);
    EXPECT_EQ(x.barycentric, y.barycentric);
    EXPECT_EQ(x.confidence, y.confidence);
  }
  // Another template (one vertex moved) does not hit the cache; a corrupt entry is redone.
  FaceTemplate c = a;
  c.neutral.V(0, 0) += 1e-9;
  c.auto_landmarks.points.clear();
  EXPECT_FALSE(detect_template_landmarks(c, detect::LandmarkBackend::Dlib, &model, cache.path().string()));
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(cache.path())) files.push_back(e.path());
  ASSERT_EQ(files.size(), 2u);
  for (const fs::path& f : files) test::write_text(f.string(), "{not json");
  EXPECT_FALSE(detect_template_landmarks(b, detect::LandmarkBackend::Dlib, &model, cache.path().string()));
  EXPECT_EQ(b.auto_landmarks.points.size(), a.auto_landmarks.points.size());
}

TEST(TemplateCache, HiddenPartsAreKeptReadBackAndRecomputedWhenSpoilt) {
  FX_REQUIRE_SHARED(shared);
  test::TempDir cache;
  const std::string dir = (shared / "data/ict-facekit/template").string();
  const FaceTemplate fresh = load_template(dir, {.load_expressions = false, .cache_dir = cache.path().string()});
  const auto hidden = std::count(fresh.hidden.begin(), fresh.hidden.end(), 1);
  EXPECT_GT(hidden, 1160);  // 1,160 on the face alone (scan_test.cpp), more behind the ears and neck
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(cache.path()))
    if (e.path().filename().string().rfind("template-exposure-", 0) == 0) files.push_back(e.path());
  ASSERT_EQ(files.size(), 1u);
  const FaceTemplate again = load_template(dir, {.load_expressions = false, .cache_dir = cache.path().string()});
  EXPECT_EQ(again.hidden, fresh.hidden);
  EXPECT_EQ(again.hidden_skin_exposure, fresh.hidden_skin_exposure);
  EXPECT_EQ(again.hidden_fringe, fresh.hidden_fringe);
  EXPECT_GT(std::count(fresh.hidden_fringe.begin(), fresh.hidden_fringe.end(), 1), 0);
  // The file is what the second load used: a vertex taken out of it is not hidden then.
  auto j = nlohmann::json::parse(std::ifstream(files[0]));
  const int dropped = j["hidden"][0][0].get<int>();
  j["hidden"].erase(0);
  test::write_text(files[0].string(), j.dump());
  const FaceTemplate edited = load_template(dir, {.load_expressions = false, .cache_dir = cache.path().string()});
  EXPECT_FALSE(edited.hidden[dropped]);
  EXPECT_EQ(std::count(edited.hidden.begin(), edited.hidden.end(), 1), hidden - 1);
  // A file without the fringe (as an older version wrote) is computed again.
  auto without_fringe = nlohmann::json::parse(std::ifstream(files[0]));
  without_fringe.erase("fringe");
  test::write_text(files[0].string(), without_fringe.dump());
  const FaceTemplate unfringed = load_template(dir, {.load_expressions = false, .cache_dir = cache.path().string()});
  EXPECT_EQ(unfringed.hidden_fringe, fresh.hidden_fringe);
  EXPECT_EQ(unfringed.hidden, fresh.hidden);
  // A spoilt file is computed again (and rewritten).
  test::write_text(files[0].string(), "{ not json");
  const FaceTemplate spoilt = load_template(dir, {.load_expressions = false, .cache_dir = cache.path().string()});
  EXPECT_EQ(spoilt.hidden, fresh.hidden);
  EXPECT_NO_THROW(nlohmann::json::parse(std::ifstream(files[0])));
  // Another threshold is another entry.
  load_template(dir, {.load_expressions = false, .hidden_below_exposure = 0.2, .cache_dir = cache.path().string()});
  int entries = 0;
  for (const auto& e : fs::directory_iterator(cache.path()))
    entries += e.path().filename().string().rfind("template-exposure-", 0) == 0;
  EXPECT_EQ(entries, 2);
}

}  // namespace
}  // namespace fx::pipeline
