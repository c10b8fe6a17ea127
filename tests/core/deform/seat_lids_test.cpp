// Tests of src/core/deform/seat_lids.cpp: a template's lid margins seated in the crease where a
// scan's lids meet its eyeball, and the template's eyeball put on the scanned one.
#include "core/deform/seat_lids.h"
#include "core/geometry/measures.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fx {
namespace {

constexpr double kPi = std::numbers::pi;

// A polar grid in the plane z = 0 facing +z: rings of `columns` vertices at radii r0, r0 + dr, …
// (rings + 1 of them), the first column at angle `turn` (radians); with r0 = 0 the first ring is
// one centre vertex. `height(r)` lifts it.
template <class Height>
Mesh polar_grid(double r0, double dr, int rings, int columns, Height height, double turn = 0) {
  Mesh m;
  const bool centre = r0 == 0;
  const int first = centre ? 1 : 0;
  const int n = (rings + 1 - first) * columns + first;
  m.V.resize(n, 3);
  if (centre) m.V.row(0) << 0, 0, height(0.0);
  const auto at = [&](int ring, int c) { return first + (ring - first) * columns + (c % columns); };
  for (int ring = first; ring <= rings; ++ring)
    for (int c = 0; c < columns; ++c) {
      const double r = r0 + ring * dr, a = turn + 2 * kPi * c / columns;
      m.V.row(at(ring, c)) << r * std::cos(a), r * std::sin(a), height(r);
    }
  std::vector<Eigen::Vector3i> tris;
  if (centre)
    for (int c = 0; c < columns; ++c) tris.emplace_back(0, at(1, c), at(1, c + 1));
  for (int ring = first; ring < rings; ++ring)
    for (int c = 0; c < columns; ++c) {
      const int a = at(ring, c), b = at(ring, c + 1), d = at(ring + 1, c), e = at(ring + 1, c + 1);
      tris.emplace_back(a, d, e);
      tris.emplace_back(a, e, b);
    }
  m.F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t t = 0; t < tris.size(); ++t) m.F.row(static_cast<Eigen::Index>(t)) = tris[t].transpose();
  return m;
}

// The template's lids: a flat annulus (skin) around an opening of radius 1, its margin the inner
// ring of 36 vertices, six of them the eye's "landmarks" 60° apart.
struct Lids {
  static constexpr int kColumns = 36;
  Mesh mesh = polar_grid(1.0, 0.1, 8, kColumns, [](double) { return 0.0; });
  std::vector<char> skin = std::vector<char>(mesh.V.rows(), 1);
  static std::array<int, 6> eye() { return {0, 6, 12, 18, 24, 30}; }  // ring 0
};

// The target: a plane z = 0 with an eyeball — a sphere of radius 1.2 — bulging through it inside
// radius `crease` (where lid meets eyeball), or, with `socket`, a hole there over a floor deep
// behind (an open socket, as on a target whose eyeballs were cleaned away). Its grid is turned
// a little against the template's, so that no walk from the centre runs along its edges.
Mesh target_eye(double crease, bool socket = false) {
  const double radius = 1.2, depth = std::sqrt(radius * radius - crease * crease);
  if (socket) {
    Mesh lids = polar_grid(crease, 0.05, 40, 72, [](double) { return 0.0; });
    const Mesh floor = polar_grid(0.0, 0.05, 20, 72, [](double) { return -2.0; });
    return test::concatenate(lids, floor);
  }
  return polar_grid(0.0, 0.02, 150, 72,
                    [&](double r) { return r < crease ? std::sqrt(radius * radius - r * r) - depth : 0.0; });
}

LidSeatParams params() {
  return {.rings = 2, .max_recess = 0.5, .min_radius = 0.3, .max_rms = 0.05, .rise = 0.02, .step = 0.01, .ray_start = 2.0};
}

