// Tests of src/core/deform/slide_on_surface.cpp: sliding on a surface towards a rest spacing.
#include "core/deform/slide_on_surface.h"
#include "core/deform/rbf_warp.h"
#include "core/deform/similarity.h"
#include "core/geometry/closest_point.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

namespace fx {
namespace {

// A unit grid (n = 10) on the plane z = 0: its interior shuffled within the plane (as closest-point
// projection bunches vertices), the border fixed. Sliding restores the rest spacing and keeps every
// vertex on the plane; a mesh already at its rest spacing does not move.
TEST(SlideOnSurface, RestoresTheRestSpacingOnAPlane) {
  const Mesh g = test::grid_mesh(10);
  const Eigen::MatrixX3d rest = g.V;
  const SurfaceIndex plane(rest, g.F);
  std::vector<char> interior(g.vertex_count(), 0);
  Eigen::MatrixX3d V = rest;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  for (int v = 0; v < g.vertex_count(); ++v) {
    const double x = rest(v, 0), y = rest(v, 1);
    if (x > 1e-9 && y > 1e-9 && x < 1 - 1e-9 && y < 1 - 1e-9) interior[v] = 1, V(v, 0) += u(rng), V(v, 1) += u(rng);
  }
  const SlideResult r = slide_on_surface(V, g.F, rest, interior, plane, {.rounds = 20, .damping = 0.0});
  EXPECT_GT(r.energy_before, 0);
  EXPECT_LT(r.energy_after, 1e-6 * r.energy_before);
  EXPECT_LT((r.V - rest).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT(r.V.col(2).cwiseAbs().maxCoeff(), 1e-12);
  const SlideResult still = slide_on_surface(rest, g.F, rest, interior, plane);
  EXPECT_LT((still.V - rest).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(still.energy_after, 1e-20);
}

// On a curved target the slide keeps vertices on the surface and lowers the displacement's
// energy: a sphere's vertices rotated about the z axis by an angle growing with z (a twist)
// slide back towards an even, untwisted placement (the poles' caps fixed).
TEST(SlideOnSurface, LowersTheEnergyAndStaysOnASphere) {
  const Mesh s = test::sphere_mesh(2.0, 3);
  const SurfaceIndex sphere(s.V, s.F);
  Eigen::MatrixX3d V = s.V;
  std::vector<char> movable(s.vertex_count(), 0);
  for (int v = 0; v < s.vertex_count(); ++v) {
    const double z = s.V(v, 2);
    if (std::abs(z) > 1.5) continue;
    movable[v] = 1;
    V.row(v) = (Eigen::AngleAxisd(0.15 * z, Eigen::Vector3d::UnitZ()) * s.V.row(v).transpose()).transpose();
    V.row(v) = sphere.closest(V.row(v).transpose()).point.transpose();
  }
  const SlideResult r = slide_on_surface(V, s.F, s.V, movable, sphere);
  EXPECT_LT(r.energy_after, 0.2 * r.energy_before);
  for (int v = 0; v < s.vertex_count(); ++v) EXPECT_LT(sphere.closest(r.V.row(v).transpose()).distance, 1e-12);
  EXPECT_LT((r.V - s.V).rowwise().norm().mean(), 0.5 * (V - s.V).rowwise().norm().mean());
}

}  // namespace
}  // namespace fx
