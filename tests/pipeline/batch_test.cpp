// Batch, transfer and outputs on real data: ICT template onto ict-dev's coarse case, with broken
// targets mixed in.
#include "core/errors.h"
#include "core/io/file_bytes.h"
#include "core/io/gltf_io.h"
#include "core/io/mesh_io.h"
#include "detect/dlib_face_model.h"
#include "pipeline/batch.h"
#include "pipeline/compare.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <cmath>
#include <set>

namespace fx::pipeline {
namespace {

namespace fs = std::filesystem;

// The case's 68 ground-truth landmarks (template landmark vertices of gt_neutral.obj) as a file.
std::string ground_truth_landmarks(const fs::path& case_dir, const std::string& out) {
  const Mesh gt = read_mesh((case_dir / "gt_neutral.obj").string());
  std::ifstream cj(case_dir / "case.json");
  const auto c = nlohmann::json::parse(cj);
  nlohmann::json lm;
  for (int k = 0; k < 68; ++k) {
    const int v = c["landmarks68_template_vertices"][k].get<int>();
    lm["landmarks"][ibug_name(k)] = {gt.V(v, 0), gt.V(v, 1), gt.V(v, 2)};
  }
  test::write_text(out, lm.dump());
  return out;
}

class BatchRealData : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    shared_ = test::shared_dir();
    if (shared_.empty()) return;
    tmpl_ = new FaceTemplate(load_template((shared_ / "data/ict-facekit/template").string()));
  }
  static void TearDownTestSuite() { delete tmpl_; }
  static inline fs::path shared_;
  static inline FaceTemplate* tmpl_ = nullptr;
};

