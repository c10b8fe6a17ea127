// Tests of detect/surface_look.cpp: a mesh file's images decoded for the renderer.
#include "detect/surface_look.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

namespace fx::detect {
namespace {

// A PNG of w×h pixels: red increasing to the right, blue downwards, green 7.
std::string gradient_png(int w, int h) {
  cv::Mat bgr(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(y * 255 / (h - 1)), 7, static_cast<uchar>(x * 255 / (w - 1)));
  std::vector<uchar> bytes;
  cv::imencode(".png", bgr, bytes);
  return std::string(bytes.begin(), bytes.end());
}

SurfaceColour two_triangles(std::vector<EncodedImage> images, std::vector<int> triangle_image) {
  SurfaceColour c;
  c.images = std::move(images);
  c.triangle_image = std::move(triangle_image);
  c.corner_uv = Eigen::MatrixX2d::Random(6, 2);
  return c;
}

TEST(SurfaceLook, ImagesAreDecodedInRgbTopRowFirstWithTheirCoordinates) {
  const SurfaceColour c = two_triangles({{"a.png", gradient_png(16, 8)}}, {0, -1});
  const DecodedLook d = decode_surface_look(c);
  EXPECT_TRUE(d.problems.empty());
  ASSERT_EQ(d.look.textures.size(), 1u);
  const render::TextureImage& t = d.look.textures[0];
  ASSERT_EQ(t.width, 16);
  ASSERT_EQ(t.height, 8);
  const auto px = [&](int x, int y, int ch) { return int(t.rgb[(y * 16 + x) * 3 + ch]); };
  EXPECT_EQ(px(0, 0, 0), 0);  // red grows to the right
  EXPECT_EQ(px(15, 0, 0), 255);
  EXPECT_EQ(px(0, 0, 2), 0);  // blue grows downwards: the top row is first
  EXPECT_EQ(px(0, 7, 2), 255);
  EXPECT_EQ(px(5, 5, 1), 7);
  EXPECT_EQ(d.look.triangle_texture, (std::vector<int>{0, -1}));
  EXPECT_TRUE(d.look.corner_uv.isApprox(c.corner_uv.cast<float>()));
}

TEST(SurfaceLook, AnUndecodableImageIsNamedAndItsTrianglesGoUnpaintedALargeOneIsShrunk) {
  const SurfaceColour c = two_triangles({{"broken.png", "not an image"}, {"big.png", gradient_png(300, 100)}}, {0, 1});
  const DecodedLook d = decode_surface_look(c, {.max_texture_size = 150});
  ASSERT_EQ(d.problems.size(), 1u);
  EXPECT_NE(d.problems[0].find("broken.png"), std::string::npos);
  ASSERT_EQ(d.look.textures.size(), 1u);
  EXPECT_EQ(d.look.textures[0].width, 150);  // the longer side to the limit, the aspect kept
  EXPECT_EQ(d.look.textures[0].height, 50);
  EXPECT_EQ(d.look.triangle_texture, (std::vector<int>{-1, 0}));
  // Only vertex colours: a look without textures.
  SurfaceColour v;
  v.vertex_colour = Eigen::MatrixX3d::Constant(3, 3, 0.5);
  const DecodedLook dv = decode_surface_look(v);
  EXPECT_TRUE(dv.look.textures.empty());
  EXPECT_FALSE(dv.look.empty());
  EXPECT_TRUE(decode_surface_look(SurfaceColour{}).look.empty());
}

TEST(SurfaceLook, ASubdividedLookKeepsEachTrianglesTextureAndInterpolatesItsCoordinates) {
  const Eigen::MatrixX3d V{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const Eigen::MatrixX3i F{{0, 1, 2}, {0, 2, 3}};
  render::SurfaceLook look;
  look.textures.resize(1);
  look.triangle_texture = {0, -1};
  look.corner_uv.resize(6, 2);
  for (int t = 0; t < 2; ++t)
    for (int k = 0; k < 3; ++k) look.corner_uv.row(3 * t + k) = V.row(F(t, k)).head<2>().cast<float>();
  look.vertex_colour = V.cast<float>();  // a colour per vertex: its position
  const Subdivision s = loop_subdivide(V, F);
  const render::SurfaceLook d = subdivided_look(look, F, s);
  ASSERT_EQ(d.triangle_texture.size(), 8u);
  EXPECT_EQ(d.triangle_texture, (std::vector<int>{0, 0, 0, 0, -1, -1, -1, -1}));
  ASSERT_EQ(d.corner_uv.rows(), 24);
  // On the flat square the texture coordinates equal the corners' original places: each new
  // corner's coordinates are the midpoint of its parent's edge, as the edge vertex is.
  for (int t = 0; t < 4; ++t)
    for (int k = 0; k < 3; ++k) {
      const auto& o = s.origin[s.F(t, k)];
      const Eigen::RowVector2f mid = 0.5f * (V.row(o[0]) + V.row(o[1])).head<2>().cast<float>();
      EXPECT_TRUE(d.corner_uv.row(3 * t + k).isApprox(mid)) << t << " " << k;
    }
  ASSERT_EQ(d.vertex_colour.rows(), s.V.rows());
  for (Eigen::Index v = 0; v < s.V.rows(); ++v) {
    const auto& o = s.origin[v];
    EXPECT_TRUE(d.vertex_colour.row(v).isApprox(0.5f * (look.vertex_colour.row(o[0]) + look.vertex_colour.row(o[1]))));
  }
}

}  // namespace
}  // namespace fx::detect
