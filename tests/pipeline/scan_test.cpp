// Scans and heads of other origins end to end (issue 14): a scan-dev case against its ground
// truth, the real photogrammetry scan read from its .glb, MediaPipe's low-resolution masks.
#include "core/geometry/adjacency.h"
#include "core/io/mesh_io.h"
#include "detect/dlib_face_model.h"
#include "pipeline/batch.h"
#include "pipeline/target_outputs.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>

namespace fx::pipeline {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// The ICT template (no expressions) with its automatic landmarks detected once for the suite.
class ScanRealData : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    shared_ = test::shared_dir();
    if (shared_.empty()) return;
    tmpl_ = new FaceTemplate(load_template((shared_ / "data/ict-facekit/template").string(), {.load_expressions = false}));
    model_ = new detect::DlibFaceModel();
    cache_ = new test::TempDir();
    detect_template_landmarks(*tmpl_, detect::LandmarkBackend::Dlib, model_, cache_->path().string());
  }
  static void TearDownTestSuite() { delete tmpl_, delete model_, delete cache_; }
  static inline fs::path shared_;
  static inline FaceTemplate* tmpl_ = nullptr;
  static inline detect::DlibFaceModel* model_ = nullptr;
  static inline test::TempDir* cache_ = nullptr;
};

// The template's hidden skin: the walls a scanner cannot see, found once per template.
TEST_F(ScanRealData, TemplateHiddenPartsAreTheWallsNoCameraSees) {
  FX_REQUIRE_SHARED(shared);
  const FaceTemplate& tmpl = *tmpl_;
  // The scorer's list of the face vertices any head shows a camera (ict_visible_face.json).
  const nlohmann::json visible = read_json(shared / "tools/ict_visible_face.json");
  std::vector<char> shown(6706, 0);
  for (int v : visible["visible_vertices"]) shown[v] = 1;
  int hidden = 0, hidden_but_shown = 0, face_skin = 0;
  for (int v = 0; v < 6706; ++v) {
    if (!tmpl.skin[v]) continue;
    ++face_skin;
    hidden += tmpl.hidden[v];
    hidden_but_shown += tmpl.hidden[v] && shown[v];
  }
  // Measured: 1,160 of the face's skin vertices are hidden (nostril walls, inner lips, the lids'
  // inner margins, behind the eyeballs), 122 of them outside the scorer's hidden walls.
  EXPECT_GT(hidden, 600);
  EXPECT_LT(hidden, face_skin / 4);
  EXPECT_LT(hidden_but_shown, hidden / 5);
  // The tip of the nose is never hidden; only skin is.
  const Landmark* tip = tmpl.landmarks.find("nose_tip");
  ASSERT_TRUE(tip && tip->triangle >= 0);
  for (int k = 0; k < 3; ++k) EXPECT_FALSE(tmpl.hidden[tmpl.neutral.F(tip->triangle, k)]);
  for (int v = 0; v < static_cast<int>(tmpl.hidden.size()); ++v) {
    if (tmpl.hidden[v]) {
      ASSERT_TRUE(tmpl.skin[v]) << "hidden vertex " << v << " is not skin";
    }
  }
  // The fringe: skin a little more exposed, around the parts (the nostrils' and the mouth's
  // entrances), never hidden itself.
  int fringe = 0, fringe_hidden = 0;
  for (int v = 0; v < 6706; ++v) {
    if (!tmpl.hidden_fringe[v]) continue;
    ASSERT_TRUE(tmpl.skin[v]) << "fringe vertex " << v << " is not skin";
    ++fringe;
    fringe_hidden += tmpl.hidden[v];
  }
  EXPECT_GT(fringe, 40);  // measured 78 of the face's skin vertices
  EXPECT_LT(fringe, hidden);
  EXPECT_EQ(fringe_hidden, 0);
  EXPECT_FALSE(tmpl.hidden_fringe[tmpl.neutral.F(tip->triangle, 0)]);
}

