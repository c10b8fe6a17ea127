// Batch, transfer and outputs on real data: ICT template onto ict-dev's coarse case, with broken
// targets mixed in.
#include "pipeline/batch.h"
#include "bench_cases.h"
#include "core/errors.h"
#include "core/io/file_bytes.h"
#include "core/io/gltf_io.h"
#include "core/io/mesh_io.h"
#include "detect/dlib_face_model.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

namespace fx::pipeline {
namespace {

namespace fs = std::filesystem;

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
  FX_REQUIRE_SHARED(shared);
  ASSERT_EQ(tmpl_->expressions.size(), 53u);
  test::TempDir dir;
  const fs::path case_dir = shared_ / "bench/ict-dev/ict-04-coarse-zup";
  const std::string gt = test::write_ground_truth_landmarks(case_dir, dir.file("gt.json"));
  test::write_text(dir.file("garbage.obj"), "v 0 0 0\nf 1 2 3\n");
  test::write_text(dir.file("few.json"), R"({"landmarks": {"nose_tip": [0, 0, 0]}})");
  test::write_text(dir.file("list.csv"), "mesh,landmarks,name\n" + (case_dir / "target.obj").string() + "," + gt +
                                             ",coarse\n" +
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
  const std::size_t jaw =
      std::find(tmpl_->expression_names.begin(), tmpl_->expression_names.end(), "jawOpen") - tmpl_->expression_names.begin();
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
  EXPECT_NEAR(again.outcomes[0].coverage, r.outcomes[0].coverage, 1e-12);
  EXPECT_NEAR(again.outcomes[0].severity, r.outcomes[0].severity, 1e-12);
  EXPECT_EQ(again.count(TargetStatus::Failed), 3);
  EXPECT_EQ(fs::last_write_time(coarse / "neutral.obj"), stamp);
  // A report from before the review gate (its review a list of texts) resumes with its flags.
  auto old = report;
  old["status"] = "flagged";
  old["review"] = nlohmann::json::array({"12 triangles inside-out on the target > 5"});
  test::write_text((coarse / "report.json").string(), old.dump());
  const BatchResult older = run_batch(*tmpl_, targets, nullptr, out, params);
  EXPECT_EQ(older.outcomes[0].status, TargetStatus::Skipped);
  EXPECT_NE(older.outcomes[0].reason.find("12 triangles inside-out"), std::string::npos) << older.outcomes[0].reason;
}

TEST_F(BatchRealData, ShardsMergedAreOneBatch) {
  // Three shards into one folder, merged, give the single batch's summary: the same rows in the
  // same order with the same outcomes; a missing shard or a stray split is a clear error.
  FX_REQUIRE_SHARED(shared);
  test::TempDir dir;
  const fs::path c = shared / "bench/ict-dev/ict-04-coarse-zup";
  std::string csv = "mesh,landmarks,name\n";
  for (int i = 0; i < 5; ++i)
    csv += (c / "target.obj").string() + "," + (c / "manual_landmarks.pp").string() + ",head" + std::to_string(i) + "\n";
  test::write_text(dir.file("list.csv"), csv + "broken.obj,,broken\n");
  test::write_text(dir.file("broken.obj"), "v 1 2\n");
  const std::vector<BatchTarget> all = list_targets(dir.file("list.csv"));
  BatchParams params;
  params.output = {.expressions = false, .glb = false, .preview = false};
  const BatchResult whole = run_batch(*tmpl_, all, nullptr, dir.file("whole"), params);
  const std::string out = dir.file("sharded");
  for (int k = 1; k <= 3; ++k) {
    params.shard = {k, 3};
    run_batch(*tmpl_, shard_targets(all, params.shard), nullptr, out, params);
    if (k == 2) {
      EXPECT_THROW(merge_shards(out), InvalidInputError);  // shard 3 of 3 not there yet
    }
  }
  BatchFiles files;
  const BatchResult merged = merge_shards(out, {}, &files);
  EXPECT_EQ(files.summary_json, out + "/summary.json");
  EXPECT_TRUE(fs::exists(out + "/report.html"));
  ASSERT_EQ(merged.outcomes.size(), whole.outcomes.size());
  for (std::size_t i = 0; i < whole.outcomes.size(); ++i) {
    EXPECT_EQ(merged.outcomes[i].target.name, whole.outcomes[i].target.name);
    EXPECT_EQ(merged.outcomes[i].status, whole.outcomes[i].status);
    EXPECT_EQ(merged.outcomes[i].folded_triangles, whole.outcomes[i].folded_triangles);
    EXPECT_DOUBLE_EQ(merged.outcomes[i].surface_distance_mean_iod, whole.outcomes[i].surface_distance_mean_iod);
  }
  EXPECT_EQ(merged.count(TargetStatus::Failed), 1);
  // What was merged reads back as the batch it stands for.
  const BatchResult read = read_batch_summary(out + "/summary.json");
  EXPECT_EQ(read.outcomes.size(), whole.outcomes.size());
  EXPECT_EQ(read.shard.count, 1);
  EXPECT_EQ(read_file_bytes(out + "/summary.csv").substr(0, 40),
            read_file_bytes(dir.file("whole") + "/summary.csv").substr(0, 40));
  // A summary of another split in the same folder is refused.
  test::write_text(out + "/summary-shard-1-of-2.json", read_file_bytes(out + "/summary-shard-1-of-3.json"));
  EXPECT_THROW(merge_shards(out), InvalidInputError);
}

// One worker takes the targets as listed; several take the largest files first, ties and
// unreadable files (size 0) in list order.
// "K/N" with 1 <= K <= N and nothing else, read once (the CLI's check and the batch use it).
TEST(Batch, ParseShardReadsKOfNAndNothingElse) {
  const std::optional<Shard> s = parse_shard("2/8");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->index, 2);
  EXPECT_EQ(s->count, 8);
  for (const char* bad : {"0/3", "4/3", "2/8x", "2-8", "a/b", "", "3/0", "-1/2"}) EXPECT_FALSE(parse_shard(bad)) << bad;
}

TEST(Batch, WorkersTakeTheLargestFilesFirst) {
  test::TempDir dir;
  test::write_text(dir.file("small.obj"), "v 0 0 0\n");
  test::write_text(dir.file("large.obj"), std::string(5000, '#') + "\n");
  test::write_text(dir.file("medium.obj"), std::string(300, '#') + "\n");
  test::write_text(dir.file("medium2.obj"), std::string(300, '#') + "\n");
  const std::vector<BatchTarget> t = {{"s", dir.file("small.obj"), "", 0},
                                      {"gone", dir.file("missing.obj"), "", 1},
                                      {"m", dir.file("medium.obj"), "", 2},
                                      {"l", dir.file("large.obj"), "", 3},
                                      {"m2", dir.file("medium2.obj"), "", 4}};
  EXPECT_EQ(processing_order(t, 1), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(processing_order(t, 2), (std::vector<std::size_t>{3, 2, 4, 0, 1}));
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
    for (int k = 1; k <= 4; ++k) owners[i] += in_shard("head" + std::to_string(i), {k, 4});
  EXPECT_TRUE(std::all_of(owners.begin(), owners.end(), [](int n) { return n == 1; }));
  int first = 0;
  for (int i = 0; i < 100; ++i) first += in_shard("head" + std::to_string(i), {1, 4});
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
