// Tests of src/pipeline/visible_repair.cpp: skin seen inside-out rebuilt in the template's shape.
#include "pipeline/visible_repair.h"
#include "core/io/file_bytes.h"
#include "pipeline/face_template.h"
#include "pipeline/target.h"
#include "pipeline/target_outputs.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace fx::pipeline {
namespace {

namespace fs = std::filesystem;

class VisibleRepairTest : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    const fs::path shared = test::shared_dir();
    if (shared.empty()) return;
    tmpl_ = new FaceTemplate(load_template((shared / "data/ict-facekit/template").string()));
  }
  static void TearDownTestSuite() {
    delete tmpl_;
    tmpl_ = nullptr;
  }
  void SetUp() override {
    FX_REQUIRE_SHARED(shared);
    ASSERT_NE(tmpl_, nullptr);
  }
  // The template's face view (its own frame) and inter-ocular distance.
  static render::FaceView view(double& iod) {
    TargetResult r;
    r.fit.V = tmpl_->neutral.V;
    const Landmark* ro = tmpl_->landmarks.find("right_eye_outer");
    const Landmark* lo = tmpl_->landmarks.find("left_eye_outer");
    iod = r.interocular = (lo->xyz - ro->xyz).norm();
    return face_view(*tmpl_, r);
  }
  static FaceTemplate* tmpl_;
};
FaceTemplate* VisibleRepairTest::tmpl_ = nullptr;

TEST_F(VisibleRepairTest, TheTemplateItselfIsLeftAsItIs) {
  double iod = 0;
  const render::FaceView face = view(iod);
  const VisibleRepair r = repair_visible_inside_out(*tmpl_, tmpl_->neutral.V, tmpl_->neutral.V, face, iod);
  EXPECT_EQ(r.pixels_before, 0);
  EXPECT_TRUE(r.rebuilt.empty());
  EXPECT_EQ(r.V, tmpl_->neutral.V);
}

// The nose's tip mirrored through its tangent plane: a dent whose triangles face into the head,
// seen inside-out from the front and below. Rebuilt in the template's shape, it is a nose again;
// what lies far from it does not move.
TEST_F(VisibleRepairTest, ANoseTurnedInsideOutIsRebuiltAndTheRestStays) {
  double iod = 0;
  const render::FaceView face = view(iod);
  const Landmark* tip = tmpl_->landmarks.find("nose_tip");
  ASSERT_NE(tip, nullptr);
  const Eigen::Vector3d c = tip->xyz, n = -face.direction.normalized();  // out of the face
  Eigen::MatrixX3d dented = tmpl_->neutral.V;
  const double radius = 0.2 * iod;
  for (Eigen::Index v = 0; v < dented.rows(); ++v) {
    const Eigen::Vector3d p = dented.row(v).transpose();
    if ((p - c).norm() < radius) dented.row(v) = (p - 2 * (p - c).dot(n) * n).transpose();
  }
  const VisibleRepair r = repair_visible_inside_out(*tmpl_, dented, tmpl_->neutral.V, face, iod);
  ASSERT_GT(r.pixels_before, 200);
  EXPECT_LT(r.pixels_after, r.pixels_before / 10) << r.pixels_before << " -> " << r.pixels_after;
  ASSERT_FALSE(r.rebuilt.empty());
  EXPECT_GE(r.rounds, 1);
  double moved_far = 0, tip_error = 0;
  for (Eigen::Index v = 0; v < dented.rows(); ++v) {
    const double from_tip = (tmpl_->neutral.V.row(v).transpose() - c).norm();
    if (from_tip > 2 * radius + 8 * 0.04 * iod) moved_far = std::max(moved_far, (r.V.row(v) - dented.row(v)).norm());
  }
  EXPECT_EQ(moved_far, 0.0);  // beyond the farthest reach (three rounds: 0.04, 0.08, 0.16 IOD)
  // The tip is out in front again, near where the template has it.
  Eigen::Index tip_vertex = 0;
  (tmpl_->neutral.V.rowwise() - c.transpose()).rowwise().squaredNorm().minCoeff(&tip_vertex);
  tip_error = (r.V.row(tip_vertex) - tmpl_->neutral.V.row(tip_vertex)).norm();
  EXPECT_LT(tip_error, 0.1 * iod);
}

// The expressions' repairs on two threads are the one-thread ones, in the same order.
TEST_F(VisibleRepairTest, TwoThreadsRepairAsOneDoes) {
  FX_REQUIRE_SHARED(shared);
  const fs::path c = shared / "bench/ict-dev/ict-04-coarse-zup";
  const TargetInput input{"coarse", (c / "target.obj").string(), (c / "manual_landmarks.pp").string()};
  TargetParams one;
  TargetParams two;
  two.threads = 2;
  const TargetResult a = compute_target(*tmpl_, input, nullptr, one);
  const TargetResult b = compute_target(*tmpl_, input, nullptr, two);
  ASSERT_EQ(a.expression_repairs.size(), tmpl_->expressions.size());
  EXPECT_GT(a.repair.expressions_repaired, 0);
  EXPECT_EQ(a.repair.expressions_repaired, b.repair.expressions_repaired);
  EXPECT_EQ(a.repair.expressions_before, b.repair.expressions_before);
  ASSERT_EQ(a.review.visibility.size(), b.review.visibility.size());
  for (std::size_t k = 0; k < a.review.visibility.size(); ++k) {
    EXPECT_EQ(a.review.visibility[k].shape, b.review.visibility[k].shape);
    EXPECT_EQ(a.review.visibility[k].inside_out_pixels, b.review.visibility[k].inside_out_pixels);
  }
  for (std::size_t k = 0; k < a.expression_repairs.size(); ++k) {
    ASSERT_EQ(a.expression_repairs[k].size(), b.expression_repairs[k].size()) << tmpl_->expression_names[k];
    for (std::size_t i = 0; i < a.expression_repairs[k].size(); ++i) {
      EXPECT_EQ(a.expression_repairs[k][i].first, b.expression_repairs[k][i].first);
      EXPECT_EQ(a.expression_repairs[k][i].second, b.expression_repairs[k][i].second);
    }
  }
  EXPECT_EQ(a.fit.V, b.fit.V);
  // Written with the preview on a thread of its own beside the files: the same files.
  test::TempDir dir;
  write_target(*tmpl_, a, dir.file("one"), {.glb = false});
  write_target(*tmpl_, b, dir.file("two"), {.glb = false, .threads = 2});
  for (const char* file : {"neutral.obj", "expressions/jawOpen.obj", "preview.png"})
    EXPECT_EQ(read_file_bytes(dir.file("one/") + file), read_file_bytes(dir.file("two/") + file)) << file;
}

}  // namespace
}  // namespace fx::pipeline