// A scanned head (eyes closed over, shallow nostrils, lips one surface, cm) with automatic
// landmarks, scored like ../shared/tools/score.py against its ground truth.
TEST_F(ScanRealData, AutomaticFitOfAScanFollowsTheVisibleSurfaceAndKeepsHiddenWallsInShape) {
  FX_REQUIRE_SHARED(shared);
  const FaceTemplate& tmpl = *tmpl_;
  const fs::path cdir = shared / "bench/scan-dev/scan-01-allround-cm";
  const nlohmann::json c = read_json(cdir / "case.json");
  const TargetParams params;
  // The template with its two blinks (for the lid contacts below).
  FaceTemplate blinking = tmpl;
  for (const char* name : {"eyeBlink_R", "eyeBlink_L"}) {
    blinking.expressions.push_back(
        read_mesh((shared / "data/ict-facekit/template/expressions" / (std::string(name) + ".obj")).string()));
    blinking.expression_names.emplace_back(name);
  }
  blinking.contacts = find_template_contacts(blinking);
  TargetResult r = compute_target(blinking, {"scan-01", (cdir / "target.obj").string(), ""}, model_, params);
  const Mesh gt = read_mesh((cdir / "gt_neutral.obj").string());
  ASSERT_EQ(r.fit.V.rows(), gt.V.rows());
  std::vector<char> visible(6706, 0);
  for (int v : c["visible_vertices"]) visible[v] = 1;
  double vis_sum = 0, hid_sum = 0;
  int vis_n = 0, hid_n = 0;
  for (int v = 0; v < 6706; ++v) {
    const double mm = (r.fit.V.row(v) - gt.V.row(v)).norm() * 10;  // cm
    (visible[v] ? vis_sum : hid_sum) += mm;
    ++(visible[v] ? vis_n : hid_n);
  }
  EXPECT_LT(vis_sum / vis_n, 2.0);  // measured 1.3 (score.py fit_visible)
  EXPECT_LT(hid_sum / hid_n, 3.5);  // measured 2.9 (fit_hidden): the walls kept in shape, not crushed
  EXPECT_GT(r.fit.absent_parts, 0) << "a scan closes the nostrils and lips over: those parts are absent";
  // An absent part takes its fringe with it: at the nostrils (within 2.5 cm of the nose tip;
  // not at the lips, whose closure places the contact lines) no fringe vertex joined to an absent
  // one is snapped.
  const Adjacency vv = vertex_vertex_adjacency(tmpl.neutral.F, tmpl.neutral.vertex_count());
  const Landmark* nose_tip = tmpl.landmarks.find("nose_tip");
  ASSERT_NE(nose_tip, nullptr);
  int fringe_absent = 0;
  for (int v = 0; v < tmpl.neutral.vertex_count(); ++v) {
    if (!r.fit.absent[v]) continue;
    fringe_absent += tmpl.hidden_fringe[v];
    for (int w : vv[v]) {
      if (tmpl.hidden_fringe[w] && (tmpl.neutral.V.row(w).transpose() - nose_tip->xyz).norm() < 2.5) {
        EXPECT_TRUE(r.fit.absent[w]) << "fringe vertex " << w;
      }
    }
  }
  EXPECT_GT(fringe_absent, 0);
  // Inside-out triangles left after the tuck: a count that moves with the detected points
  // (benchmarks/variant_bench.py: 4-7 over the scan as it is and turned by 1.5 degrees about
  // three axes since the tuck is decided piece by piece, 7-11 before), so the bound leaves room
  // for that spread, and the tuck must take most of them.
  EXPECT_LE(r.fit.inside_out, 10);
  EXPECT_LT(3 * r.fit.inside_out, r.fit.inside_out_before_tuck);

  // The blinks close the fitted lids as far as the template's close (the gap between the upper
  // and lower lid points, as score.py measures it): the lid contacts are kept. Where the fitted
  // lids stand wider apart than the template's, as they can where the slide leaves them (the fit
  // with the lids not seated), the blink without the contacts stays open; the contacts close it.
  // Which lids the slide leaves wider moves with the fit (measured 2.4 and 1.5 mm against 1.0
  // with the contacts until 2026-12-21; since the dense warp's samples stopped depending on
  // rounding, 2.25 mm right and 1.19 left against 0.99 / 0.97, the template's 1.09): so each lid
  // the plain blink leaves open beyond the template's closure must be closed by the contacts,
  // and at least one must be, or the contacts would go untested here (today that is the right
  // lid alone; on the left one the contacts must at least not open it). The seated right lid
  // stands wider too, which is why that comparison is made on the unseated fit.
  const auto lid = [&](int k) { return static_cast<int>(c["landmarks68_template_vertices"][k]); };
  const std::array<std::array<int, 4>, 2> lids = {{{37, 41, 38, 40}, {43, 47, 44, 46}}};
  TargetParams unseated = params;
  unseated.fit_detected.lids.enabled = false;
  const TargetResult slid = compute_target(blinking, {"scan-01", (cdir / "target.obj").string(), ""}, model_, unseated);
  TargetResult plain = slid;
  plain.keep_contacts = false;
  int left_open = 0;  // lids the plain blink leaves open beyond the template's closure
  for (std::size_t e = 0; e < 2; ++e) {
    const auto gap = [&](const Eigen::MatrixX3d& X) {
      const auto& p = lids[e];
      return 0.5 * ((X.row(lid(p[0])) - X.row(lid(p[1]))).norm() + (X.row(lid(p[2])) - X.row(lid(p[3]))).norm());
    };
    const double on_template = gap(blinking.expressions[e].V) * r.fit.similarity.scale;
    const double kept = gap(transferred_expression(blinking, r, e));
    EXPECT_LT(kept, on_template + 0.03) << blinking.expression_names[e] << " (cm)";
    const double kept_slid = gap(transferred_expression(blinking, slid, e)),
                 open = gap(transferred_expression(blinking, plain, e));
    EXPECT_LT(kept_slid, on_template + 0.03) << blinking.expression_names[e] << " (cm, lids not seated)";
    EXPECT_LE(kept_slid, open + 0.005) << blinking.expression_names[e] << ": the contacts open the lid";
    if (open > on_template + 0.03) {
      ++left_open;
      EXPECT_GT(open, kept_slid + 0.03) << blinking.expression_names[e] << ": the contacts close it no further";
    }
  }
  EXPECT_GE(left_open, 1) << "the plain blink closes both lids: the lid contacts go untested";
}

