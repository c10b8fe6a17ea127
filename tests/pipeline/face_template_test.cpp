// The template: loading, its checks, and its automatically detected landmarks' cache.
#include "pipeline/face_template.h"
#include "core/errors.h"
#include "core/io/mesh_io.h"
#include "detect/dlib_face_model.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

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

}  // namespace
}  // namespace fx::pipeline
