// Tests of render/offscreen_renderer.cpp: OSMesa renders, exact depth and triangle ids, back-projection.
#include "render/offscreen_renderer.h"
#include "core/errors.h"
#include "render/camera.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <thread>

namespace fx::render {
namespace {

// An orthographic 64 px camera looking down −z at (0.5, 0.5), spanning `height` units, 5 above.
Camera looking_down(double height) {
  Camera c;
  c.orthographic = true;
  c.eye = Eigen::Vector3d(0.5, 0.5, 5);
  c.target = Eigen::Vector3d(0.5, 0.5, 0);
  c.ortho_height = height;
  c.near_plane = 1;
  c.far_plane = 10;
  c.width = c.height = 64;
  return c;
}

TEST(Render, CubeFrontFaceDepthAndIdsAreExact) {
  const Mesh cube = test::cube_mesh();  // [0,1]^3; faces 2,3 are the top (z = 1) face
  const Camera c = looking_down(2.0);
  const OffscreenRenderer renderer(cube.V, cube.F);
  const Render r = renderer.render(c);
  int front = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const int t = r.triangle_at(x, y);
      // The cube covers the central half of the image ([0,1] of a 2-unit view).
      const bool inside = x >= 16 && x < 48 && y >= 16 && y < 48;
      if (!inside) {
        EXPECT_EQ(t, -1) << x << "," << y;
        EXPECT_TRUE(std::isinf(r.depth_at(x, y)));
        continue;
      }
      ASSERT_TRUE(t == 2 || t == 3) << x << "," << y << " -> " << t;
      EXPECT_NEAR(r.depth_at(x, y), 4.0, 1e-6);
      ++front;
    }
  EXPECT_EQ(front, 32 * 32);
  // Ids without the depth image: the same ids, no depth.
  const Render ids_only = renderer.render(c, {.depth = false});
  EXPECT_EQ(ids_only.triangle, r.triangle);
  EXPECT_TRUE(ids_only.depth.empty());
}

TEST(Render, SphereDepthMatchesAnalyticAndBackProjectionLiesOnTheMesh) {
  const double radius = 3.0;
  const Mesh s = test::sphere_mesh(radius, 4, Eigen::Vector3d(10, -4, 2));
  const Camera c = frame_sphere(Eigen::Vector3d(10, -4, 2), radius, Eigen::Vector3d(0, 0, -1), Eigen::Vector3d::UnitY(),
                                {.width = 128, .height = 128});
  const OffscreenRenderer renderer(s.V, s.F);
  const Render r = renderer.render(c);
  const double distance = (c.eye - c.target).norm();
  EXPECT_NEAR(r.depth_at(64, 64), distance - radius, 0.002 * radius);  // icosphere facets
  EXPECT_EQ(r.triangle_at(0, 0), -1);
  int hits = 0;
  for (int y = 0; y < 128; y += 3)
    for (int x = 0; x < 128; x += 3)
      for (const auto& [ox, oy] : {std::pair{0.5, 0.5}, std::pair{0.37, 0.61}}) {
        const auto sp = back_project(r, s.V, s.F, x + ox, y + oy);
        if (!sp) continue;
        ++hits;
        // On its triangle: valid barycentrics and the position they give.
        EXPECT_GE(sp->barycentric.minCoeff(), 0.0);
        EXPECT_NEAR(sp->barycentric.sum(), 1.0, 1e-12);
        const Eigen::Vector3d on_triangle = sp->barycentric(0) * s.V.row(s.F(sp->triangle, 0)).transpose() +
                                            sp->barycentric(1) * s.V.row(s.F(sp->triangle, 1)).transpose() +
                                            sp->barycentric(2) * s.V.row(s.F(sp->triangle, 2)).transpose();
        EXPECT_LT((sp->position - on_triangle).norm(), 1e-9 * radius);
        EXPECT_NEAR((sp->position - c.target).norm(), radius, 0.002 * radius);
        // The front surface, not the far side.
        EXPECT_GT((sp->position - c.target).dot((c.eye - c.target).normalized()), -1e-9);
        // Where the rasteriser saw the triangle (pixel centres) the point is on the camera ray.
        if (ox == 0.5) {
          Eigen::Vector3d o, d;
          c.pixel_ray(x + ox, y + oy, o, d);
          const Eigen::Vector3d off = (sp->position - o) - (sp->position - o).dot(d) * d;
          EXPECT_LT(off.norm(), 1e-6 * radius) << x << "," << y;
        }
      }
  EXPECT_GT(hits, 200);
}

TEST(Render, ShadedImageShowsTheObjectOnTheBackground) {
  const Mesh s = test::sphere_mesh(1.0, 3);
  const Camera c = frame_sphere(Eigen::Vector3d::Zero(), 1.0, Eigen::Vector3d(0, 0, -1), Eigen::Vector3d::UnitY(),
                                {.width = 64, .height = 64});
  const Render r = OffscreenRenderer(s.V, s.F).render(c);
  ASSERT_EQ(r.rgb.size(), 64u * 64 * 3);
  const auto px = [&](int x, int y, int ch) { return r.rgb[(y * 64 + x) * 3 + ch]; };
  EXPECT_EQ(px(0, 0, 0), px(0, 0, 2));         // grey background
  EXPECT_GT(px(32, 32, 0), px(0, 0, 0) + 80);  // lit skin, reddish
  EXPECT_GT(px(32, 32, 0), px(32, 32, 2));
  // Key light from upper left: the upper-left of the sphere is brighter than the lower right.
  EXPECT_GT(px(24, 24, 0), px(44, 44, 0));
  // Per-vertex colours replace the albedo: the vertices with x > 0 blue, the others the default,
  // so one half of the picture is blue and the other skin.
  Eigen::MatrixX3f colours = RenderParams{}.albedo.transpose().replicate(s.V.rows(), 1);
  for (Eigen::Index v = 0; v < s.V.rows(); ++v)
    if (s.V(v, 0) > 0) colours.row(v) << 0.1f, 0.2f, 0.9f;
  const Render blue = OffscreenRenderer(s.V, s.F).render(c, {.vertex_albedo = &colours});
  const auto bpx = [&](int x, int y, int ch) { return blue.rgb[(y * 64 + x) * 3 + ch]; };
  const bool left_blue = bpx(16, 32, 2) > bpx(16, 32, 0);
  EXPECT_NE(left_blue, bpx(48, 32, 2) > bpx(48, 32, 0));  // one half blue, the other skin
  EXPECT_EQ(bpx(0, 0, 0), px(0, 0, 0));                   // the background unchanged
  Eigen::MatrixX3f too_few = colours.topRows(3);
  EXPECT_THROW(OffscreenRenderer(s.V, s.F).render(c, {.vertex_albedo = &too_few}), fx::RenderError);
}

// A unit square in z = 0 as two triangles, facing +z, with UVs equal to its x and y.
struct PaintedSquare {
  Eigen::MatrixX3d V{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  Eigen::MatrixX3i F{{0, 1, 2}, {0, 2, 3}};
  SurfaceLook look;
  Camera camera = looking_down(1.0);  // the square fills the picture
  PaintedSquare() {
    look.corner_uv.resize(6, 2);
    for (int t = 0; t < 2; ++t)
      for (int k = 0; k < 3; ++k) look.corner_uv.row(3 * t + k) = V.row(F(t, k)).head<2>().cast<float>();
    look.triangle_texture = {0, 0};
  }
};

// A w×h checkerboard of `cells` cells a side, white where (cx + cy) is even, else dark red.
TextureImage checkerboard(int w, int h, int cells) {
  TextureImage t{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 3)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool white = ((x * cells / w) + (y * cells / h)) % 2 == 0;
      std::uint8_t* p = &t.rgb[(static_cast<std::size_t>(y) * w + x) * 3];
      p[0] = white ? 255 : 120, p[1] = white ? 255 : 10, p[2] = white ? 255 : 10;
    }
  return t;
}

TEST(Render, ATexturesPatternShowsInTheRenderTheRightWayUp) {
  PaintedSquare sq;
  // The image's top half white, its bottom half blue: with v up, the square's top (y = 1, the
  // image's top rows) must render white at the render's top.
  TextureImage halves{8, 8, std::vector<std::uint8_t>(8 * 8 * 3)};
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      std::uint8_t* p = &halves.rgb[(y * 8 + x) * 3];
      p[0] = y < 4 ? 255 : 0, p[1] = y < 4 ? 255 : 0, p[2] = 255;
    }
  sq.look.textures = {halves};
  const OffscreenRenderer renderer(sq.V, sq.F);
  const Render r = renderer.render(sq.camera, {.look = &sq.look, .look_shading = 0.0f});
  const auto px = [&](const Render& img, int x, int y, int ch) { return int(img.rgb[(y * 64 + x) * 3 + ch]); };
  EXPECT_GT(px(r, 32, 8, 0), 240);  // top: white
  EXPECT_LT(px(r, 32, 56, 0), 15);  // bottom: blue
  EXPECT_GT(px(r, 32, 56, 2), 240);
  // Unlit (look_shading 0) the colours are the texture's own; a checkerboard of 4 × 4 cells
  // alternates along a row of the render, cell by cell.
  sq.look.textures = {checkerboard(64, 64, 4)};
  const Render c = renderer.render(sq.camera, {.look = &sq.look, .look_shading = 0.0f});
  for (int cell = 0; cell < 4; ++cell) {
    const int x = cell * 16 + 8, y = 8;  // the top row of cells is the image's first cell row
    const bool white = cell % 2 == 0;
    EXPECT_EQ(px(c, x, y, 1) > 200, white) << "cell " << cell;
    EXPECT_EQ(px(c, x, y, 0) > 100, true) << "cell " << cell;
  }
  // Lit, the pattern stays (contrast) but is shaded; the id pass is the same as untextured.
  const Render lit = renderer.render(sq.camera, {.look = &sq.look});
  EXPECT_GT(px(lit, 8, 8, 1) - px(lit, 24, 8, 1), 100);
  EXPECT_EQ(lit.triangle, renderer.render(sq.camera).triangle);
  // A texture wider than the implementation takes (OpenGL's maximum is at most 16k here) is
  // halved until it fits, not refused.
  TextureImage stripes = checkerboard(65536, 2, 4);  // 2 rows: the second made like the first,
  for (std::size_t i = 0; i < stripes.rgb.size() / 2; ++i) stripes.rgb[stripes.rgb.size() / 2 + i] = stripes.rgb[i];
  sq.look.textures = {stripes};  // 4 vertical stripes that halving the height cannot blur
  const Render big = renderer.render(sq.camera, {.look = &sq.look, .look_shading = 0.0f});
  EXPECT_GT(px(big, 8, 8, 1), 200);
  EXPECT_LT(px(big, 24, 8, 1), 60);
}