// Up to the projection the fit is a continuous function of its inputs: the template's right inner
// eye corner moved by a rounding error's worth (4e-15 cm: what rebuilding the landmark cache with
// another ray-casting order gave) leaves the warped and projected skin where it was. The dense
// warp's samples were once picked on the shape being warped, where rounding broke ties among the
// farthest-point candidates: on these stages the worst vertex moved by 14 mm (on the whole fit
// the skin by 0.74 mm on average and the inside-out count by 16 triangles; docs/algorithms.md).
TEST_F(ScanRealData, ARoundingErrorInATemplateLandmarkLeavesTheWarpedSkinWhereItWas) {
  FX_REQUIRE_SHARED(shared);
  const FaceTemplate& tmpl = *tmpl_;
  FaceTemplate nudged = tmpl;
  bool found = false;
  for (Landmark& l : nudged.auto_landmarks.points)
    if (l.name == "right_eye_inner") l.xyz.x() += 4e-15, found = true;
  ASSERT_TRUE(found);
  TargetParams params;  // the stages up to the projection
  params.fit_detected.slide = params.fit_detected.relax = params.fit_detected.smooth = params.fit_detected.tuck.enabled =
      false;
  const PreparedTarget target =
      prepare_target({"ict-01", (shared / "bench/ict-dev/ict-01-scan-cm/target.obj").string(), ""}, model_, params);
  const TargetResult a = fit_prepared_target(tmpl, target, params);
  const TargetResult b = fit_prepared_target(nudged, target, params);
  ASSERT_EQ(a.fit.V.rows(), b.fit.V.rows());
  double worst_mm = 0;
  for (Eigen::Index v = 0; v < a.fit.V.rows(); ++v)
    worst_mm = std::max(worst_mm, 10 * (a.fit.V.row(v) - b.fit.V.row(v)).norm());  // the target is in cm
  EXPECT_LT(worst_mm, 1e-6);  // 14 mm with the samples picked on the placed template
}