TEST(FitSphere, RecoversASphereFromPointsOnPartOfIt) {
  const Eigen::Vector3d c(1, -2, 0.5);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 40; ++i) {
    const double a = 0.1 * i, b = 0.05 * i;  // a patch, not the whole sphere
    pts.push_back(c + 3 * Eigen::Vector3d(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b)));
  }
  const Sphere s = fit_sphere(pts);
  EXPECT_NEAR((s.center - c).norm(), 0, 1e-9);
  EXPECT_NEAR(s.radius, 3, 1e-9);
  EXPECT_NEAR(s.rms, 0, 1e-9);
}

TEST(FitSphere, PointsOnAPlaneGiveNoSphere) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 20; ++i) pts.emplace_back(i % 5, i / 5, 0);
  EXPECT_EQ(fit_sphere(pts).radius, 0);
  EXPECT_EQ(fit_sphere({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()}).radius, 0);
}

TEST(SeatLids, TheMarginGoesToTheCreaseWhereTheLidsRiseFromTheEyeball) {
  const Lids lids;
  const Mesh target = target_eye(0.8);
  const SurfaceIndex index(target.V, target.F);
  const std::vector<char> absent(lids.mesh.V.rows(), 0);
  const LidSeating r = seat_lids(lids.mesh.V, lids.mesh.F, lids.mesh.V, lids.skin, absent, {Lids::eye()}, index, params());
  ASSERT_EQ(r.eyes.size(), 1u);
  ASSERT_TRUE(r.eyes[0].seated);
  EXPECT_NEAR(r.eyes[0].radius, 1.2, 0.01);
  EXPECT_EQ(r.eyes[0].margin_vertices, Lids::kColumns);
  for (int v = 0; v < Lids::kColumns; ++v) {  // the margin: on the crease circle, on the target
    const Eigen::Vector3d p = r.V.row(v);
    EXPECT_NEAR(p.head<2>().norm(), 0.8, 0.03) << v;
    EXPECT_LT(index.closest(p).distance, 0.01) << v;
  }
  // The lids beyond the rebuilt rings stay; those rings follow the margin inwards.
  for (Eigen::Index v = 3 * Lids::kColumns; v < lids.mesh.V.rows(); ++v)
    EXPECT_EQ((r.V.row(v) - lids.mesh.V.row(v)).norm(), 0) << v;
  EXPECT_LT(r.V.row(Lids::kColumns).head<2>().norm(), 1.1);
  EXPECT_EQ(r.moved.size(), 3u * Lids::kColumns);  // the margin and two rings
}

TEST(SeatLids, TwoEyesLeaveTheirInnerCornersToTheRebuiltLids) {
  // Two eyes side by side (centres x = ∓3): within the corner sector of each eye's inner corner
  // (the one nearer the other eye) the margin keeps no goal; elsewhere it lies on the crease.
  const Lids lids;
  const auto shifted = [](Mesh m, double x) {
    m.V.col(0).array() += x;
    return m;
  };
  const Mesh two = test::concatenate(shifted(lids.mesh, -3), shifted(lids.mesh, 3));
  const Mesh eye = target_eye(0.8);  // two discs of radius 3: they overlap, flat, near x = 0
  const Mesh target = test::concatenate(shifted(eye, -3), shifted(eye, 3));
  const SurfaceIndex index(target.V, target.F);
  const std::vector<char> skin(two.V.rows(), 1), absent(two.V.rows(), 0);
  const int offset = static_cast<int>(lids.mesh.V.rows());
  std::array<int, 6> right = Lids::eye(), left = Lids::eye();
  for (int& v : left) v += offset;
  LidSeatParams p = params();
  p.corner_sector_deg = 45;
  const LidSeating r = seat_lids(two.V, two.F, two.V, skin, absent, {right, left}, index, p);
  ASSERT_TRUE(r.eyes[0].seated && r.eyes[1].seated)
      << r.eyes[0].radius << " " << r.eyes[0].rms << " " << r.eyes[1].radius << " " << r.eyes[0].margin_vertices;
  for (int e = 0; e < 2; ++e)
    for (int c = 0; c < Lids::kColumns; ++c) {
      const int v = c + e * offset;
      const Eigen::Vector2d d = r.V.row(v).head<2>().transpose() - Eigen::Vector2d(e == 0 ? -3 : 3, 0);
      // Column c sits at 10c degrees; the inner corner is at 0° for the right eye, 180° for the left.
      const double from_inner = std::abs(std::remainder(10.0 * c - (e == 0 ? 0 : 180), 360));
      if (from_inner < 44) {
        EXPECT_GT(d.norm(), 0.82) << "eye " << e << " column " << c;
      } else if (from_inner > 46) {
        EXPECT_NEAR(d.norm(), 0.8, 0.03) << "eye " << e << " column " << c;
      }
    }
}

