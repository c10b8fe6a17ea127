#include "core/clean/clean_mesh.h"
#include "core/errors.h"
#include "core/io/landmark_io.h"
#include "core/io/mesh_io.h"
#include "detect/face_landmarks.h"
#include "detect/geometric_landmarks.h"
#include "detect/landmark_backend.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <numbers>

namespace fx::detect {
namespace {

const DlibFaceModel& model() {
  static const DlibFaceModel m;  // 0.7 s: load once for the whole suite
  return m;
}

TEST(DlibFaceModel, MissingModelIsIoError) {
  EXPECT_THROW(DlibFaceModel("/nonexistent/predictor.dat"), IoError);
}

TEST(FaceLandmarks, NoFaceOnASphereIsAClearError) {
  const Mesh s = test::sphere_mesh(5.0, 3);
  try {
    detect_landmarks(s.V, s.F, model(), {}, "sphere.obj");
    FAIL() << "a face was found on a sphere";
  } catch (const NoFaceError& e) {
    EXPECT_NE(std::string(e.what()).find("no face found in sphere.obj after"), std::string::npos) << e.what();
  }
}

struct Skin {
  Mesh mesh;                 // ICT skin, cleaned
  Eigen::MatrixX3d truth68;  // the 68 landmark vertices
};

const Skin* ict_skin() {
  static const Skin* skin = [] () -> const Skin* {
    const auto shared = test::shared_dir();
    if (shared.empty()) return nullptr;  // the tests say why (FX_REQUIRE_SHARED)
    const Mesh t = read_mesh((shared / "data/ict-facekit/template/neutral.obj").string());
    const LandmarkSet lm = read_vertex_landmarks((shared / "data/ict-facekit/FaceXModel/vertex_indices.json").string(), t);
    auto* s = new Skin{clean_mesh(t, {.weld = false}).mesh, Eigen::MatrixX3d(68, 3)};
    for (int k = 0; k < 68; ++k) s->truth68.row(k) = lm.points[k].xyz.transpose();
    return s;
  }();
  return skin;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / std::numbers::pi;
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

INSTANTIATE_TEST_SUITE_P(
    Rotations, OrientationRecovery,
    ::testing::Values(std::tuple{"z_up", Eigen::Vector3d(1, 0, 0), 90.0},
                      std::tuple{"upside_down", Eigen::Vector3d(0, 0, 1), 180.0},
                      std::tuple{"facing_x_rolled", Eigen::Vector3d(1, 1, 0.3), 75.0},
                      std::tuple{"yaw_35", Eigen::Vector3d(0, 1, 0), 35.0}),
    [](const auto& param_info) { return std::string(std::get<0>(param_info.param)); });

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
  const LandmarkResult r = detect_landmarks_with(LandmarkBackend::Dlib, skin->mesh.V, skin->mesh.F, &model(), "ict",
                                                 {.max_triangles = 15000});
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

}  // namespace
}  // namespace fx::detect

namespace fx::detect {
namespace {

// The geometric backend, without any learned landmark model: the same rotations are recovered
// and its 9 points land near the template's own (measured on the template: 0.4–6.5 mm).
class GeometricRecovery : public ::testing::TestWithParam<std::tuple<const char*, Eigen::Vector3d, double>> {};

TEST_P(GeometricRecovery, FrameAndNamedPoints) {
  FX_REQUIRE_SHARED(shared);
  const Skin* skin = ict_skin();
  ASSERT_NE(skin, nullptr);
  const auto [name, axis, degrees] = GetParam();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(degrees * std::numbers::pi / 180, axis.normalized()).toRotationMatrix();
  const double scale = 10;  // cm -> mm
  const Eigen::RowVector3d shift(30, -120, 200);
  const Eigen::MatrixX3d V = (scale * skin->mesh.V * R.transpose()).rowwise() + shift;
  const LandmarkResult r = detect_landmarks_with(LandmarkBackend::Geometric, V, skin->mesh.F, nullptr, name);
  EXPECT_LT(angle_deg(r.face_frame.col(0), R.col(0)), 10.0) << name;  // subject's left: +X
  EXPECT_LT(angle_deg(r.face_frame.col(2), R.col(2)), 25.0) << name;  // out of the face: +Z
  ASSERT_EQ(r.landmarks.points.size(), 9u) << name;
  for (const Landmark& l : r.landmarks.points) {
    const int k = *ibug_index(l.name);
    const Eigen::Vector3d truth = scale * R * skin->truth68.row(k).transpose() + shift.transpose();
    EXPECT_LT((l.xyz - truth).norm(), 12.0) << name << " " << l.name << " error in mm";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Rotations, GeometricRecovery,
    ::testing::Values(std::tuple{"z_up", Eigen::Vector3d(1, 0, 0), 90.0},
                      std::tuple{"upside_down", Eigen::Vector3d(0, 0, 1), 180.0},
                      std::tuple{"yaw_25", Eigen::Vector3d(0, 1, 0), 25.0}),
    [](const auto& param_info) { return std::string(std::get<0>(param_info.param)); });

TEST(GeometricLandmarks, NoFaceOnASphereAndMissingCascadeAreClearErrors) {
  const Mesh s = test::sphere_mesh(5.0, 3);
  try {
    detect_landmarks_with(LandmarkBackend::Geometric, s.V, s.F, nullptr, "sphere.obj");
    FAIL() << "a face was found on a sphere";
  } catch (const NoFaceError& e) {
    EXPECT_NE(std::string(e.what()).find("no face found in sphere.obj after"), std::string::npos) << e.what();
  }
  EXPECT_THROW(detect_landmarks_geometric(s.V, s.F, {.cascade = "/nonexistent/cascade.xml"}), IoError);
  EXPECT_THROW(detect_landmarks_with(LandmarkBackend::Dlib, s.V, s.F, nullptr, "x"), InvalidInputError);
  EXPECT_EQ(parse_landmark_backend("geometric"), LandmarkBackend::Geometric);
  EXPECT_FALSE(parse_landmark_backend("magic").has_value());
}

}  // namespace
}  // namespace fx::detect