// A frontal scan whose eyes are closed over by the eyeballs: the template's lid margins are
// seated in the crease where the scan's lids meet them, and the template's eyeballs move onto the
// scanned ones — nearer the ground truth's than the warp alone leaves them (measured 3.1 against
// 3.8 mm over the two eyes' inner pieces that move).
TEST_F(ScanRealData, LidsAreSeatedOnAScansEyeballsAndTheEyeballsSitOnThem) {
  FX_REQUIRE_SHARED(shared);
  const FaceTemplate& tmpl = *tmpl_;
  const fs::path cdir = shared / "bench/scan-dev/scan-02-frontal-mm";
  TargetParams params;
  TargetResult r = compute_target(tmpl, {"scan-02", (cdir / "target.ply").string(), ""}, model_, params);
  params.fit_detected.lids.enabled = false;
  const TargetResult plain = compute_target(tmpl, {"scan-02", (cdir / "target.ply").string(), ""}, model_, params);
  ASSERT_EQ(r.fit.eyes.size(), 2u);
  EXPECT_EQ(r.fit.lids_seated, 2);
  EXPECT_EQ(plain.fit.lids_seated, 0);
  for (const EyeSeat& e : r.fit.eyes) {
    EXPECT_TRUE(e.seated);
    EXPECT_GT(e.radius / r.fit.interocular, 0.07);  // the scanned cornea and eyeball: 0.11-0.12 measured
    EXPECT_LT(e.radius / r.fit.interocular, 0.2);
    EXPECT_NE(e.eyeball_shift, 0);
  }
  const Mesh gt = read_mesh((cdir / "gt_neutral.obj").string());
  double seated = 0, warped = 0;
  int moved = 0;
  for (Eigen::Index v = 0; v < gt.V.rows(); ++v) {
    if (tmpl.skin[v] || (r.fit.V.row(v) - plain.fit.V.row(v)).norm() == 0) continue;
    seated += (r.fit.V.row(v) - gt.V.row(v)).norm(), warped += (plain.fit.V.row(v) - gt.V.row(v)).norm(), ++moved;
  }
  ASSERT_GT(moved, 1000);  // the eyeballs (two pieces each, 770 and 800 vertices)
  EXPECT_LT(seated / moved, warped / moved - 0.3) << "mm";
  test::TempDir dir;
  write_target(tmpl, r, dir.file("out"), {.preview = false});
  const nlohmann::json report = read_json(dir.file("out/report.json"));
  EXPECT_EQ(report["lids_seated"].get<int>(), 2);
  ASSERT_EQ(report["eyes"].size(), 2u);
  EXPECT_TRUE(report["eyes"][0]["seated"].get<bool>());
}

