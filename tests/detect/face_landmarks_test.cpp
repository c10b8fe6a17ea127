// Tests of detect/face_landmarks.cpp and dlib_face_model.cpp: dlib's 68 points on renders, fused over views.
#include "detect/face_landmarks.h"
#include "core/clean/clean_mesh.h"
#include "core/errors.h"
#include "core/geometry/vertex_clustering.h"
#include "core/io/mesh_io.h"
#include "core/io/surface_colour.h"
#include "detect/dlib_face_model.h"
#include "detect/landmark_backend.h"
#include "detect/surface_look.h"
#include "ict_skin.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cstdlib>
#include <limits>
#include <numbers>

namespace fx::detect {
namespace {

using test_data::angle_deg;
using test_data::ict_skin;
using test_data::Skin;

const DlibFaceModel& model() {
  static const DlibFaceModel m;  // 0.7 s: load once for the whole suite
  return m;
}

TEST(DlibFaceModel, MissingModelIsIoError) { EXPECT_THROW(DlibFaceModel("/nonexistent/predictor.dat"), IoError); }

TEST(FaceLandmarks, NoFaceOnASphereIsAClearError) {
  const Mesh s = test::sphere_mesh(5.0, 3);
  try {
    detect_landmarks(s.V, s.F, model(), {}, "sphere.obj");
    FAIL() << "a face was found on a sphere";
  } catch (const NoFaceError& e) {
    EXPECT_NE(std::string(e.what()).find("no face found in sphere.obj after"), std::string::npos) << e.what();
  }
}

// A mesh turned by a known rotation (and scaled to metres) is found facing the camera: the
// recovered face frame is the rotated template frame and the nose tip lands on the rotated one.
class OrientationRecovery : public ::testing::TestWithParam<std::tuple<const char*, Eigen::Vector3d, double>> {};

TEST_P(OrientationRecovery, FrameAndNoseTip) {
  FX_REQUIRE_SHARED(shared);
  const Skin* skin = ict_skin();
  ASSERT_NE(skin, nullptr);
  const auto [name, axis, degrees] = GetParam();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(degrees * std::numbers::pi / 180, axis.normalized()).toRotationMatrix();
  const double scale = 0.01;  // cm -> m
  const Eigen::MatrixX3d V = (scale * skin->mesh.V * R.transpose()).rowwise() + Eigen::RowVector3d(0.3, -1.2, 2.0);
  const LandmarkResult r = detect_landmarks(V, skin->mesh.F, model(), {}, name);
  EXPECT_LT(angle_deg(r.face_frame.col(2), R.col(2)), 20.0) << name;  // out of the face: template +Z
  EXPECT_LT(angle_deg(r.face_frame.col(1), R.col(1)), 20.0) << name;  // up: template +Y
  EXPECT_LT(angle_deg(r.face_frame.col(0), R.col(0)), 20.0) << name;  // subject's left: +X
  const Landmark* nose = r.landmarks.find("nose_tip");
  ASSERT_NE(nose, nullptr);
  const Eigen::Vector3d truth = scale * R * skin->truth68.row(30).transpose() + Eigen::Vector3d(0.3, -1.2, 2.0);
  EXPECT_LT((nose->xyz - truth).norm() / scale * 10, 5.0) << name << " nose tip error in mm";
  EXPECT_GE(r.landmarks.points.size(), 55u);
}

INSTANTIATE_TEST_SUITE_P(Rotations, OrientationRecovery,
                         ::testing::Values(std::tuple{"z_up", Eigen::Vector3d(1, 0, 0), 90.0},
                                           std::tuple{"upside_down", Eigen::Vector3d(0, 0, 1), 180.0},
                                           std::tuple{"facing_x_rolled", Eigen::Vector3d(1, 1, 0.3), 75.0},
                                           std::tuple{"yaw_35", Eigen::Vector3d(0, 1, 0), 35.0}),
                         [](const auto& param_info) { return std::string(std::get<0>(param_info.param)); });

// A scan with holes at its eyes, nostrils and mouth: pixels in the holes show the inside of the
// head, and points back-projected there once broke the face frame (turned by 1.5°, scan-01 ended
// in "no face found ... lost in the frontal views"; as it is, it was found). The frame found on
// the turned scan is the frame found on it as it is, turned.
TEST(FaceLandmarks, PointsSeenThroughAScansHolesDoNotBreakTheFaceFrame) {
  FX_REQUIRE_SHARED(shared);
  const Mesh scan = clean_mesh(read_mesh((shared / "bench/scan-dev/scan-01-allround-cm/target.obj").string())).mesh;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(1.5 * std::numbers::pi / 180, Eigen::Vector3d(1, 1, 1).normalized()).toRotationMatrix();
  const Eigen::RowVector3d centre = scan.V.colwise().mean();
  const Eigen::MatrixX3d turned = ((scan.V.rowwise() - centre) * R.transpose()).rowwise() + centre;
  const LandmarkResult as_is = detect_landmarks(scan.V, scan.F, model(), {}, "scan-01");
  const LandmarkResult r = detect_landmarks(turned, scan.F, model(), {}, "scan-01 turned");
  int fused = 0;
  for (const auto& v : r.views) fused += v.fused;
  EXPECT_GE(fused, 3);
  EXPECT_LT(angle_deg(r.face_frame.col(2), R * as_is.face_frame.col(2)), 10.0);
  EXPECT_LT(angle_deg(r.face_frame.col(1), R * as_is.face_frame.col(1)), 10.0);
  EXPECT_GE(r.landmarks.points.size(), 40u);
  // Without the test the same turned copy loses its face in the frontal views.
  LandmarkParams unfiltered;
  unfiltered.hole_depth_spreads = 0;
  EXPECT_THROW(detect_landmarks(turned, scan.F, model(), unfiltered, "scan-01 turned"), NoFaceError);
}

// A face cropped to its front with open eye sockets (the template's anatomy), turned by 1.5° as
// benchmarks/variant_bench.py turns it: from the orientation search's slant every point of an eye
// showed the socket behind it, all were dropped as seen through a hole, and the fit failed with
// "no face found ... its landmarks miss the surface". The frame is then built from the points as
// they are; the frame found is the one found as it is, turned.
TEST(FaceLandmarks, AnEyeSeenOnlyIntoItsSocketStillGivesAFaceFrame) {
  FX_REQUIRE_SHARED(shared);
  Mesh face = read_mesh((shared / "bench/ict-dev/ict-06-frontal-crop/target.obj").string());
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(1.5 * std::numbers::pi / 180, Eigen::Vector3d(0, 1, -1).normalized()).toRotationMatrix();
  const Eigen::RowVector3d centre = face.V.colwise().mean();  // of the file's vertices, as the bench turns it
  const Mesh as_is = clean_mesh(face).mesh;
  face.V = ((face.V.rowwise() - centre) * R.transpose()).rowwise() + centre;
  const Mesh turned = clean_mesh(face).mesh;
  const LandmarkResult a = detect_landmarks(as_is.V, as_is.F, model(), {}, "ict-06");
  const LandmarkResult r = detect_landmarks(turned.V, turned.F, model(), {}, "ict-06 turned");
  EXPECT_LT(angle_deg(r.face_frame.col(2), R * a.face_frame.col(2)), 5.0);
  EXPECT_LT(angle_deg(r.face_frame.col(1), R * a.face_frame.col(1)), 5.0);
  EXPECT_GE(r.landmarks.points.size(), 50u);
}

TEST(FaceLandmarks, PointsLieOnTheSurfaceWithConfidence) {
  FX_REQUIRE_SHARED(shared);
  const Skin* skin = ict_skin();
  ASSERT_NE(skin, nullptr);
  const LandmarkResult r = detect_landmarks(skin->mesh.V, skin->mesh.F, model());
  for (const Landmark& l : r.landmarks.points) {
    ASSERT_GE(l.triangle, 0) << l.name;
    const Eigen::Vector3i f = skin->mesh.F.row(l.triangle);
    const Eigen::Vector3d p = l.barycentric(0) * skin->mesh.V.row(f(0)) + l.barycentric(1) * skin->mesh.V.row(f(1)) +
                              l.barycentric(2) * skin->mesh.V.row(f(2));
    EXPECT_LT((p - l.xyz).norm(), 1e-6) << l.name;
    EXPECT_GE(l.confidence, 0.0);
    EXPECT_LE(l.confidence, 1.0);
  }
  // The 9 named points are all found on the template and lie within 6 mm of its own landmarks.
  for (const auto& s : kSemanticLandmarks) {
    const Landmark* l = r.landmarks.find(s.name);
    ASSERT_NE(l, nullptr) << s.name;
    EXPECT_LT((l->xyz - skin->truth68.row(s.ibug).transpose()).norm() * 10, 6.0) << s.name;
  }
  EXPECT_NEAR(r.interocular * 10, 89.2, 5.0);  // field notes: outer inter-ocular 89.2 mm
  // The jaw line of every fused view as rays from its camera: each passes the face's outline,
  // within a few millimetres of the skin (it grazes the outline the camera saw).
  int fused = 0;
  for (const ViewRecord& v : r.views) fused += v.fused;
  ASSERT_EQ(r.outline.size(), static_cast<std::size_t>(17 * fused));
  int near_skin = 0;
  for (const OutlinePoint& o : r.outline) {
    EXPECT_NEAR(o.direction.norm(), 1.0, 1e-12);
    ASSERT_TRUE(ibug_index(o.name) && *ibug_index(o.name) <= 16) << o.name;
    double nearest = std::numeric_limits<double>::infinity();
    for (Eigen::Index v = 0; v < skin->mesh.V.rows(); ++v) {
      const Eigen::Vector3d d = skin->mesh.V.row(v).transpose() - o.eye;
      nearest = std::min(nearest, (d - o.direction * o.direction.dot(d)).norm());
    }
    near_skin += nearest * 10 < 5.0;  // cm
  }
  EXPECT_GT(near_skin, static_cast<int>(0.9 * r.outline.size()));
}

// A mesh denser than BackendParams::max_triangles is detected on a clustered stand-in: with the
// limit set below the template's skin (28k triangles) every point comes back as a point of the
// mesh itself (its triangle and barycentric weights), and the named points stay within 6 mm of the
// template's own landmarks, as the direct detection does.
TEST(FaceLandmarks, DenseMeshIsDetectedOnAStandInAndMappedBackOntoTheMesh) {
  FX_REQUIRE_SHARED(shared);
  const Skin* skin = ict_skin();
  ASSERT_NE(skin, nullptr);
  ASSERT_GT(skin->mesh.F.rows(), 15000);
  const LandmarkResult r =
      detect_landmarks_with(LandmarkBackend::Dlib, skin->mesh.V, skin->mesh.F, &model(), "ict", {.max_triangles = 15000});
  ASSERT_GE(r.landmarks.points.size(), 40u);
  for (const Landmark& l : r.landmarks.points) {
    ASSERT_GE(l.triangle, 0) << l.name;
    ASSERT_LT(l.triangle, skin->mesh.F.rows()) << l.name;
    const Eigen::Vector3i f = skin->mesh.F.row(l.triangle);
    const Eigen::Vector3d p = l.barycentric(0) * skin->mesh.V.row(f(0)) + l.barycentric(1) * skin->mesh.V.row(f(1)) +
                              l.barycentric(2) * skin->mesh.V.row(f(2));
    EXPECT_LT((p - l.xyz).norm(), 1e-9) << l.name;
  }
  for (const auto& s : kSemanticLandmarks) {
    const Landmark* l = r.landmarks.find(s.name);
    ASSERT_NE(l, nullptr) << s.name;
    EXPECT_LT((l->xyz - skin->truth68.row(s.ibug).transpose()).norm() * 10, 6.0) << s.name;
  }
}

// A look that hides the face (every vertex a random colour) leaves the detector nothing in the
// painted views: it falls back to the shaded geometry and finds the face there. A skin-coloured
// look paints them.
TEST(FaceLandmarks, APaintedLookIsUsedWhereItShowsTheFaceAndTheShadedGeometryWhereNot) {
  FX_REQUIRE_SHARED(shared);
  const Skin* skin = ict_skin();
  ASSERT_NE(skin, nullptr);
  render::SurfaceLook noise;
  std::srand(7);
  noise.vertex_colour = (Eigen::MatrixX3f::Random(skin->mesh.V.rows(), 3).array() + 1.f) / 2.f;
  const LandmarkResult hidden = detect_landmarks(skin->mesh.V, skin->mesh.F, model(), {}, "ict", &noise);
  EXPECT_FALSE(hidden.painted);
  EXPECT_NE(hidden.landmarks.find("nose_tip"), nullptr);
  render::SurfaceLook skin_coloured;
  skin_coloured.vertex_colour = render::RenderParams{}.albedo.transpose().replicate(skin->mesh.V.rows(), 1);
  const LandmarkResult painted = detect_landmarks(skin->mesh.V, skin->mesh.F, model(), {}, "ict", &skin_coloured);
  EXPECT_TRUE(painted.painted);
  EXPECT_FALSE(painted.texture_v_flipped);  // no texture to turn
  for (const auto& s : kSemanticLandmarks) {
    const Landmark* l = painted.landmarks.find(s.name);
    ASSERT_NE(l, nullptr) << s.name;
    EXPECT_LT((l->xyz - skin->truth68.row(s.ibug).transpose()).norm() * 10, 6.0) << s.name;
  }
  LandmarkParams unpainted;
  unpainted.paint = false;
  EXPECT_FALSE(detect_landmarks(skin->mesh.V, skin->mesh.F, model(), unpainted, "ict", &skin_coloured).painted);
}

// The real scan's OBJ writes v down its texture (the beard where the nose is): the detector is
// shown the look both ways and paints with the turned one. Given the turned coordinates, it
// keeps them as they are — and finds the same points either way.
TEST(FaceLandmarksRealData, AScansTextureWrittenWithVDownIsTurnedTheRightWayUp) {
  FX_REQUIRE_SHARED(shared);
  const std::string path = (shared / "data/lee-perry-smith/LeePerrySmith.obj").string();
  const Mesh mesh = read_mesh(path);
  const CleanResult cleaned = clean_mesh(mesh, {}, path);
  const DecodedLook look = decode_surface_look(cleaned_surface_colour(read_surface_colour(mesh, path), mesh, cleaned));
  ASSERT_EQ(look.look.textures.size(), 1u);
  const LandmarkResult as_written = detect_landmarks(cleaned.mesh.V, cleaned.mesh.F, model(), {}, path, &look.look);
  EXPECT_TRUE(as_written.painted);
  EXPECT_TRUE(as_written.texture_v_flipped);
  render::SurfaceLook upright = look.look;
  upright.corner_uv.col(1) = Eigen::VectorXf::Ones(upright.corner_uv.rows()) - upright.corner_uv.col(1);
  const LandmarkResult turned = detect_landmarks(cleaned.mesh.V, cleaned.mesh.F, model(), {}, path, &upright);
  EXPECT_TRUE(turned.painted);
  EXPECT_FALSE(turned.texture_v_flipped);
  ASSERT_EQ(turned.landmarks.points.size(), as_written.landmarks.points.size());
  for (std::size_t i = 0; i < turned.landmarks.points.size(); ++i)
    EXPECT_LT((turned.landmarks.points[i].xyz - as_written.landmarks.points[i].xyz).norm(), 1e-6 * as_written.interocular)
        << turned.landmarks.points[i].name;
}

// A coarse mesh (BackendParams::min_triangles) is detected on its Loop subdivision: the template's
// skin clustered to about 5k triangles still gives all its named points, each a point of the
// coarse mesh itself, near the template's own landmarks.
TEST(FaceLandmarks, ACoarseMeshIsDetectedOnItsSubdivisionAndMappedBackOntoItself) {
  FX_REQUIRE_SHARED(shared);
  const Skin* skin = ict_skin();
  ASSERT_NE(skin, nullptr);
  const ClusteredMesh coarse = cluster_vertices(skin->mesh.V, skin->mesh.F, {.target_triangles = 5000});
  ASSERT_LT(coarse.F.rows(), 20000);
  const LandmarkResult r = detect_landmarks_with(LandmarkBackend::Dlib, coarse.V, coarse.F, &model(), "coarse");
  ASSERT_GE(r.landmarks.points.size(), 40u);
  for (const Landmark& l : r.landmarks.points) {
    ASSERT_GE(l.triangle, 0) << l.name;
    ASSERT_LT(l.triangle, coarse.F.rows()) << l.name;
    const Eigen::Vector3i f = coarse.F.row(l.triangle);
    const Eigen::Vector3d p = l.barycentric(0) * coarse.V.row(f(0)) + l.barycentric(1) * coarse.V.row(f(1)) +
                              l.barycentric(2) * coarse.V.row(f(2));
    EXPECT_LT((p - l.xyz).norm(), 1e-9) << l.name;
  }
  auto named_error = [&](const LandmarkResult& res) {
    double sum = 0;
    for (const auto& s : kSemanticLandmarks) {
      const Landmark* l = res.landmarks.find(s.name);
      if (!l) return std::numeric_limits<double>::infinity();
      sum += (l->xyz - skin->truth68.row(s.ibug).transpose()).norm() * 10;
    }
    return sum / std::size(kSemanticLandmarks);
  };
  // Measured 3.3 mm; detected on the coarse mesh as it is, some named points are not found.
  EXPECT_LT(named_error(r), 4.5);
}

}  // namespace
}  // namespace fx::detect
