// Tests of detect/geometric_landmarks.cpp and landmark_backend.cpp: landmarks without a learned
// landmark model, and the backend choice.
#include "detect/geometric_landmarks.h"
#include "core/errors.h"
#include "detect/landmark_backend.h"
#include "ict_skin.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <numbers>

namespace fx::detect {
namespace {

using test_data::angle_deg;
using test_data::ict_skin;
using test_data::Skin;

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

INSTANTIATE_TEST_SUITE_P(Rotations, GeometricRecovery,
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
