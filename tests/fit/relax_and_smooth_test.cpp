// Tests of fit/relax_and_smooth.
#include "fit/relax_and_smooth.h"

#include "core/deform/relax_folds.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx::fit {
namespace {

// Nothing folded: the relaxation leaves the shape; smoothing off: so does the smoothing. A
// folded triangle is counted and relaxed away.
TEST(RelaxAndSmooth, RelaxOnlyWhatIsFoldedSmoothOnlyWhenAsked) {
  const Mesh m = test::sphere_mesh(1.0, 3);
  const std::vector<char> skin(static_cast<std::size_t>(m.vertex_count()), 1), free(skin.size(), 0);
  const TargetSurface target(m.V, m.F);
  const SkinTriangles tri = skin_triangles(m.V, m.F, skin);
  const RelaxedSkin still = relax_skin(m.V, m.F, m.V, tri, skin, free, target, {});
  EXPECT_EQ(still.folded_before, 0);
  EXPECT_EQ(still.V, m.V);
  FitParams off;
  off.smooth = false;
  const std::vector<int> none(skin.size(), -1);
  EXPECT_EQ(smooth_skin(m.V, m.F, m.V, tri, skin, free, none, target, off), m.V);
  Eigen::MatrixX3d folded = m.V;
  // A corner across its triangle's opposite edge: that triangle turned over.
  folded.row(m.F(0, 0)) = m.V.row(m.F(0, 1)) + m.V.row(m.F(0, 2)) - m.V.row(m.F(0, 0));
  const RelaxedSkin relaxed = relax_skin(folded, m.F, m.V, tri, skin, free, target, {});
  EXPECT_GT(relaxed.folded_before, 0);
  EXPECT_TRUE(folded_triangles(relaxed.V, m.F, tri.reference_normals, tri.checked).empty());
}

}  // namespace
}  // namespace fx::fit