TEST_F(BatchRealData, GoodTargetsAreDoneBrokenOnesFailAndTheBatchGoesOn) {
  if (shared_.empty()) return;
  ASSERT_EQ(tmpl_->expressions.size(), 53u);
  test::TempDir dir;
  const fs::path case_dir = shared_ / "bench/ict-dev/ict-04-coarse-zup";
  const std::string gt = ground_truth_landmarks(case_dir, dir.file("gt.json"));
  test::write_text(dir.file("garbage.obj"), "v 0 0 0\nf 1 2 3\n");
  test::write_text(dir.file("few.json"), R"({"landmarks": {"nose_tip": [0, 0, 0]}})");
  test::write_text(dir.file("list.csv"),
                   "mesh,landmarks,name\n" + (case_dir / "target.obj").string() + "," + gt + ",coarse\n" +
                       "garbage.obj,gt.json\n"
                       "missing.ply,gt.json\n" +
                       (case_dir / "target.obj").string() + ",few.json,too-few-landmarks\n");
  const std::vector<BatchTarget> targets = list_targets(dir.file("list.csv"));
  ASSERT_EQ(targets.size(), 4u);
  EXPECT_EQ(targets[1].name, "garbage");
  EXPECT_EQ(targets[1].mesh, dir.file("garbage.obj"));  // relative to the CSV

  const std::string out = dir.file("out");
  BatchParams params;
  params.threads = 2;
  int calls = 0;
  params.progress = [&](const BatchProgress& p, const TargetOutcome&) {
    ++calls;
    EXPECT_EQ(p.done + p.failed + p.skipped + p.remaining, 4);
  };
  const BatchResult r = run_batch(*tmpl_, targets, nullptr, out, params);
  write_batch_summary(r, out);
  EXPECT_EQ(calls, 4);
  ASSERT_EQ(r.outcomes.size(), 4u);
  EXPECT_NE(r.outcomes[0].status, TargetStatus::Failed) << r.outcomes[0].reason;
  EXPECT_EQ(r.outcomes[1].status, TargetStatus::Failed);
  EXPECT_NE(r.outcomes[1].reason.find("garbage.obj"), std::string::npos) << r.outcomes[1].reason;
  EXPECT_EQ(r.outcomes[2].status, TargetStatus::Failed);
  EXPECT_NE(r.outcomes[2].reason.find("missing.ply"), std::string::npos) << r.outcomes[2].reason;
  EXPECT_EQ(r.outcomes[3].status, TargetStatus::Failed);
  EXPECT_NE(r.outcomes[3].reason.find("landmark pairs"), std::string::npos) << r.outcomes[3].reason;
  // Failed targets leave nothing behind; the good one is complete.
  for (const char* name : {"garbage", "missing", "too-few-landmarks"}) EXPECT_FALSE(fs::exists(out + "/" + name)) << name;
  int entries = 0;
  for (const auto& e : fs::directory_iterator(out)) entries += e.path().filename().string()[0] == '.';
  EXPECT_EQ(entries, 0);  // no staging folder left

  const fs::path coarse = fs::path(out) / "coarse";
  const Mesh neutral = read_mesh((coarse / "neutral.obj").string());
  EXPECT_EQ(neutral.polygons.vertices, tmpl_->neutral.polygons.vertices);
  std::set<std::string> written;
  for (const auto& e : fs::directory_iterator(coarse / "expressions")) written.insert(e.path().stem().string());
  EXPECT_EQ(written, std::set<std::string>(tmpl_->expression_names.begin(), tmpl_->expression_names.end()));

  // Expression = fitted neutral + motion rotated and scaled by the fitted similarity (the
  // template's motion length times the similarity's scale, to OBJ precision).
  const auto report = nlohmann::json::parse(read_file_bytes((coarse / "report.json").string()));
  const double scale = report["similarity"]["scale"].get<double>();
  EXPECT_EQ(report["expressions"].get<int>(), 53);
  const std::size_t jaw = std::find(tmpl_->expression_names.begin(), tmpl_->expression_names.end(), "jawOpen") -
                          tmpl_->expression_names.begin();
  ASSERT_LT(jaw, tmpl_->expression_names.size());
  const Mesh open = read_mesh((coarse / "expressions" / "jawOpen.obj").string());
  const Eigen::VectorXd fitted_motion = (open.V - neutral.V).rowwise().norm();
  const Eigen::VectorXd template_motion = (tmpl_->expressions[jaw].V - tmpl_->neutral.V).rowwise().norm();
  EXPECT_GT(template_motion.maxCoeff(), 1.0);  // cm: the jaw moves
  EXPECT_LT((fitted_motion - scale * template_motion).cwiseAbs().maxCoeff(), 1e-3 * scale);

  // The .glb: the fitted neutral and 53 named morph targets matching the OBJs.
  const GlbContents g = read_glb((coarse / "coarse.glb").string());
  EXPECT_EQ(g.source_vertex_count, neutral.vertex_count());
  EXPECT_EQ(g.target_names, tmpl_->expression_names);
  ASSERT_EQ(g.deltas.size(), 53u);
  EXPECT_LT((g.V.topRows(neutral.vertex_count()) - neutral.V).cwiseAbs().maxCoeff(), 1e-3 * scale);
  EXPECT_LT((g.deltas[jaw].topRows(neutral.vertex_count()) - (open.V - neutral.V)).cwiseAbs().maxCoeff(), 1e-3 * scale);

  // Summary: one row per target, status and reason.
  const auto summary = nlohmann::json::parse(read_file_bytes(out + "/summary.json"));
  EXPECT_EQ(summary["targets"].get<int>(), 4);
  EXPECT_EQ(summary["failed"].get<int>(), 3);
  EXPECT_EQ(summary["rows"][1]["status"].get<std::string>(), "failed");
  const std::string csv = read_file_bytes(out + "/summary.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);

  // Resume: the complete target is skipped, not redone.
  const auto stamp = fs::last_write_time(coarse / "neutral.obj");
  const BatchResult again = run_batch(*tmpl_, targets, nullptr, out, params);
  EXPECT_EQ(again.outcomes[0].status, TargetStatus::Skipped);
  EXPECT_NEAR(again.outcomes[0].surface_distance_mean_iod, r.outcomes[0].surface_distance_mean_iod, 1e-12);
  EXPECT_EQ(again.count(TargetStatus::Failed), 3);
  EXPECT_EQ(fs::last_write_time(coarse / "neutral.obj"), stamp);
}

TEST_F(BatchRealData, CompareOfIdenticalLandmarksIsZero) {
  if (shared_.empty()) return;
  test::TempDir dir;
  const fs::path case_dir = shared_ / "bench/ict-dev/ict-04-coarse-zup";
  const std::string gt = ground_truth_landmarks(case_dir, dir.file("gt.json"));
  FitTargetParams p;
  p.output.expressions = false;
  const FitTargetResult a = fit_target(*tmpl_, {"a", (case_dir / "target.obj").string(), gt, ""}, nullptr, p);
  EXPECT_FALSE(fs::exists(dir.file("a")));  // no out_dir: nothing written
  const FitComparison same = compare_fits(*tmpl_, a, a);
  EXPECT_EQ(same.landmarks.size(), 68u);
  EXPECT_EQ(same.landmark_mean, 0.0);
  EXPECT_EQ(same.neutral_max, 0.0);
  EXPECT_EQ(same.expressions_max, 0.0);
  EXPECT_EQ(same.expressions, 53);
  // The template's 68 landmarks, refined by the fit, lie near the given (true) ones.
  for (const LandmarkDifference& d : same.landmarks) EXPECT_GE(d.fitted_distance, 0.0) << d.name;
  EXPECT_LT(same.fitted_landmark_mean, 0.1 * same.interocular);
  // Moving one landmark by 1 unit shows up in that landmark only; the refined points are the
  // automatic side's fitted landmarks.
  FitTargetResult b = a;
  b.landmarks.points[30].xyz.x() += 1.0;
  b.fitted_landmarks = a.landmarks;
  b.fit.V.array() += 0.5;
  const FitComparison moved = compare_fits(*tmpl_, b, a);
  EXPECT_NEAR(moved.landmarks[30].distance, 1.0, 1e-12);
  EXPECT_NEAR(moved.landmark_mean, 1.0 / 68, 1e-12);
  EXPECT_EQ(moved.fitted_landmark_mean, 0.0);
  EXPECT_NEAR(moved.neutral_mean, 0.5 * std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(moved.expressions_max, 0.5 * std::sqrt(3.0), 1e-9);
}

TEST(Batch, ListsAFolderWithUniqueNamesAndShardsPartitionIt) {
  test::TempDir dir;
  for (const char* f : {"b.obj", "a.obj", "a.ply", "notes.txt"}) test::write_text(dir.file(f), "");
  const std::vector<BatchTarget> t = list_targets(dir.path().string());
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].name, "a_obj");
  EXPECT_EQ(t[1].name, "a_ply");
  EXPECT_EQ(t[2].name, "b");
  std::vector<int> owners(100, 0);
  for (int i = 0; i < 100; ++i)
    for (int k = 1; k <= 4; ++k) owners[i] += in_shard("head" + std::to_string(i), k, 4);
  EXPECT_TRUE(std::all_of(owners.begin(), owners.end(), [](int n) { return n == 1; }));
  int first = 0;
  for (int i = 0; i < 100; ++i) first += in_shard("head" + std::to_string(i), 1, 4);
  EXPECT_GT(first, 10);  // roughly a quarter, not all in one shard
  EXPECT_LT(first, 40);
  EXPECT_THROW(list_targets(dir.file("none")), IoError);
  test::TempDir empty;
  EXPECT_THROW(list_targets(empty.path().string()), InvalidInputError);
  test::write_text(dir.file("bad.csv"), "a.obj,x.json,../escape\n");
  EXPECT_THROW(list_targets(dir.file("bad.csv")), ParseError);
}

}  // namespace
}  // namespace fx::pipeline

