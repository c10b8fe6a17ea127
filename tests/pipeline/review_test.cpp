// Tests of pipeline/review.cpp: face regions, and the gate on a labelled set of fits that are
// wrong by construction (made here from a dev case), each of which must be flagged for its reason,
// while the same case fitted right passes.
#include "pipeline/review.h"
#include "core/geometry/closest_point.h"
#include "core/geometry/measures.h"
#include "core/io/mesh_io.h"
#include "pipeline/target.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>

namespace fx::pipeline {
namespace {

namespace fs = std::filesystem;

TEST(FaceRegions, TrianglesTakeTheGroupOfTheirNearestLandmarkAndFarOnesAreTheSide) {
  // A flat "face": landmarks on a line, x across. Jaw ends at x = ±1, eyes' outer corners ±0.5.
  LandmarkSet l;
  l.points.push_back({ibug_name(0), {-1, 0, 0}});
  l.points.push_back({ibug_name(16), {1, 0, 0}});
  l.points.push_back({ibug_name(36), {-0.5, 0, 0}});
  l.points.push_back({ibug_name(45), {0.5, 0, 0}});
  l.points.push_back({ibug_name(30), {0, 0, 0}});    // the nose tip
  l.points.push_back({ibug_name(8), {0, -0.2, 0}});  // the chin
  // Small triangles centred at: the nose tip, the chin, the left eye corner, between them far
  // from every landmark (rest), beyond the jaw's end (side).
  const std::vector<Eigen::Vector3d> centres = {{0, 0.01, 0}, {0, -0.21, 0}, {0.49, 0, 0}, {0.25, 0.3, 0}, {1.2, 0, 0}};
  Eigen::MatrixX3d V(3 * centres.size(), 3);
  Eigen::MatrixX3i F(centres.size(), 3);
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(3 * i);
    V.row(r) = centres[i] + Eigen::Vector3d(-0.01, -0.01, 0);
    V.row(r + 1) = centres[i] + Eigen::Vector3d(0.01, -0.01, 0);
    V.row(r + 2) = centres[i] + Eigen::Vector3d(0, 0.02, 0);
    F.row(static_cast<Eigen::Index>(i)) << static_cast<int>(r), static_cast<int>(r + 1), static_cast<int>(r + 2);
  }
  const std::vector<int> regions = face_regions(V, F, l, /*near_iod=*/0.2, /*side_iod=*/0.6);
  const std::vector<int> expected = {static_cast<int>(FaceRegion::Nose), static_cast<int>(FaceRegion::Chin),
                                     static_cast<int>(FaceRegion::Lids), static_cast<int>(FaceRegion::Rest),
                                     static_cast<int>(FaceRegion::EarsSide)};
  EXPECT_EQ(regions, expected);
  // Without the jaw's ends, nothing is placed.
  LandmarkSet no_jaw = l;
  no_jaw.points.erase(no_jaw.points.begin(), no_jaw.points.begin() + 2);
  for (int r : face_regions(V, F, no_jaw)) EXPECT_EQ(r, static_cast<int>(FaceRegion::Rest));
}

TEST(ReviewFlags, EachFlagNamesItsFigureRegionAndSeverityWorstFirst) {
  ReviewFigures f;
  f.interocular = 10;
  f.coverage.coverage = 0.9;
  f.coverage.coverage_by_region.fill(1.0);
  f.coverage.coverage_by_region[static_cast<std::size_t>(FaceRegion::Nose)] = 0.14;  // 5× under 0.7
  f.coverage.mean_distance = 0.1;                                                    // 0.01 IOD: fine
  f.coverage.on_surface = 0.95;
  f.stretch.fill(1.2);
  ShapeVisibility neutral{"neutral", 0.1, 1, 100000, {}};
  ShapeVisibility jaw{"jawOpen", 6.0, 600, 1000000, {}};  // 3× over 2.0
  jaw.by_region[static_cast<std::size_t>(FaceRegion::Lips)] = 500;
  jaw.by_region[static_cast<std::size_t>(FaceRegion::Chin)] = 100;
  f.visibility = {neutral, jaw};
  const std::vector<ReviewFlag> flags = review_flags(f);
  ASSERT_EQ(flags.size(), 2u);
  EXPECT_EQ(flags[0].figure, "coverage");
  EXPECT_EQ(flags[0].where, "nose");
  EXPECT_NEAR(flags[0].severity, 5.0, 1e-12);
  EXPECT_EQ(flags[1].figure, "visible_inside_out");
  EXPECT_EQ(flags[1].where, "lips on jawOpen");
  EXPECT_DOUBLE_EQ(flags[1].severity, 3.0);
  EXPECT_NEAR(severity_of(flags), 5.0, 1e-12);
  EXPECT_NE(flags_text(flags).find("; "), std::string::npos);
  // Nothing covered: the severity stays finite (report.json has no infinity).
  ReviewFigures none = f;
  none.coverage.coverage_by_region.fill(0.0);
  const std::vector<ReviewFlag> lacking = review_flags(none);
  ASSERT_FALSE(lacking.empty());
  EXPECT_EQ(lacking.front().figure, "coverage");
  EXPECT_DOUBLE_EQ(lacking.front().severity, 1000);
  // The geometric inside-out count alone flags nothing.
  ReviewFigures clean = f;
  clean.coverage.coverage_by_region.fill(1.0);
  clean.visibility = {neutral};
  clean.inside_out_triangles = 500;
  EXPECT_TRUE(review_flags(clean).empty());
  EXPECT_EQ(severity_of({}), 0);
}

// The labelled set: ict-01 (cm) fitted with its 68 true landmarks, and wrong versions of it.
class LabelledDefects : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    const fs::path shared = test::shared_dir();
    if (shared.empty()) return;
    tmpl_ = new FaceTemplate(load_template((shared / "data/ict-facekit/template").string()));
    case_dir_ = (shared / "bench/ict-dev/ict-01-scan-cm").string();
    const Mesh gt = read_mesh(case_dir_ + "/gt_neutral.obj");
    std::ifstream cj(case_dir_ + "/case.json");
    const auto c = nlohmann::json::parse(cj);
    truth_ = new LandmarkSet;
    for (int k = 0; k < 68; ++k) {
      const int v = c["landmarks68_template_vertices"][k].get<int>();
      truth_->points.push_back({ibug_name(k), gt.V.row(v).transpose()});
    }
    for (int i = 0; i < 3; ++i) up_(i) = c["similarity"]["rotation"][i][1].get<double>();  // the template's +Y
  }
  static void TearDownTestSuite() {
    delete tmpl_;
    delete truth_;
    tmpl_ = nullptr, truth_ = nullptr;
  }
  void SetUp() override {
    FX_REQUIRE_SHARED(shared);
    ASSERT_NE(tmpl_, nullptr);
  }
  static const Eigen::Vector3d& at(const LandmarkSet& l, int k) { return l.find(ibug_name(k))->xyz; }
  static double iod() { return (at(*truth_, 45) - at(*truth_, 36)).norm(); }

  // Fits `mesh` (written to a file) with `landmarks`, as the batch would.
  TargetResult fit(const Mesh& mesh, const LandmarkSet& landmarks) {
    const std::string m = dir_.file("target.obj"), l = dir_.file("landmarks.json");
    write_mesh(mesh, m);
    nlohmann::json j;
    for (const Landmark& p : landmarks.points) j["landmarks"][p.name] = {p.xyz.x(), p.xyz.y(), p.xyz.z()};
    test::write_text(l, j.dump());
    const TargetParams params;
    return compute_target(*tmpl_, {"case", m, l}, nullptr, params);
  }
  static Mesh target() { return read_mesh(case_dir_ + "/target.obj"); }
  static Mesh keep_triangles(const Mesh& m, const std::function<bool(const Eigen::Vector3d&)>& keep) {
    std::vector<Eigen::Vector3i> kept;
    for (Eigen::Index t = 0; t < m.F.rows(); ++t)
      if (keep((m.V.row(m.F(t, 0)) + m.V.row(m.F(t, 1)) + m.V.row(m.F(t, 2))).transpose() / 3)) kept.push_back(m.F.row(t));
    Eigen::MatrixX3i F(static_cast<Eigen::Index>(kept.size()), 3);
    for (std::size_t i = 0; i < kept.size(); ++i) F.row(static_cast<Eigen::Index>(i)) = kept[i];
    return make_mesh(m.V, F);
  }
  static std::string figures_of(const TargetResult& r) { return flags_text(r.review_flags); }
  static bool flagged_for(const TargetResult& r, const std::string& figure, const std::string& where = "") {
    return std::any_of(r.review_flags.begin(), r.review_flags.end(),
                       [&](const ReviewFlag& f) { return f.figure == figure && f.where.find(where) != std::string::npos; });
  }

  static FaceTemplate* tmpl_;
  static LandmarkSet* truth_;
  static std::string case_dir_;
  static Eigen::Vector3d up_;
  test::TempDir dir_;
};
FaceTemplate* LabelledDefects::tmpl_ = nullptr;
LandmarkSet* LabelledDefects::truth_ = nullptr;
std::string LabelledDefects::case_dir_;
Eigen::Vector3d LabelledDefects::up_ = Eigen::Vector3d::Zero();

