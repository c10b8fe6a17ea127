// Tests of render/zbuffer.cpp: CPU triangle-id z-buffers, whole and redrawn where shapes moved.
#include "render/zbuffer.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

namespace fx::render {
namespace {

Camera looking_down_minus_z(bool orthographic) {
  Camera c;
  c.eye = Eigen::Vector3d(0, 0, 10);
  c.target = Eigen::Vector3d::Zero();
  c.up = Eigen::Vector3d::UnitY();
  c.width = 64;
  c.height = 48;
  c.orthographic = orthographic;
  c.ortho_height = 4;
  c.vertical_fov_deg = 25;
  c.near_plane = 1;
  c.far_plane = 30;
  return c;
}

// Two unit squares facing the camera: one at z = 0 (rows 0–1 of F), a smaller one at z = 1 in
// front of its middle (rows 2–3).
Mesh two_squares() {
  Mesh m;
  m.V.resize(8, 3);
  m.V << -1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0,  //
      -0.5, -0.5, 1, 0.5, -0.5, 1, 0.5, 0.5, 1, -0.5, 0.5, 1;
  m.F.resize(4, 3);
  m.F << 0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7;
  return m;
}

int count(const std::vector<int>& ids, int lo, int hi) {
  return static_cast<int>(std::count_if(ids.begin(), ids.end(), [&](int t) { return t >= lo && t <= hi; }));
}

TEST(ZBuffer, TheNearerTriangleWinsWhateverTheOrderAndDepthsAreExact) {
  for (const bool ortho : {true, false}) {
    const Camera c = looking_down_minus_z(ortho);
    const Mesh m = two_squares();
    const ZBuffer z = draw_zbuffer(project_vertices(m.V, c), m.F, c);
    ASSERT_EQ(z.ids.size(), 64u * 48u);
    const int front = count(z.ids, 2, 3), back = count(z.ids, 0, 1);
    EXPECT_GT(front, 50) << ortho;
    EXPECT_GT(back, front) << ortho;
    // The image centre is the front square's, at depth 9; a pixel near the big one's corner the
    // back one's, at depth 10 (in perspective too: the key interpolates 1/depth).
    const std::size_t centre = 24 * 64 + 32;
    EXPECT_GE(z.ids[centre], 2);
    EXPECT_NEAR(depth_of_key(z.keys[centre], c), 9.0, 1e-9);
    for (std::size_t i = 0; i < z.ids.size(); ++i)
      if (z.ids[i] == 0 || z.ids[i] == 1) {
        EXPECT_NEAR(depth_of_key(z.keys[i], c), 10.0, 1e-9) << i;
      }
    // The squares listed the other way round: each pixel shows the same square (which of its
    // two triangles takes a pixel centre on their shared edge goes by their rows).
    Eigen::MatrixX3i reversed = m.F.colwise().reverse();
    const ZBuffer r = draw_zbuffer(project_vertices(m.V, c), reversed, c);
    auto square = [](int t) { return t < 0 ? -1 : t / 2; };
    for (std::size_t i = 0; i < z.ids.size(); ++i)
      EXPECT_EQ(r.ids[i] < 0 ? -1 : 1 - square(r.ids[i]), square(z.ids[i])) << i;
  }
}

TEST(ZBuffer, WhatLiesBeyondTheFarPlaneOrBehindTheEyeIsNotDrawn) {
  Camera c = looking_down_minus_z(false);
  const Mesh m = two_squares();
  c.far_plane = 9.5;  // the back square lies beyond it
  const ZBuffer z = draw_zbuffer(project_vertices(m.V, c), m.F, c);
  EXPECT_EQ(count(z.ids, 0, 1), 0);
  EXPECT_GT(count(z.ids, 2, 3), 50);
  c.eye = Eigen::Vector3d(0, 0, 0.5);  // between the squares: the front one is behind the eye
  c.near_plane = 0.1;
  c.far_plane = 30;
  const ZBuffer inside = draw_zbuffer(project_vertices(m.V, c), m.F, c);
  EXPECT_EQ(count(inside.ids, 2, 3), 0);
  EXPECT_GT(count(inside.ids, 0, 1), 1000);
}

// A sphere in front of another; a patch of the front one pushed back behind the other bares it:
// the redrawing from the baseline's tiles equals a whole drawing, and with nothing moved it is
// the baseline.
TEST(ZBuffer, RedrawingWhatMovedEqualsDrawingItAll) {
  for (const bool ortho : {true, false}) {
    Camera c = looking_down_minus_z(ortho);
    c.width = c.height = 96;
    const Mesh s = test::concatenate(test::sphere_mesh(1.0, 4, Eigen::Vector3d(0, 0, 2)),
                                     test::sphere_mesh(0.6, 3, Eigen::Vector3d(0.3, 0.1, 0)));
    const std::vector<ScreenVertex> before = project_vertices(s.V, c);
    const ZBuffer base = draw_zbuffer(before, s.F, c);
    std::vector<int> all(static_cast<std::size_t>(s.F.rows()));
    std::iota(all.begin(), all.end(), 0);
    const TriangleTiles bins = bin_triangles(before, s.F, all, 0.5, c.width, c.height);
    Eigen::MatrixX3d V = s.V;
    std::vector<char> moved_vertex(static_cast<std::size_t>(V.rows()), 0);
    for (Eigen::Index v = 0; v < V.rows(); ++v)
      if ((V.row(v) - Eigen::RowVector3d(0.3, 0.2, 3)).norm() < 0.5)
        V(v, 2) -= 3, moved_vertex[static_cast<std::size_t>(v)] = 1;
    std::vector<char> moving(static_cast<std::size_t>(s.F.rows()), 0);
    for (Eigen::Index t = 0; t < s.F.rows(); ++t)
      for (int k = 0; k < 3; ++k) moving[static_cast<std::size_t>(t)] |= moved_vertex[static_cast<std::size_t>(s.F(t, k))];
    const std::vector<ScreenVertex> now = project_vertices(V, c);
    const ZBuffer whole = draw_zbuffer(now, s.F, c);
    ASSERT_NE(whole.ids, base.ids) << ortho;
    EXPECT_EQ(redraw_moving(now, s.F, c, base.ids, bins, moving), whole.ids) << ortho;
    const std::vector<char> still(moving.size(), 0);
    EXPECT_EQ(redraw_moving(before, s.F, c, base.ids, bins, still), base.ids) << ortho;
  }
}

TEST(ZBuffer, TrianglesAreBinnedByTheTilesTheirBoxesMeet) {
  const Camera c = looking_down_minus_z(true);  // 64 × 48 px: 4 × 3 tiles of 16
  const Mesh m = two_squares();
  const TriangleTiles bins = bin_triangles(project_vertices(m.V, c), m.F, {0, 1, 2, 3}, 0, c.width, c.height);
  ASSERT_EQ(bins.columns, 4);
  ASSERT_EQ(bins.rows, 3);
  ASSERT_EQ(bins.start.size(), 13u);
  // The back square spans x 16–48, y 8–40 px: tiles of columns 1–2 in every row; the front one
  // x 24–40, y 16–32: the middle row's.
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 4; ++col) {
      const int k = r * 4 + col;
      const std::vector<int> in(bins.triangles.begin() + bins.start[k], bins.triangles.begin() + bins.start[k + 1]);
      EXPECT_TRUE(std::is_sorted(in.begin(), in.end()));
      const bool back_meets = col == 1 || col == 2;
      EXPECT_EQ(std::count(in.begin(), in.end(), 0) + std::count(in.begin(), in.end(), 1) > 0, back_meets) << k;
      EXPECT_EQ(std::count(in.begin(), in.end(), 2) > 0, back_meets && r == 1) << k;
    }
}

}  // namespace
}  // namespace fx::render
