// Tests of fit/dense_pairs: the fit's view of the target and its dense correspondences.
#include "fit/dense_pairs.h"

#include "core/geometry/measures.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace fx::fit {
namespace {

// Points just off a sphere, with its normals, pair with the sphere at the offset's distance,
// in the candidates' order; a gate below the offset, or normals turned away, pair none.
TEST(DensePairs, PairWithinTheGateWhereNormalsAgree) {
  const Mesh target = test::sphere_mesh(1.0, 4);
  const TargetSurface surface(target.V, target.F);
  EXPECT_EQ(surface.normals.rows(), target.F.rows());
  EXPECT_TRUE(std::none_of(surface.border.begin(), surface.border.end(), [](char b) { return b != 0; }));  // closed
  const Mesh near = test::sphere_mesh(1.02, 2);
  const Eigen::MatrixX3d N = vertex_normals(near.V, near.F);
  const std::vector<int> candidates{5, 0, 17, 3};
  const Pairs p = dense_pairs(near.V, N, candidates, surface, 0.05);
  ASSERT_EQ(p.index, candidates);
  for (Eigen::Index i = 0; i < p.to.rows(); ++i) {
    EXPECT_EQ(p.from.row(i), near.V.row(candidates[static_cast<std::size_t>(i)]));
    EXPECT_NEAR(p.to.row(i).norm(), 1.0, 2e-3);  // on the target (a tessellated sphere)
    EXPECT_NEAR((p.from.row(i) - p.to.row(i)).norm(), 0.02, 3e-3);
  }
  EXPECT_TRUE(dense_pairs(near.V, N, candidates, surface, 0.01).index.empty());
  EXPECT_TRUE(dense_pairs(near.V, -N, candidates, surface, 0.05).index.empty());
}

// A given index is used as it is (no second one built).
TEST(DensePairs, TargetSurfaceUsesTheIndexItIsGiven) {
  const Mesh target = test::sphere_mesh(1.0, 2);
  const SurfaceIndex index(target.V, target.F);
  const TargetSurface surface(target.V, target.F, &index);
  EXPECT_EQ(&surface.index, &index);
  EXPECT_EQ(surface.own, nullptr);
}

// Farthest-point samples of the given ids: `count` distinct ones among them, the same each time.
TEST(DensePairs, SpreadOnTemplatePicksDistinctIdsAmongThoseGiven) {
  const Mesh tmpl = test::sphere_mesh(1.0, 3);
  std::vector<int> ids;
  for (int v = 0; v < tmpl.vertex_count(); v += 3) ids.push_back(v);
  const std::vector<int> a = spread_on_template(tmpl.V, ids, 40), b = spread_on_template(tmpl.V, ids, 40);
  ASSERT_EQ(a.size(), 40u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(std::set<int>(a.begin(), a.end()).size(), 40u);
  for (int v : a) EXPECT_TRUE(std::find(ids.begin(), ids.end(), v) != ids.end()) << v;
}

}  // namespace
}  // namespace fx::fit