TEST_F(LabelledDefects, TheRightFitPassesAndEveryWrongOneIsFlaggedForItsReason) {
  const Mesh head = target();
  const TargetResult good = fit(head, *truth_);
  // The right fit is flagged for nothing. Before the visible repair its nostrils turned on the
  // mouth-corner shapes (2.8 per 10k on mouthRight, as score_visible.py also found).
  EXPECT_TRUE(good.review_flags.empty()) << figures_of(good);
  // The repair rebuilt some expressions, and what it rebuilt is in the transferred shapes.
  EXPECT_GT(good.repair.expressions_repaired, 0);
  EXPECT_LT(good.repair.expressions_after, good.repair.expressions_before);
  for (std::size_t k = 0; k < good.expression_repairs.size(); ++k) {
    if (good.expression_repairs[k].empty()) continue;
    TargetResult unrepaired = good;
    unrepaired.expression_repairs.clear();
    const Eigen::MatrixX3d with = transferred_expression(*tmpl_, good, k);
    const Eigen::MatrixX3d without = transferred_expression(*tmpl_, unrepaired, k);
    const auto& [v, offset] = good.expression_repairs[k].front();
    EXPECT_TRUE((with.row(v) - without.row(v)).transpose().isApprox(offset)) << tmpl_->expression_names[k];
    break;
  }
  ASSERT_EQ(good.review.visibility.size(), 1 + tmpl_->expressions.size());  // the neutral and all, as the repair drew them
  EXPECT_GT(good.review.coverage.coverage, 0.95);

  // The eyes swapped: the subject's left eye points given as the right's and back.
  LandmarkSet swapped = *truth_;
  const std::vector<std::pair<int, int>> mirror = {{36, 45}, {37, 44}, {38, 43}, {39, 42}, {40, 47}, {41, 46}};
  for (const auto& [a, b] : mirror) std::swap(swapped.points[a].xyz, swapped.points[b].xyz);
  const TargetResult eyes = fit(head, swapped);
  EXPECT_TRUE(flagged_for(eyes, "stretch", "lids")) << figures_of(eyes);  // measured 5.39: torn across

  // The mouth corners moved outwards by 0.3 IOD along the mouth, onto the surface.
  LandmarkSet wide = *truth_;
  const SurfaceIndex surface(head.V, head.F);
  const Eigen::Vector3d across = (at(*truth_, 54) - at(*truth_, 48)).normalized();
  for (const auto& [k, sign] : std::vector<std::pair<int, double>>{{48, -1}, {60, -1}, {54, 1}, {64, 1}})
    wide.points[k].xyz = surface.closest(at(*truth_, k) + sign * 0.3 * iod() * across).point;
  const TargetResult mouth = fit(head, wide);
  EXPECT_TRUE(flagged_for(mouth, "stretch", "lips")) << figures_of(mouth);  // measured 2.49

  // The scale 20 % off: the right fit scaled about its centre.
  TargetResult big = good;
  const Eigen::RowVector3d centre = big.fit.V.colwise().mean();
  big.fit.V = ((big.fit.V.rowwise() - centre) * 1.2).rowwise() + centre;
  const TargetParams params;  // named: GCC 12 warns (falsely) on the temporary's vectors
  big.review = review_figures(*tmpl_, big, params);
  big.review_flags = review_flags(big.review);
  EXPECT_TRUE(flagged_for(big, "on_surface")) << figures_of(big);  // measured 0.04 of it on the target

  // The nose cut away: the target's triangles within 0.3 IOD of the nose tip.
  const Eigen::Vector3d tip = at(*truth_, 30);
  const TargetResult nose =
      fit(keep_triangles(head, [&](const Eigen::Vector3d& c) { return (c - tip).norm() > 0.3 * iod(); }), *truth_);
  EXPECT_TRUE(flagged_for(nose, "coverage", "nose")) << figures_of(nose);  // measured 0.41 covered

  // A torso without its head: the target below the chin.
  const double chin = up_.dot(at(*truth_, 8));
  const TargetResult torso =
      fit(keep_triangles(head, [&](const Eigen::Vector3d& c) { return up_.dot(c) < chin - 0.1 * iod(); }), *truth_);
  EXPECT_TRUE(flagged_for(torso, "coverage")) << figures_of(torso);  // measured 0
  EXPECT_DOUBLE_EQ(severity_of(torso.review_flags), 1000);           // finite: report.json has no infinity

  // Noise ten times the bench's (ict-07: 0.3 mm along the normals): 3 mm = 0.3 cm.
  Mesh noisy = head;
  const Eigen::MatrixX3d N = vertex_normals(head.V, head.F);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.3);
  for (Eigen::Index v = 0; v < noisy.V.rows(); ++v) noisy.V.row(v) += noise(rng) * N.row(v);
  const TargetResult rough = fit(noisy, *truth_);
  EXPECT_TRUE(flagged_for(rough, "roughness")) << figures_of(rough);  // measured 3.41 (the right fit 1.10)
}

}  // namespace
}  // namespace fx::pipeline
