// Tests of fit/skin_triangles.
#include "fit/skin_triangles.h"

#include "core/geometry/measures.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx::fit {
namespace {

// A triangle is checked when every corner is skin; the normals are the rest shape's.
TEST(SkinTriangles, CheckedWhenEveryCornerIsSkin) {
  const Mesh m = test::sphere_mesh(1.0, 1);
  std::vector<char> skin(static_cast<std::size_t>(m.vertex_count()), 1);
  skin[0] = 0;
  const SkinTriangles s = skin_triangles(m.V, m.F, skin);
  EXPECT_EQ(s.reference_normals, face_normals(m.V, m.F));
  for (Eigen::Index t = 0; t < m.F.rows(); ++t) {
    const bool touches = m.F(t, 0) == 0 || m.F(t, 1) == 0 || m.F(t, 2) == 0;
    EXPECT_EQ(s.checked[static_cast<std::size_t>(t)] != 0, !touches) << t;
  }
}

}  // namespace
}  // namespace fx::fit
