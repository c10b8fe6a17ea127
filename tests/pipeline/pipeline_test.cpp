#include "core/errors.h"
#include "core/io/landmark_io.h"
#include "core/io/mesh_io.h"
#include "core/landmarks.h"
#include "pipeline/face_template.h"
#include "pipeline/fit_target.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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

TEST(FitTargetRealData, ManualLandmarksFitLiesOnTheTargetInTemplateTopology) {
  const auto shared = test::shared_dir();
  if (shared.empty()) return;
  const FaceTemplate tmpl = load_template((shared / "data/ict-facekit/template").string(), {.load_expressions = false});
  EXPECT_EQ(tmpl.landmarks.points.size(), 68u);
  EXPECT_EQ(std::count(tmpl.skin.begin(), tmpl.skin.end(), 1), 14062);
  // The case's ground-truth landmarks (its 68 template vertices in gt_neutral.obj) as a file.
  const std::string cdir = (shared / "bench/ict-dev/ict-01-scan-cm").string();
  const Mesh gt = read_mesh(cdir + "/gt_neutral.obj");
  std::ifstream cj(cdir + "/case.json");
  const auto c = nlohmann::json::parse(cj);
  test::TempDir dir;
  nlohmann::json lm;
  const auto ids = c["landmarks68_template_vertices"];
  for (int k = 0; k < 68; ++k) {
    const int v = ids[k].get<int>();
    lm["landmarks"][ibug_name(k)] = {gt.V(v, 0), gt.V(v, 1), gt.V(v, 2)};
  }
  test::write_text(dir.file("gt.json"), lm.dump());
  const TargetJob job{"ict-01", cdir + "/target.obj", dir.file("gt.json"), dir.file("out")};
  const FitTargetParams params;  // named: GCC 12 warns (falsely) on the temporary's vectors
  const FitTargetResult r = fit_target(tmpl, job, nullptr, params);
  const Mesh fitted = read_mesh(dir.file("out/neutral.obj"));
  EXPECT_EQ(fitted.vertex_count(), tmpl.neutral.vertex_count());
  EXPECT_EQ(fitted.polygons.vertices, tmpl.neutral.polygons.vertices);
  EXPECT_EQ(fitted.UV, tmpl.neutral.UV);
  EXPECT_EQ(fitted.groups, tmpl.neutral.groups);
  EXPECT_TRUE(fs::exists(dir.file("out/report.json")));
  EXPECT_TRUE(fs::exists(dir.file("out/landmarks.json")));
  // Fit error over the narrow face (vertices 0-6705) against the ground truth, in mm (cm x 10).
  double sum = 0;
  for (int v = 0; v < 6706; ++v) sum += (fitted.V.row(v) - gt.V.row(v)).norm() * 10;
  EXPECT_LT(sum / 6706, 1.2);  // measured 0.85
  EXPECT_LT(r.fit.mean_distance * 10, 0.05);  // skin on the target surface
  EXPECT_NEAR(r.fit.similarity.scale, 1.0, 0.05);  // a new person: head size differs by a few %
  // Every template landmark lands on this whole target.
  EXPECT_EQ(r.fitted_landmarks.points.size(), 68u);
}

TEST(FitTargetRealData, FittedLandmarksBeyondACropAreLeftOut) {
  // ict-01 cut 1 cm below the mouth: the template's chin and lower jaw points have no target to
  // land on (they follow the warp) and must not be reported; eyes and nose must.
  const auto shared = test::shared_dir();
  if (shared.empty()) return;
  const FaceTemplate tmpl = load_template((shared / "data/ict-facekit/template").string(), {.load_expressions = false});
  const std::string cdir = (shared / "bench/ict-dev/ict-01-scan-cm").string();
  const Mesh gt = read_mesh(cdir + "/gt_neutral.obj");
  std::ifstream cj(cdir + "/case.json");
  const auto c = nlohmann::json::parse(cj);
  const auto ids = c["landmarks68_template_vertices"];
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = c["similarity"]["rotation"][i][j].get<double>();
  const Eigen::Vector3d up = R.col(1);  // the template's +Y in the target frame
  const Eigen::Vector3d mouth = gt.V.row(ids[48].get<int>()).transpose();
  test::TempDir dir;
  nlohmann::json lm;
  for (const char* name : {"right_eye_outer", "right_eye_inner", "left_eye_inner", "left_eye_outer", "nose_tip", "subnasale"}) {
    const int v = ids[*ibug_index(name)].get<int>();
    lm["landmarks"][name] = {gt.V(v, 0), gt.V(v, 1), gt.V(v, 2)};
  }
  test::write_text(dir.file("upper.json"), lm.dump());
  const Mesh target = read_mesh(cdir + "/target.obj");
  std::vector<Eigen::Vector3i> kept;
  for (int t = 0; t < target.triangle_count(); ++t) {
    bool above = true;
    for (int k = 0; k < 3; ++k) above = above && (target.V.row(target.F(t, k)).transpose() - mouth).dot(up) > -1.0;
    if (above) kept.push_back(target.F.row(t).transpose());
  }
  Mesh cropped;
  cropped.V = target.V;
  cropped.F.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t t = 0; t < kept.size(); ++t) cropped.F.row(static_cast<Eigen::Index>(t)) = kept[t].transpose();
  write_mesh(cropped, dir.file("cropped.obj"));
  FitTargetParams params;
  params.output.expressions = false;
  const FitTargetResult r = fit_target(tmpl, {"cropped", dir.file("cropped.obj"), dir.file("upper.json"), ""}, nullptr, params);
  EXPECT_EQ(r.fitted_landmarks.find("chin"), nullptr);
  EXPECT_EQ(r.fitted_landmarks.find("ibug68_07"), nullptr);
  for (const char* name : {"right_eye_outer", "left_eye_outer", "nose_tip", "subnasale"}) EXPECT_NE(r.fitted_landmarks.find(name), nullptr) << name;
  // What is reported lies on what is left of the target (above the cut, up to the 0.05 IOD gate).
  for (const Landmark& l : r.fitted_landmarks.points) EXPECT_GT((l.xyz - mouth).dot(up), -1.0 - 0.05 * r.interocular) << l.name;
  EXPECT_LT(r.fitted_landmarks.points.size(), 68u);
}

}  // namespace
}  // namespace fx::pipeline
