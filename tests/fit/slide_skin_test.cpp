// Tests of fit/slide_skin: the slide stage and the absent parts' rebuild.
#include "fit/slide_skin.h"

#include "test_support.h"

#include <gtest/gtest.h>

namespace fx::fit {
namespace {

// Off, the slide leaves the shape and gives no triangle; on a shape already at the rest
// shape's spacing on the target it moves it by rounding only, each snapped vertex on a triangle.
TEST(SlideSkin, OffOrAlreadyEvenMovesNothing) {
  const Mesh m = test::sphere_mesh(1.0, 3);
  const TargetSurface target(m.V, m.F);
  const std::vector<char> snapped(static_cast<std::size_t>(m.vertex_count()), 1);
  FitParams p;
  p.slide = false;
  const SlideResult off = slide_skin(m.V, m.F, m.V, snapped, target, p);
  EXPECT_EQ(off.V, m.V);
  EXPECT_EQ(off.rounds, 0);
  EXPECT_TRUE(std::all_of(off.triangle.begin(), off.triangle.end(), [](int t) { return t == -1; }));
  const SlideResult on = slide_skin(m.V, m.F, m.V, snapped, target, {});
  EXPECT_LT((on.V - m.V).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_TRUE(std::all_of(on.triangle.begin(), on.triangle.end(), [](int t) { return t >= 0; }));
}

// Nothing absent: the shape as it is. A cap absent: rebuilt in the rest shape's form (here the
// rest shape moved by a translation, which the Laplacian reproduces exactly), the rest fixed.
TEST(SlideSkin, RebuildAbsentTakesTheRestShapesForm) {
  const Mesh m = test::sphere_mesh(1.0, 3);
  std::vector<char> absent(static_cast<std::size_t>(m.vertex_count()), 0);
  EXPECT_EQ(rebuild_absent(m.V, m.F, m.V, absent), m.V);
  Eigen::MatrixX3d X = m.V;
  for (int v = 0; v < m.vertex_count(); ++v)
    if (m.V(v, 2) > 0.7) absent[static_cast<std::size_t>(v)] = 1, X(v, 2) += 0.3;  // pushed out of shape
  const Eigen::MatrixX3d Y = rebuild_absent(X, m.F, m.V, absent);
  for (int v = 0; v < m.vertex_count(); ++v) {
    if (absent[static_cast<std::size_t>(v)])
      EXPECT_LT((Y.row(v) - m.V.row(v)).norm(), 1e-6) << v;
    else
      EXPECT_EQ(Y.row(v), X.row(v)) << v;
  }
}

}  // namespace
}  // namespace fx::fit
