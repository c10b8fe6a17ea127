// Tests of fit/tuck_cycles: skin lying on the target inside-out.
#include "fit/tuck_cycles.h"

#include "core/mesh.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx::fit {
namespace {

// The template lying on its own surface faces the way the target does: nothing inside-out,
// nothing tucked. Wound the other way (every triangle facing into the target) every skin
// triangle lies inside-out.
TEST(TuckCycles, CountsAndTucksOnlyWhatLiesInsideOut) {
  const Mesh m = test::sphere_mesh(1.0, 3);
  const std::vector<char> skin(static_cast<std::size_t>(m.vertex_count()), 1);
  const std::vector<char> snapped = skin;
  const TargetSurface target(m.V, m.F);
  const SkinTriangles tri = skin_triangles(m.V, m.F, skin);
  const TuckedSkin same = tuck_cycles(m.V, m.F, m.V, tri, skin, snapped, target, 1.0, {});
  EXPECT_EQ(same.inside_out_before, 0);
  EXPECT_EQ(same.tucked, 0);
  EXPECT_EQ(same.V, m.V);
  Eigen::MatrixX3i turned = m.F;
  turned.col(1).swap(turned.col(2));
  const SkinTriangles turned_tri = skin_triangles(m.V, turned, skin);
  EXPECT_EQ(inside_out_count(m.V, turned, turned_tri, target, 1.0, {}), static_cast<int>(m.F.rows()));
}

}  // namespace
}  // namespace fx::fit
