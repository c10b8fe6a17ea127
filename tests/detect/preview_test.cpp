// Review pictures: what is drawn lands where it should, sizes follow the parameters, bad input
// writes nothing. PNGs are decoded back with OpenCV.
#include "core/errors.h"
#include "detect/comparison.h"
#include "detect/overlay.h"
#include "detect/preview_sheet.h"
#include "render/offscreen_renderer.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>

namespace fx::detect {
namespace {

namespace fs = std::filesystem;

render::Render sphere_render(const Mesh& sphere, int size, bool colour = true) {
  const render::OffscreenRenderer renderer(sphere.V, sphere.F);
  return renderer.render(
      render::frame_points(sphere.V, -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), {.width = size, .height = size}),
      {.shaded = colour});
}

TEST(Overlay, PointsAreDrawnInTheirColourWhereTheyProject) {
  test::TempDir dir;
  const Mesh sphere = test::sphere_mesh(1.0, 3);
  const render::Render r = sphere_render(sphere, 256);
  const Eigen::Vector2d centre = r.camera.project(Eigen::Vector3d(0, 0, 1)).head<2>();
  write_overlay_png(r, {{centre, "tip", {255, 0, 0}}}, dir.file("o.png"));
  const cv::Mat img = cv::imread(dir.file("o.png"), cv::IMREAD_COLOR);
  ASSERT_EQ(img.cols, 256);
  ASSERT_EQ(img.rows, 256);
  const cv::Vec3b at = img.at<cv::Vec3b>(static_cast<int>(centre.y()), static_cast<int>(centre.x()));
  EXPECT_EQ(at, cv::Vec3b(0, 0, 255));  // BGR: the point's red
  const cv::Vec3b corner = img.at<cv::Vec3b>(2, 2);
  EXPECT_EQ(corner, cv::Vec3b(64, 64, 64));  // the renderer's background, untouched
}

TEST(Overlay, DepthIsBrightNearAndBlackOverBackground) {
  test::TempDir dir;
  const Mesh sphere = test::sphere_mesh(1.0, 3);
  const render::Render r = sphere_render(sphere, 128);
  write_depth_png(r, dir.file("d.png"));
  const cv::Mat img = cv::imread(dir.file("d.png"), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(img.empty());
  const int centre = img.at<unsigned char>(64, 64), rim = img.at<unsigned char>(64, 64 + 40);
  EXPECT_GT(centre, rim);  // the sphere's front is nearer than its side
  EXPECT_EQ(img.at<unsigned char>(1, 1), 0);
}

TEST(Overlay, ARenderWithoutColourIsRefusedAndNothingIsWritten) {
  test::TempDir dir;
  const Mesh sphere = test::sphere_mesh(1.0, 1);
  EXPECT_THROW(write_overlay_png(sphere_render(sphere, 64, false), {}, dir.file("o.png")), InvalidInputError);
  EXPECT_FALSE(fs::exists(dir.file("o.png")));
}

// Manual red, automatic yellow, refined cyan at their points, and a legend at the top left
// saying which is which in words, its dots in the same colours.
TEST(Comparison, ManualRedAutomaticYellowRefinedCyanAndALegend) {
  test::TempDir dir;
  const Mesh sphere = test::sphere_mesh(1.0, 3);
  render::FaceView view;
  view.direction = -Eigen::Vector3d::UnitZ();
  view.center = Eigen::Vector3d::Zero();
  view.radius = 1.0;
  const Eigen::Vector3d manual(-0.3, 0, 0.95), automatic(0.3, 0, 0.95), refined(0, 0.3, 0.95);
  write_landmark_pairs_png(sphere.V, sphere.F, view, {{"", automatic, manual, refined}}, dir.file("c.png"), 300);
  const cv::Mat img = cv::imread(dir.file("c.png"), cv::IMREAD_COLOR);
  ASSERT_EQ(img.cols, 300);
  render::FramingParams framing;
  framing.width = framing.height = 300;
  framing.fill = 0.95;
  const render::Camera camera = render::frame_view(view, sphere.V, framing);
  const Eigen::Vector3d m = camera.project(manual), a = camera.project(automatic);
  EXPECT_EQ(img.at<cv::Vec3b>(static_cast<int>(m.y()), static_cast<int>(m.x())), cv::Vec3b(60, 60, 255));
  EXPECT_EQ(img.at<cv::Vec3b>(static_cast<int>(a.y()), static_cast<int>(a.x())), cv::Vec3b(0, 220, 255));
  const Eigen::Vector3d f = camera.project(refined);
  EXPECT_EQ(img.at<cv::Vec3b>(static_cast<int>(f.y()), static_cast<int>(f.x())), cv::Vec3b(255, 200, 0));
  // The legend's dots: one line each (12 px at this size), manual, automatic, refined.
  EXPECT_EQ(img.at<cv::Vec3b>(8, 9), cv::Vec3b(60, 60, 255));
  EXPECT_EQ(img.at<cv::Vec3b>(20, 9), cv::Vec3b(0, 220, 255));
  EXPECT_EQ(img.at<cv::Vec3b>(32, 9), cv::Vec3b(255, 200, 0));
  // Without refined points the legend does not name them.
  write_landmark_pairs_png(sphere.V, sphere.F, view, {{"", automatic, manual, std::nullopt}}, dir.file("d.png"), 300);
  const cv::Mat two = cv::imread(dir.file("d.png"), cv::IMREAD_COLOR);
  EXPECT_NE(two.at<cv::Vec3b>(32, 9), cv::Vec3b(255, 200, 0));
}

// A sphere fitted onto itself, every vertex skin at distance 0.
PreviewInput sphere_on_itself(const Mesh& sphere, const std::vector<char>& skin) {
  PreviewInput in;
  in.target_V = &sphere.V;
  in.target_F = &sphere.F;
  in.fitted_V = &sphere.V;
  in.fitted_F = &sphere.F;
  in.skin = &skin;
  in.distance = Eigen::VectorXd::Zero(sphere.vertex_count());
  return in;
}

TEST(PreviewSheet, LayoutFollowsTheParametersAndMissingInputsAreRefused) {
  test::TempDir dir;
  const Mesh sphere = test::sphere_mesh(1.0, 2);
  const std::vector<char> skin(sphere.vertex_count(), 1);
  const Eigen::MatrixX3d moved = sphere.V * 1.1;
  PreviewInput in = sphere_on_itself(sphere, skin);
  in.title = "sphere";
  for (int k = 0; k < 10; ++k) in.expressions.push_back(&moved), in.expression_names.push_back("e" + std::to_string(k));
  const PreviewParams p{.panel = 100, .thumb = 40, .columns = 4};
  write_preview_png(in, dir.file("p.png"), p);
  const cv::Mat img = cv::imread(dir.file("p.png"), cv::IMREAD_COLOR);
  EXPECT_EQ(img.cols, 300);                       // three panels
  EXPECT_EQ(img.rows, 28 + 100 + 3 * (40 + 16));  // title, panels, three rows of four thumbnails
  // The heat map of a zero distance is the colour map's low end (blue-ish), not grey (above the
  // colour scale and its labels in the panel's lower half).
  const cv::Vec3b heat = img.at<cv::Vec3b>(28 + 30, 250);
  EXPECT_GT(heat[0], heat[2]);
  in.skin = nullptr;
  EXPECT_THROW(write_preview_png(in, dir.file("q.png"), p), InvalidInputError);
  EXPECT_FALSE(fs::exists(dir.file("q.png")));
}

TEST(PreviewSheet, MaterialColoursAreDrawnAndHiddenGroupsLeftOut) {
  test::TempDir dir;
  const Mesh sphere = test::sphere_mesh(1.0, 2);
  const std::vector<char> skin(sphere.vertex_count(), 1);
  PreviewInput in = sphere_on_itself(sphere, skin);
  // Every triangle blue: the fitted panel (the middle one) is blue where the sphere is.
  Eigen::MatrixX3d colour = Eigen::MatrixX3d::Zero(sphere.F.rows(), 3);
  colour.col(2).setConstant(0.8);
  std::vector<char> drawn(sphere.F.rows(), 1);
  in.triangle_colour = &colour;
  in.triangle_drawn = &drawn;
  const PreviewParams p{.panel = 100, .thumb = 40, .columns = 4};
  write_preview_png(in, dir.file("blue.png"), p);
  const cv::Mat blue = cv::imread(dir.file("blue.png"), cv::IMREAD_COLOR);
  const cv::Vec3b centre = blue.at<cv::Vec3b>(28 + 50, 150);  // BGR
  EXPECT_GT(centre[0], 100);
  EXPECT_LT(centre[2], 20);
  // No triangle drawn: the middle panel's centre is background.
  std::fill(drawn.begin(), drawn.end(), 0);
  drawn[0] = 1;  // (one, so the panel is not empty; far from the centre)
  write_preview_png(in, dir.file("none.png"), p);
  const cv::Mat none = cv::imread(dir.file("none.png"), cv::IMREAD_COLOR);
  const cv::Vec3b bg = none.at<cv::Vec3b>(28 + 50, 150);
  EXPECT_LT(std::abs(bg[0] - bg[2]), 10);  // grey, not blue
  drawn.pop_back();
  EXPECT_THROW(write_preview_png(in, dir.file("bad.png"), p), InvalidInputError);
  EXPECT_FALSE(fs::exists(dir.file("bad.png")));
}

}  // namespace
}  // namespace fx::detect