namespace fx::pipeline {
namespace {

TEST(TemplateCache, DetectedTemplateLandmarksAreKeptAndReadBackExactly) {
  const auto shared = test::shared_dir();
  if (shared.empty()) return;
  test::TempDir cache;
  const detect::DlibFaceModel model;
  FaceTemplate a = load_template((shared / "data/ict-facekit/template").string(), {.load_expressions = false});
  FaceTemplate b = a;
  EXPECT_FALSE(detect_template_landmarks(a, detect::LandmarkBackend::Dlib, &model, cache.path().string()));  // detected, then kept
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

namespace fx::pipeline {
namespace {

// The template as a target from "another tool": in mm, Z-up and turned 25° about its up axis,
// moved, with its quads, groups and every inner piece (eyes, teeth, lashes) as separate parts.
// Automatic landmarks on both sides must bring the template back onto itself.
TEST(SelfFit, TheTemplateInAnotherUnitPoseAndLayoutIsRecovered) {
  const auto shared = test::shared_dir();
  if (shared.empty()) return;
  FaceTemplate tmpl = load_template((shared / "data/ict-facekit/template").string());
  const detect::DlibFaceModel model;
  test::TempDir cache, dir;
  detect_template_landmarks(tmpl, detect::LandmarkBackend::Dlib, &model, cache.path().string());
  Similarity S;
  S.scale = 10;  // cm → mm
  S.R = (Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(25 * M_PI / 180, Eigen::Vector3d::UnitY()))
            .toRotationMatrix();  // Z-up, yawed
  S.t = Eigen::Vector3d(250, -40, 1200);
  Mesh target = tmpl.neutral;
  target.V = S.apply(tmpl.neutral.V);
  write_mesh(target, dir.file("head_mm.obj"));

  FitTargetParams p;
  p.output.preview = false;
  const FitTargetResult r = fit_target(tmpl, {"head_mm", dir.file("head_mm.obj"), "", dir.file("out")}, &model, p);
  EXPECT_EQ(r.landmarks_source, "auto");
  EXPECT_NEAR(r.fit.similarity.scale, 10.0, 0.01);  // measured 10.0002
  const double angle = Eigen::AngleAxisd(Eigen::Matrix3d(r.fit.similarity.R.transpose() * S.R)).angle() * 180 / M_PI;
  EXPECT_LT(angle, 0.3);  // measured 0.04°
  double sum = 0, worst = 0;
  int n = 0;
  for (Eigen::Index v = 0; v < tmpl.neutral.V.rows(); ++v)
    if (tmpl.skin[v] && v < 6706) {  // the narrow face
      const double d = (r.fit.V.row(v) - target.V.row(v)).norm();
      sum += d, worst = std::max(worst, d), ++n;
    }
  // Measured: mean 0.08 mm, max 0.45 mm (the two poses' renders differ a little).
  EXPECT_LT(sum / n, 0.25);
  EXPECT_LT(worst, 1.5);
  EXPECT_EQ(r.fit.folded_after, 0);
  // Expressions ride along in the target's unit and pose.
  const Mesh jaw = read_mesh(dir.file("out/expressions/jawOpen.obj"));
  const std::size_t k = std::find(tmpl.expression_names.begin(), tmpl.expression_names.end(), "jawOpen") - tmpl.expression_names.begin();
  const Eigen::MatrixX3d expected = S.apply(tmpl.expressions[k].V);
  double jaw_sum = 0;
  for (int v = 0; v < 6706; ++v) jaw_sum += (jaw.V.row(v) - expected.row(v)).norm();
  EXPECT_LT(jaw_sum / 6706, 0.25);  // measured 0.08 mm
}

}  // namespace
}  // namespace fx::pipeline