TEST(Render, APaintedSurfaceKeepsVertexColoursWhereItHasNoTextureAndALookThatDoesNotFitIsRefused) {
  PaintedSquare sq;
  sq.look.textures = {checkerboard(8, 8, 1)};  // all white
  sq.look.triangle_texture = {0, -1};          // the upper-left triangle (0, 2, 3) takes colours
  sq.look.vertex_colour = Eigen::MatrixX3f::Constant(4, 3, 0.f);
  sq.look.vertex_colour.col(1).setOnes();  // green
  const OffscreenRenderer renderer(sq.V, sq.F);
  const Render r = renderer.render(sq.camera, {.look = &sq.look, .look_shading = 0.0f});
  const auto px = [&](int x, int y, int ch) { return int(r.rgb[(y * 64 + x) * 3 + ch]); };
  EXPECT_GT(px(48, 48, 0), 240);  // lower right: triangle 0, textured white
  EXPECT_LT(px(12, 12, 0), 15);   // upper left: triangle 1, green
  EXPECT_GT(px(12, 12, 1), 240);
  SurfaceLook bad = sq.look;
  bad.triangle_texture = {0, 1};  // no texture 1
  EXPECT_THROW(renderer.render(sq.camera, {.look = &bad}), fx::RenderError);
  bad = sq.look;
  bad.corner_uv.conservativeResize(3, 2);
  EXPECT_THROW(renderer.render(sq.camera, {.look = &bad}), fx::RenderError);
  bad = sq.look;
  bad.vertex_colour.conservativeResize(2, 3);
  EXPECT_THROW(renderer.render(sq.camera, {.look = &bad}), fx::RenderError);
  bad = sq.look;
  bad.textures[0].rgb.pop_back();
  EXPECT_THROW(renderer.render(sq.camera, {.look = &bad}), fx::RenderError);
}

TEST(Render, ContextIsPerThreadAndReusableAcrossSizes) {
  const Mesh s = test::sphere_mesh(1.0, 2);
  const OffscreenRenderer renderer(s.V, s.F);
  for (int size : {32, 96, 48}) {
    const Camera c = frame_sphere(Eigen::Vector3d::Zero(), 1.0, Eigen::Vector3d(0, 0, -1), Eigen::Vector3d::UnitY(),
                                  {.width = size, .height = size});
    EXPECT_GE(renderer.render(c).triangle_at(size / 2, size / 2), 0);
  }
  int other_thread_hit = -2;
  std::thread t([&] {
    const OffscreenRenderer own(s.V, s.F);
    const Camera c = frame_sphere(Eigen::Vector3d::Zero(), 1.0, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::UnitY(),
                                  {.width = 32, .height = 32});
    other_thread_hit = own.render(c).triangle_at(16, 16);
  });
  t.join();
  EXPECT_GE(other_thread_hit, 0);
}

}  // namespace
}  // namespace fx::render
