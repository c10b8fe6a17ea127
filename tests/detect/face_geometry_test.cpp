// Tests of detect/face_geometry.cpp: redrawing an eye on the rim of its opening, on synthetic
// depth images (no renderer, no learned model).
#include "detect/face_geometry.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

namespace fx::detect::internal {
namespace {

constexpr int kSize = 200;
constexpr double kFront = 100;  // depth of the lids, brow and cheek around the eye
constexpr double kStep = 5;     // the depth step below the front that counts as an opening
constexpr std::array<int, 6> kEye = {36, 37, 38, 39, 40, 41};

// A render whose depth at each pixel centre is `depth(dx, dy)`, offsets from the image centre.
render::Render depth_image(const std::function<double(double, double)>& depth) {
  render::Render r;
  r.width = r.height = kSize;
  r.depth.resize(static_cast<std::size_t>(kSize) * kSize);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      r.depth[static_cast<std::size_t>(y) * kSize + x] = static_cast<float>(depth(x + 0.5 - 100, y + 0.5 - 100));
  return r;
}

// dlib's eye: corners 40 px apart about the image centre, lids 6 px above and below.
FaceDetection2D dlib_eye() {
  FaceDetection2D d;
  const double xy[6][2] = {{80, 100}, {93, 94}, {107, 94}, {120, 100}, {107, 106}, {93, 106}};
  for (int i = 0; i < 6; ++i) d.points.row(kEye[i]) << xy[i][0], xy[i][1];
  return d;
}

bool inside_ellipse(double dx, double dy, double a, double b) { return (dx / a) * (dx / a) + (dy / b) * (dy / b) < 1; }

// An open socket: an opening 44 × 14 px whose floor lies 20 units behind the lids. The eye's
// corners go to the opening's ends, the lids to its rim.
TEST(SnapEyeToOpening, OpenSocketMovesTheEyeOntoItsRim) {
  const render::Render r =
      depth_image([](double dx, double dy) { return inside_ellipse(dx, dy, 22, 7) ? kFront + 20 : kFront; });
  FaceDetection2D d = dlib_eye();
  snap_eye_to_opening(r, d, kEye, kStep, LandmarkParams{});
  EXPECT_NEAR(d.points(36, 0), 78, 1.5);
  EXPECT_NEAR(d.points(39, 0), 122, 1.5);
  for (int k : {37, 38}) EXPECT_NEAR(d.points(k, 1), 100 - 6.6, 1.5) << k;  // the rim at a third of the way
  for (int k : {40, 41}) EXPECT_NEAR(d.points(k, 1), 100 + 6.6, 1.5) << k;
}

// A scanned eye closed over by the eyeball deep in its orbit: a smooth bowl 8 units deep. Its
// part deeper than the step is a pocket of an eye's size, but its edge is no silhouette: the
// eye stays as dlib drew it.
TEST(SnapEyeToOpening, EyeClosedOverByAnEyeballStaysAsDrawn) {
  const render::Render r = depth_image([](double dx, double dy) {
    const double q = (dx / 30) * (dx / 30) + (dy / 20) * (dy / 20);
    return kFront + 8 * std::max(0.0, 1 - q);
  });
  const FaceDetection2D before = dlib_eye();
  FaceDetection2D d = before;
  snap_eye_to_opening(r, d, kEye, kStep, LandmarkParams{});
  EXPECT_EQ(d.points, before.points);
  // With the silhouette test off, the same bowl would have moved the eye (the test above is
  // not passing for want of a pocket).
  LandmarkParams any_rim;
  any_rim.min_rim_jump_share = 0;
  snap_eye_to_opening(r, d, kEye, kStep, any_rim);
  EXPECT_NE(d.points, before.points);
}

// A scan's hole around the eye (nothing behind it: background): not an opening into a socket.
TEST(SnapEyeToOpening, HoleShowingBackgroundIsNoOpening) {
  const render::Render r = depth_image(
      [](double dx, double dy) { return inside_ellipse(dx, dy, 22, 7) ? std::numeric_limits<double>::infinity() : kFront; });
  const FaceDetection2D before = dlib_eye();
  FaceDetection2D d = before;
  snap_eye_to_opening(r, d, kEye, kStep, LandmarkParams{});
  EXPECT_EQ(d.points, before.points);
}

}  // namespace
}  // namespace fx::detect::internal

namespace fx::detect::internal {
namespace {

// Pixels not of the background (RenderParams::background, 0.25 grey).
std::vector<char> silhouette(const render::Render& r) {
  std::vector<char> in(r.rgb.size() / 3);
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = std::abs(static_cast<int>(r.rgb[3 * i]) - 64) > 2;
  return in;
}

// The orientation search renders each axis direction for its first up and screens the other
// three on that image turned; the up that screens best is rendered itself. A turned image shows
// what a render from its up shows (the lights aside, which stay with the camera): an asymmetric
// mesh, so that a wrong turn shows in the silhouette.
TEST(DetectionScene, SearchViewsAreScreenedOnTheFirstViewTurned) {
  const Mesh s = test::concatenate(test::sphere_mesh(1.0, 3, Eigen::Vector3d::Zero()),
                                   test::sphere_mesh(0.4, 2, Eigen::Vector3d(0.9, 0.5, 0.2)));
  const DetectionScene scene(s.V, s.F, 100000);
  std::vector<render::Render> seen;
  std::vector<ViewRecord> views;
  const ViewScore score = [&](const render::Render& r) {  // each image scores above the last
    seen.push_back(r);
    return std::optional<double>(static_cast<double>(seen.size()));
  };
  scene.search(64, score, "two spheres", views, /*refine=*/false);
  ASSERT_EQ(views.size(), 24u);
  // Per direction: the first up rendered, three turned, and the best screened (the last) rendered.
  ASSERT_EQ(seen.size(), 30u);
  for (std::size_t d = 0; d < 6; ++d)
    for (std::size_t k = 0; k < 4; ++k) {
      const ViewRecord& v = views[4 * d + k];
      EXPECT_EQ(std::isnan(v.score), k == 1 || k == 2) << d << " " << k;
      const render::Render direct = scene.renderer.render(
          render::frame_sphere(scene.center, scene.radius, v.view_direction, v.up, {.width = 64, .height = 64}),
          {.ids = false});
      const std::vector<char> want = silhouette(direct), got = silhouette(seen[5 * d + k]);
      ASSERT_EQ(want.size(), got.size());
      std::size_t same = 0, covered = 0;
      for (std::size_t i = 0; i < want.size(); ++i) same += want[i] == got[i], covered += want[i];
      EXPECT_GT(covered, want.size() / 10) << d << " " << k;
      EXPECT_GT(static_cast<double>(same), 0.99 * static_cast<double>(want.size())) << d << " " << k;
      if (k == 3) {
        EXPECT_EQ(seen[5 * d + 4].rgb, direct.rgb) << d;
      }
    }
}

}  // namespace
}  // namespace fx::detect::internal
