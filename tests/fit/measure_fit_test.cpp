// Tests of fit/measure_fit.
#include "fit/measure_fit.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fx::fit {
namespace {

// Skin a known distance off the target is measured at it, absent skin left out of the mean;
// landmarks carried exactly onto their targets have no residual; non-skin vertices are NaN.
TEST(MeasureFit, DistancesResidualsAndCounts) {
  const Mesh target = test::sphere_mesh(1.0, 4), tmpl = test::sphere_mesh(1.0, 3);
  const Eigen::MatrixX3d X = 1.01 * tmpl.V;  // 0.01 outside a tessellated unit sphere
  std::vector<char> skin(static_cast<std::size_t>(tmpl.vertex_count()), 1), absent(skin.size(), 0);
  skin[5] = 0;
  absent[7] = 1;
  std::vector<int> skin_ids;
  for (int v = 0; v < tmpl.vertex_count(); ++v)
    if (skin[static_cast<std::size_t>(v)]) skin_ids.push_back(v);
  LandmarkSet tl, gl;
  tl.points.push_back({"a", tmpl.V.row(0).transpose(), -1, Eigen::Vector3d::Zero(), -1});
  gl.points.push_back({"a", X.row(0).transpose(), -1, Eigen::Vector3d::Zero(), -1});
  FitInput in{&tmpl.V, &tmpl.F, &skin, &tl, &target.V, &target.F, &gl};
  LandmarkPairs lm;
  lm.names = {"a"};
  lm.from = tmpl.V.topRows(1), lm.to = X.topRows(1);
  const TargetSurface surface(target.V, target.F);
  const SkinTriangles tri = skin_triangles(tmpl.V, tmpl.F, skin);
  const std::vector<int> no_hint(skin.size(), -1);
  const Similarity scaled{1.01, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()};
  const FitMeasures m = measure_fit(X, in, lm, skin_ids, absent, no_hint, tri, surface, scaled, 1.0, {});
  EXPECT_TRUE(std::isnan(m.distance(5)));
  EXPECT_NEAR(m.distance(7), 0.01, 2e-3);
  EXPECT_NEAR(m.mean_distance, 0.01, 2e-3);
  EXPECT_GE(m.max_distance, m.mean_distance);
  ASSERT_EQ(m.landmark_residuals.size(), 1u);
  EXPECT_LT(m.landmark_residuals[0].second, 1e-12);  // no surface point: moved by `scaled`
  EXPECT_EQ(m.folded, 0);
  EXPECT_EQ(m.inside_out, 0);  // 0.01 off: not within 0.0055 of the target
}

}  // namespace
}  // namespace fx::fit
