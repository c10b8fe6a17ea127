// Tests of fit/fit_similarity: the template placed by landmarks and ICP rounds.
#include "fit/fit_similarity.h"

#include "test_support.h"

#include <gtest/gtest.h>

namespace fx::fit {
namespace {

// A known similarity, landmarks exact and the target the template's own surface moved by it:
// the similarity is recovered, with the template's interocular scaled.
TEST(FitSimilarity, RecoversAKnownSimilarity) {
  const Mesh tmpl = test::sphere_mesh(1.0, 3), target_mesh = test::sphere_mesh(1.0, 4);
  const Similarity S = test::make_similarity(10.0, 0.7, {1, 2, -0.5}, {3, -40, 250});
  const Eigen::MatrixX3d target = S.apply(target_mesh.V);
  LandmarkSet tl, gl;
  for (int k = 0; k < 12; ++k) {
    const Eigen::Vector3d p = tmpl.V.row(k).transpose();
    tl.points.push_back({"p" + std::to_string(k), p, -1, Eigen::Vector3d::Zero(), -1});
    gl.points.push_back({"p" + std::to_string(k), S.apply(p), -1, Eigen::Vector3d::Zero(), -1});
  }
  const std::vector<char> skin(static_cast<std::size_t>(tmpl.vertex_count()), 1);
  FitInput in{&tmpl.V, &tmpl.F, &skin, &tl, &target, &target_mesh.F, &gl};
  const LandmarkPairs lm = pair_landmarks(in, {});
  const TargetSurface surface(target, target_mesh.F);
  const std::vector<int> ids = test::all_vertex_ids(tmpl);
  const IcpSimilarity r = fit_similarity(in, lm, {}, surface, ids, ids, 1.0, {});
  EXPECT_NEAR(r.similarity.scale, 10.0, 0.05);
  EXPECT_LT((r.similarity.R - S.R).norm(), 2e-3);
  EXPECT_LT((r.similarity.t - S.t).norm(), 0.1);
  EXPECT_NEAR(r.interocular, r.similarity.scale, 1e-12);
  EXPECT_GE(r.icp_rounds, 1);
  EXPECT_EQ(r.outline_points, 0);
  EXPECT_TRUE(r.landmark_fit.converged);
}

}  // namespace
}  // namespace fx::fit