// The real scan as its .glb (default scene: the head only), automatic landmarks: on the surface,
// the tuck takes most triangles that lay on it inside-out behind it, and the gate counts the rest.
// (Measured 2026-12-18: 130 inside-out before the tuck with the lips closed and the lids seated,
// 57 after; 135 and 43 before the lids were seated, 223 and 94 before the lips were closed; at
// the eyes and the mouth corners; the count moves from run to run. The goal of 0–5 is
// not reached, so the scan comes out flagged.)
TEST_F(ScanRealData, RealScanFromGlbLiesOnItAndTheGateCountsInsideOutTriangles) {
  FX_REQUIRE_SHARED(shared);
  const FaceTemplate& tmpl = *tmpl_;
  const std::string glb = (shared / "data/lee-perry-smith/LeePerrySmith.glb").string();
  const TargetParams params;
  TargetResult r = compute_target(tmpl, {"lee-perry-smith", glb, ""}, model_, params);
  EXPECT_EQ(r.fit.V.rows(), tmpl.neutral.V.rows());
  EXPECT_LT(r.fit.mean_distance / r.fit.interocular, 0.005);
  EXPECT_LT(r.fit.inside_out, 3 * r.fit.inside_out_before_tuck / 4);  // measured 57 of 130
  // The geometric count is reported, not gated: what a viewer sees of them is.
  ASSERT_FALSE(r.review.visibility.empty());
  EXPECT_EQ(r.review.visibility.front().shape, "neutral");
  double worst_visible = 0;
  for (const ShapeVisibility& v : r.review.visibility) worst_visible = std::max(worst_visible, v.per_10k);
  const bool flagged_for_it = std::any_of(r.review_flags.begin(), r.review_flags.end(),
                                          [](const ReviewFlag& f) { return f.figure == "visible_inside_out"; });
  EXPECT_EQ(flagged_for_it, worst_visible > params.quality.max_visible_inside_out_per_10k);
  EXPECT_LT(r.review.visibility.front().per_10k, 2.0);
  test::TempDir dir;
  write_target(tmpl, r, dir.file("out"), {.preview = false});
  const nlohmann::json report = read_json(dir.file("out/report.json"));
  EXPECT_EQ(report["inside_out_triangles"]["after"].get<int>(), r.fit.inside_out);
  EXPECT_EQ(report["inside_out_triangles"]["before_tuck"].get<int>(), r.fit.inside_out_before_tuck);
  EXPECT_EQ(report["status"], r.review_flags.empty() ? "done" : "flagged");
  EXPECT_EQ(report["review"]["flags"].size(), r.review_flags.size());
  EXPECT_DOUBLE_EQ(report["review"]["visible_inside_out"][0]["per_10k"].get<double>(), r.review.visibility.front().per_10k);
  // The scan's lips are one surface and closed: the template's close on them (the inner-lip
  // gap, iBUG 61-67, 62-66, 63-65, measured 0.006 IOD; 0.048 with the template's parted inner
  // lips kept, its teeth showing between them).
  EXPECT_TRUE(r.fit.lips_closed);
  EXPECT_TRUE(report["lips_closed"].get<bool>());
  double gap = 0;
  for (int k = 1; k <= 3; ++k) gap += (r.fit.V.row(tmpl.inner_lip[k]) - r.fit.V.row(tmpl.inner_lip[8 - k])).norm() / 3;
  EXPECT_LT(gap / r.fit.interocular, 0.015);
  // Its eyes are closed over by a hollow surface (no eyeballs): the lids are seated on it (the
  // upper lids lay crumpled over it without).
  EXPECT_EQ(r.fit.lids_seated, 2);
}

// MediaPipe's canonical masks (open boundaries, 468 vertices, cm): a batch over their folder
// fits both, and judges them on what they cover: a third of the template's visible skin
// (coverage), on which the fit lies (on_surface).
TEST_F(ScanRealData, MediaPipeMasksBatch) {
  FX_REQUIRE_SHARED(shared);
  const FaceTemplate& tmpl = *tmpl_;
  const fs::path masks = shared / "data/mediapipe-face-geometry/mediapipe/modules/face_geometry/data";
  test::TempDir dir;
  BatchParams bp;
  bp.output.glb = false;
  bp.output.preview = false;
  const BatchResult result = run_batch(tmpl, list_targets(masks.string()), model_, dir.file("out"), bp);
  ASSERT_GE(result.outcomes.size(), 1u);
  for (const TargetOutcome& o : result.outcomes) {
    EXPECT_NE(o.status, TargetStatus::Failed) << o.target.name << ": " << o.reason;
    EXPECT_GT(o.coverage, 0.25) << o.target.name;
    EXPECT_LT(o.coverage, 0.6) << o.target.name;
    EXPECT_GT(o.on_surface, 0.9) << o.target.name;
    EXPECT_EQ(o.reason.find("cover"), std::string::npos) << o.target.name << ": " << o.reason;
  }
  const nlohmann::json summary = read_json(dir.file("out/summary.json"));
  for (const auto& row : summary["rows"]) EXPECT_TRUE(row.contains("inside_out_triangles"));
}

}  // namespace
}  // namespace fx::pipeline
