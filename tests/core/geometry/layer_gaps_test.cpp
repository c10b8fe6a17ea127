// Tests of src/core/geometry/layer_gaps.cpp: the gap between a shell and the layer beneath it.
#include "core/geometry/layer_gaps.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace fx {
namespace {

// An outer sphere of radius 1 around an inner one of radius 0.9, one mesh.
struct TwoLayers {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  std::vector<int> outer, inner;
};

TwoLayers two_layers() {
  const Mesh a = test::sphere_mesh(1.0, 3), b = test::sphere_mesh(0.9, 3);
  TwoLayers m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, b.F.array() + static_cast<int>(a.V.rows());
  m.outer.resize(a.F.rows());
  std::iota(m.outer.begin(), m.outer.end(), 0);
  m.inner.resize(b.F.rows());
  std::iota(m.inner.begin(), m.inner.end(), static_cast<int>(a.F.rows()));
  return m;
}

TEST(LayerGaps, AShellOverASphereStandsOffByTheRadiiApart) {
  const TwoLayers m = two_layers();
  const std::vector<double> gaps = layer_gaps(m.V, m.F, m.outer, m.inner, 1.0);
  ASSERT_EQ(gaps.size(), m.outer.size());
  for (double g : gaps) EXPECT_NEAR(g, 0.1, 0.02);  // faceting: centroids sit a little inside the radius
}

TEST(LayerGaps, BeyondTheRangeOrFacingAwayNothingIsMet) {
  TwoLayers m = two_layers();
  for (double g : layer_gaps(m.V, m.F, m.outer, m.inner, 0.05)) EXPECT_TRUE(std::isinf(g));
  // Wound inward, the outer shell's "inward" ray points away from the inner sphere.
  for (int t : m.outer) std::swap(m.F(t, 1), m.F(t, 2));
  for (double g : layer_gaps(m.V, m.F, m.outer, m.inner, 10.0)) EXPECT_TRUE(std::isinf(g));
}

TEST(LayerGaps, ABulgeStandsFartherOff) {
  TwoLayers m = two_layers();
  // Push the outer sphere's +z cap out to 1.5: its triangles stand off the inner sphere farther.
  for (Eigen::Index v = 0; v < m.V.rows() / 2; ++v)
    if (m.V(v, 2) > 0.8) m.V.row(v) *= 1.5;
  const std::vector<double> gaps = layer_gaps(m.V, m.F, m.outer, m.inner, 2.0);
  int cap = 0, rest = 0;
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    const Eigen::Vector3d c = (m.V.row(m.F(m.outer[i], 0)) + m.V.row(m.F(m.outer[i], 1)) + m.V.row(m.F(m.outer[i], 2))) / 3;
    if (c.z() > 1.2) {
      ++cap;
      EXPECT_GT(gaps[i], 0.3) << i;
    }
    if (c.z() < 0.5) {
      ++rest;
      EXPECT_LT(gaps[i], 0.15) << i;
    }
  }
  EXPECT_GT(cap, 0);
  EXPECT_GT(rest, cap);
}

}  // namespace
}  // namespace fx
