// Tests of fit/closures: when the lips are closed and the lids seated, and when not.
#include "fit/closures.h"

#include "test_support.h"

#include <gtest/gtest.h>

namespace fx::fit {
namespace {

// Without the template's lip line or lid margins, or with the stages off, or with no part
// absent (the target has its inner lips), the shape is left as it is.
TEST(Closures, NotApplicableLeavesTheShape) {
  const Mesh m = test::sphere_mesh(1.0, 2);
  const std::vector<char> skin(static_cast<std::size_t>(m.vertex_count()), 1), absent(skin.size(), 0);
  LandmarkSet none;
  FitInput in{&m.V, &m.F, &skin, &none, &m.V, &m.F, &none};
  const TargetSurface target(m.V, m.F);
  const LipClosure lips = close_target_lips(m.V, in, m.V, absent, 0, target, 1.0, {});
  EXPECT_EQ(lips.V, m.V);
  EXPECT_FALSE(lips.closed);
  EXPECT_TRUE(lips.moved.empty());
  const std::vector<int> line{0, 1, 2, 3, 4, 5, 6, 7};
  in.inner_lip = &line;
  EXPECT_FALSE(close_target_lips(m.V, in, m.V, absent, 0, target, 1.0, {}).closed);  // nothing absent
  FitParams off;
  off.lips.enabled = false;
  EXPECT_EQ(close_target_lips(m.V, in, m.V, absent, 10, target, 1.0, off).V, m.V);
  const LidSeating lids = seat_target_lids(m.V, in, m.V, absent, target, 1.0, {});
  EXPECT_EQ(lids.V, m.V);
  EXPECT_TRUE(lids.eyes.empty());
  const std::vector<std::array<int, 6>> margins{{0, 1, 2, 3, 4, 5}};
  in.lid_margins = &margins;
  off.lids.enabled = false;
  EXPECT_EQ(seat_target_lids(m.V, in, m.V, absent, target, 1.0, off).V, m.V);
}

}  // namespace
}  // namespace fx::fit
