// One target computed and written: given landmarks on real data, crops, and the template as a
// target in another unit, pose and layout with automatic landmarks.
#include "core/errors.h"
#include "core/io/gltf_io.h"
#include "core/io/landmark_io.h"
#include "core/io/mesh_io.h"
#include "core/landmarks.h"
#include "detect/dlib_face_model.h"
#include "pipeline/target_outputs.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace fx::pipeline {
namespace {

namespace fs = std::filesystem;

// The template's triangles a .glb carries: those of every material not dropped (ICT's lashes).
Eigen::Index drawn_triangles(const FaceTemplate& tmpl) {
  Eigen::Index n = 0;
  for (int k : tmpl.materials.triangle_material) n += k < 0 || !tmpl.materials.materials[static_cast<std::size_t>(k)].drop;
  return n;
}

TEST(TargetRealData, ManualLandmarksFitLiesOnTheTargetInTemplateTopology) {
  FX_REQUIRE_SHARED(shared);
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
  const TargetParams params;  // named: GCC 12 warns (falsely) on the temporary's vectors
  TargetResult r = compute_target(tmpl, {"ict-01", cdir + "/target.obj", dir.file("gt.json")}, nullptr, params);
  EXPECT_FALSE(fs::exists(dir.file("out")));  // computing writes nothing
  const std::size_t stages = r.seconds.size();
  const StageSeconds written = write_target(tmpl, r, dir.file("out"));
  EXPECT_EQ(r.seconds.size(), stages);  // the result is not written to
  ASSERT_FALSE(written.empty());
  EXPECT_EQ(written.front().first, "write_expressions");
  EXPECT_EQ(written.back().first, "total");
  EXPECT_GE(written.back().second, r.total_seconds());
  {
    std::ifstream report(dir.file("out/report.json"));
    const auto seconds = nlohmann::json::parse(report).at("seconds");
    EXPECT_TRUE(seconds.contains("similarity") && seconds.contains("write_expressions") && seconds.contains("total"));
  }
  const Mesh fitted = read_mesh(dir.file("out/neutral.obj"));
  EXPECT_EQ(fitted.vertex_count(), tmpl.neutral.vertex_count());
  EXPECT_EQ(fitted.polygons.vertices, tmpl.neutral.polygons.vertices);
  EXPECT_EQ(fitted.UV, tmpl.neutral.UV);
  EXPECT_EQ(fitted.groups, tmpl.neutral.groups);
  EXPECT_TRUE(fs::exists(dir.file("out/report.json")));
  EXPECT_TRUE(fs::exists(dir.file("out/landmarks.json")));
  // The template's materials: its .mtl shipped where neutral.obj's mtllib points, one .glb
  // primitive per material group drawn (the lash cards left out), the clear corneas, the irises
  // and pupils, with the see-through shells and the corneas blended.
  ASSERT_EQ(fitted.material_libraries, std::vector<std::string>{"ICTFaceModelMaterial.mtl"});
  EXPECT_TRUE(fs::is_regular_file(dir.file("out/ICTFaceModelMaterial.mtl")));
  const GlbContents glb = read_glb(dir.file("out/ict-01.glb"));
  ASSERT_EQ(glb.primitives.size(), 12u - 1u + 2u * 3u);
  int blended = 0;
  for (const GlbPrimitive& p : glb.primitives) blended += p.blend;
  EXPECT_EQ(blended, 3 + 2);  // shells, corneas
  EXPECT_EQ(glb.F.rows(), drawn_triangles(tmpl));
  // The formats chosen (--outputs ply): PLY only, the same vertices; no OBJ, glb or preview.
  write_target(tmpl, r, dir.file("ply"), {.obj = false, .ply = true, .glb = false, .preview = false});
  EXPECT_FALSE(fs::exists(dir.file("ply/neutral.obj")));
  EXPECT_FALSE(fs::exists(dir.file("ply/ICTFaceModelMaterial.mtl")));
  EXPECT_FALSE(fs::exists(dir.file("ply/ict-01.glb")));
  EXPECT_FALSE(fs::exists(dir.file("ply/preview.png")));
  EXPECT_TRUE(fs::exists(dir.file("ply/report.json")));
  const Mesh as_ply = read_mesh(dir.file("ply/neutral.ply"));
  ASSERT_EQ(as_ply.vertex_count(), fitted.vertex_count());
  EXPECT_LT((as_ply.V - fitted.V).cwiseAbs().maxCoeff(), 1e-5);
  // Fit error over the narrow face (vertices 0-6705) against the ground truth, in mm (cm x 10).
  double sum = 0;
  for (int v = 0; v < 6706; ++v) sum += (fitted.V.row(v) - gt.V.row(v)).norm() * 10;
  EXPECT_LT(sum / 6706, 1.2);                      // measured 0.85
  EXPECT_LT(r.fit.mean_distance * 10, 0.05);       // skin on the target surface
  EXPECT_NEAR(r.fit.similarity.scale, 1.0, 0.05);  // a new person: head size differs by a few %
  // Every template landmark lands on this whole target.
  EXPECT_EQ(r.fitted_landmarks.points.size(), 68u);
  // Its inner lips are there (the template's anatomy): the lips are fitted, not closed.
  ASSERT_EQ(tmpl.inner_lip.size(), 8u);
  EXPECT_FALSE(r.fit.lips_closed);
  // Its eye sockets are open (the eyeballs were cleaned away as inner pieces): the lids are not
  // seated (the surface seen through them lies a third of an IOD deep).
  ASSERT_EQ(tmpl.lid_margins.size(), 2u);
  ASSERT_EQ(r.fit.eyes.size(), 2u);
  EXPECT_EQ(r.fit.lids_seated, 0);
}

TEST(TargetRealData, FittedLandmarksBeyondACropAreLeftOut) {
  // ict-01 cut 1 cm below the mouth: the template's chin and lower jaw points have no target to
  // land on (they follow the warp) and must not be reported; eyes and nose must.
  FX_REQUIRE_SHARED(shared);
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
  for (const char* name :
       {"right_eye_outer", "right_eye_inner", "left_eye_inner", "left_eye_outer", "nose_tip", "subnasale"}) {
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
  const TargetParams params;
  const TargetResult r = compute_target(tmpl, {"cropped", dir.file("cropped.obj"), dir.file("upper.json")}, nullptr, params);
  EXPECT_EQ(r.fitted_landmarks.find("chin"), nullptr);
  EXPECT_EQ(r.fitted_landmarks.find("ibug68_07"), nullptr);
  for (const char* name : {"right_eye_outer", "left_eye_outer", "nose_tip", "subnasale"})
    EXPECT_NE(r.fitted_landmarks.find(name), nullptr) << name;
  // What is reported lies on what is left of the target (above the cut, up to the 0.05 IOD gate).
  for (const Landmark& l : r.fitted_landmarks.points)
    EXPECT_GT((l.xyz - mouth).dot(up), -1.0 - 0.05 * r.interocular) << l.name;
  EXPECT_LT(r.fitted_landmarks.points.size(), 68u);
}

// The template as a target from "another tool": in mm, Z-up and turned 25° about its up axis,
// moved, with its quads, groups and every inner piece (eyes, teeth, lashes) as separate parts.
// Automatic landmarks on both sides must bring the template back onto itself.
// A target whose file paints it (the real scan's OBJ with its colour map) is detected on painted
// renders; without painting, or from its .glb (which names no texture), on the shaded geometry.
// A texture the file names but that is missing is reported, and detection goes on unpainted.
TEST(TargetRealData, ATexturedTargetIsDetectedOnPaintedViewsAndAMissingTextureIsReported) {
  FX_REQUIRE_SHARED(shared);
  const detect::DlibFaceModel model;
  const std::string obj = (shared / "data/lee-perry-smith/LeePerrySmith.obj").string();
  const TargetParams defaults;
  const PreparedTarget painted = prepare_target({"lps", obj, ""}, &model, defaults);
  EXPECT_EQ(painted.detection_look.rfind("texture", 0), 0u) << painted.detection_look;
  EXPECT_TRUE(painted.colour_problems.empty());
  EXPECT_GE(painted.landmarks.points.size(), 50u);
  TargetParams unpainted;
  unpainted.paint_detection = false;
  EXPECT_EQ(prepare_target({"lps", obj, ""}, &model, unpainted).detection_look, "shaded");
  test::TempDir dir;
  fs::copy_file(obj, dir.file("head.obj"));
  test::write_text(dir.file("LeePerrySmith.mtl"), "newmtl skin\nmap_Kd gone.jpg\n");
  const PreparedTarget missing = prepare_target({"lps", dir.file("head.obj"), ""}, &model, defaults);
  EXPECT_EQ(missing.detection_look, "shaded");
  ASSERT_EQ(missing.colour_problems.size(), 1u);
  EXPECT_NE(missing.colour_problems[0].find("gone.jpg"), std::string::npos) << missing.colour_problems[0];
}

TEST(SelfFit, TheTemplateInAnotherUnitPoseAndLayoutIsRecovered) {
  FX_REQUIRE_SHARED(shared);
  FaceTemplate tmpl = load_template((shared / "data/ict-facekit/template").string());
  const detect::DlibFaceModel model;
  test::TempDir cache, dir;
  detect_template_landmarks(tmpl, detect::LandmarkBackend::Dlib, &model, cache.path().string());
  Similarity S;
  S.scale = 10;  // cm → mm
  S.R =
      (Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(25 * M_PI / 180, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();  // Z-up, yawed
  S.t = Eigen::Vector3d(250, -40, 1200);
  Mesh target = tmpl.neutral;
  target.V = S.apply(tmpl.neutral.V);
  // Named "target": its retargeted .glb and the cleaned target's overlay must not collide.
  write_mesh(target, dir.file("target.obj"));

  const TargetParams p;
  TargetResult r = compute_target(tmpl, {"target", dir.file("target.obj"), ""}, &model, p);
  write_target(tmpl, r, dir.file("out"), {.preview = false});
  const GlbContents fitted_glb = read_glb(dir.file("out/target.glb"));
  EXPECT_EQ(fitted_glb.target_names, tmpl.expression_names);
  EXPECT_EQ(fitted_glb.F.rows(), drawn_triangles(tmpl));
  const GlbContents overlay_glb = read_glb(dir.file(std::string("out/") + kOverlayGlb));
  EXPECT_TRUE(overlay_glb.target_names.empty());
  EXPECT_EQ(overlay_glb.F.rows(), r.cleaned.mesh.F.rows());
  EXPECT_EQ(r.landmark_source, LandmarkSource::Detected);
  EXPECT_EQ(landmarks_source_text(r.landmark_source, r.landmark_file), "auto");
  EXPECT_EQ(r.detection_look, "shaded");  // an OBJ with no texture
  // The detected jaw line reaches the fit as outline points, nearly all on the head's own
  // outline; on the template itself few are farther from the template's silhouette than the
  // dead zone, so few are pulled.
  EXPECT_GE(r.fit.outline_points, 51);
  EXPECT_GT(r.fit.outline_usable, r.fit.outline_points * 3 / 4);
  EXPECT_LT(r.fit.outline_pairs, r.fit.outline_usable / 2);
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
  const std::size_t k =
      std::find(tmpl.expression_names.begin(), tmpl.expression_names.end(), "jawOpen") - tmpl.expression_names.begin();
  const Eigen::MatrixX3d expected = S.apply(tmpl.expressions[k].V);
  double jaw_sum = 0;
  for (int v = 0; v < 6706; ++v) jaw_sum += (jaw.V.row(v) - expected.row(v)).norm();
  EXPECT_LT(jaw_sum / 6706, 0.25);  // measured 0.08 mm
}

}  // namespace
}  // namespace fx::pipeline
