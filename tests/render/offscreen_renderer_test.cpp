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

TEST(Render, CubeFrontFaceDepthAndIdsAreExact) {
  const Mesh cube = test::cube_mesh();  // [0,1]^3; faces 2,3 are the top (z = 1) face
  Camera c;
  c.orthographic = true;
  c.eye = Eigen::Vector3d(0.5, 0.5, 5);
  c.target = Eigen::Vector3d(0.5, 0.5, 0);
  c.ortho_height = 2.0;
  c.near_plane = 1;
  c.far_plane = 10;
  c.width = c.height = 64;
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
