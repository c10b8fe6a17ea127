// Tests of core/geometry/fit_sphere.
#include "core/geometry/fit_sphere.h"

#include "test_support.h"

#include <gtest/gtest.h>

namespace fx {
namespace {

// Points on a known sphere give it back with no residual; noise shows in the RMS; points on a
// plane (or fewer than four) have no sphere.
TEST(FitSphere, RecoversAKnownSphereAndRefusesAPlane) {
  const Eigen::Vector3d c(1, -2, 3);
  const Mesh m = test::sphere_mesh(2.5, 2, c);
  std::vector<Eigen::Vector3d> on, noisy, flat;
  for (int v = 0; v < m.vertex_count(); ++v) {
    on.push_back(m.V.row(v).transpose());
    noisy.push_back(c + (m.V.row(v).transpose() - c) * (1 + 0.01 * ((v % 2) ? 1 : -1)));
    flat.push_back(Eigen::Vector3d(m.V(v, 0), m.V(v, 1), 0));
  }
  const Sphere s = fit_sphere(on);
  EXPECT_LT((s.center - c).norm(), 1e-9);
  EXPECT_NEAR(s.radius, 2.5, 1e-9);
  EXPECT_LT(s.rms, 1e-9);
  EXPECT_NEAR(fit_sphere(noisy).rms, 0.025, 0.005);
  EXPECT_EQ(fit_sphere(flat).radius, 0);
  EXPECT_EQ(fit_sphere({on[0], on[1], on[2]}).radius, 0);
}

}  // namespace
}  // namespace fx