TEST(SeatLids, AnOpenSocketLeavesTheLidsAsTheyAre) {
  const Lids lids;
  const Mesh target = target_eye(0.8, /*socket=*/true);
  const SurfaceIndex index(target.V, target.F);
  const std::vector<char> absent(lids.mesh.V.rows(), 0);
  const LidSeating r = seat_lids(lids.mesh.V, lids.mesh.F, lids.mesh.V, lids.skin, absent, {Lids::eye()}, index, params());
  EXPECT_FALSE(r.eyes[0].seated);
  EXPECT_EQ((r.V - lids.mesh.V).norm(), 0);
  EXPECT_TRUE(r.moved.empty());
}

TEST(SeatLids, TheTemplatesEyeballMovesOntoTheScannedOne) {
  // The template: the lids and, behind the opening, an eyeball (no skin) whose front lies 0.1
  // behind the target's; a piece off the axis (a tooth) must not move.
  const Lids lids;
  const double depth = std::sqrt(1.2 * 1.2 - 0.8 * 0.8);
  const Mesh eyeball = test::sphere_mesh(1.2, 3, Eigen::Vector3d(0, 0, -depth - 0.1));
  const Mesh tooth = test::sphere_mesh(0.2, 1, Eigen::Vector3d(3, 0, -1));
  const Mesh tmpl = test::concatenate(test::concatenate(lids.mesh, eyeball), tooth);
  std::vector<char> skin(tmpl.V.rows(), 0);
  std::fill(skin.begin(), skin.begin() + lids.mesh.V.rows(), 1);
  const Mesh target = target_eye(0.8);
  const SurfaceIndex index(target.V, target.F);
  const std::vector<char> absent(tmpl.V.rows(), 0);
  const LidSeating r = seat_lids(tmpl.V, tmpl.F, tmpl.V, skin, absent, {Lids::eye()}, index, params());
  ASSERT_TRUE(r.eyes[0].seated);
  EXPECT_NEAR(r.eyes[0].eyeball_shift, 0.1, 0.01);
  const Eigen::Index first = lids.mesh.V.rows(), tooth_first = first + eyeball.V.rows();
  for (Eigen::Index v = first; v < tooth_first; ++v)
    EXPECT_NEAR((r.V.row(v) - tmpl.V.row(v) - Eigen::RowVector3d(0, 0, r.eyes[0].eyeball_shift)).norm(), 0, 1e-12);
  for (Eigen::Index v = tooth_first; v < tmpl.V.rows(); ++v) EXPECT_EQ((r.V.row(v) - tmpl.V.row(v)).norm(), 0);
}

TEST(SeatLids, ASurfaceFartherThanTheRecessBoundIsASocket) {
  // The same eyeball, but sunk 0.8 behind the lids' plane: deeper than max_recess allows.
  const Lids lids;
  Mesh target = target_eye(0.8);
  for (Eigen::Index v = 0; v < target.V.rows(); ++v)
    if (target.V.row(v).head<2>().norm() < 0.8) target.V(v, 2) -= 0.8;
  const SurfaceIndex index(target.V, target.F);
  const std::vector<char> absent(lids.mesh.V.rows(), 0);
  LidSeatParams p = params();
  p.max_recess = 0.3;
  EXPECT_FALSE(seat_lids(lids.mesh.V, lids.mesh.F, lids.mesh.V, lids.skin, absent, {Lids::eye()}, index, p).eyes[0].seated);
}

}  // namespace
}  // namespace fx
