// Tests of fit/warps: the landmark and dense RBF warps and the rest shape's placement.
#include "fit/warps.h"

#include "test_support.h"

#include <gtest/gtest.h>

namespace fx::fit {
namespace {

LandmarkPairs identical_pairs(const Mesh& m, const Similarity& placed) {
  LandmarkPairs lm;
  const int n = 12;
  lm.from.resize(n, 3), lm.to.resize(n, 3), lm.weight = Eigen::VectorXd::Ones(n);
  for (int k = 0; k < n; ++k) {
    lm.names.push_back("p" + std::to_string(k));
    lm.from.row(k) = m.V.row(k);
    lm.to.row(k) = placed.apply(Eigen::Vector3d(m.V.row(k).transpose())).transpose();
  }
  return lm;
}

// Landmarks already where the similarity put them: the landmark warp moves nothing (either
// kernel), and the dense warp onto the very surface X lies on moves it by rounding only.
TEST(Warps, NothingToPullMovesNothing) {
  const Mesh m = test::sphere_mesh(1.0, 3);
  const Similarity S = test::make_similarity(2.0, 0.3, {0, 1, 0}, {1, 2, 3});
  const Eigen::MatrixX3d X = S.apply(m.V);
  const LandmarkPairs lm = identical_pairs(m, S);
  FitParams p;
  EXPECT_LT((warp_by_landmarks(X, lm, S, 1.0, p) - X).cwiseAbs().maxCoeff(), 1e-9);
  p.warps.sparse_landmark_count = 100;  // 12 pairs: the local Gaussian kernel
  EXPECT_LT((warp_by_landmarks(X, lm, S, 1.0, p) - X).cwiseAbs().maxCoeff(), 1e-9);
  const TargetSurface target(X, m.F);
  std::vector<int> skin(static_cast<std::size_t>(m.vertex_count()));
  for (int v = 0; v < m.vertex_count(); ++v) skin[static_cast<std::size_t>(v)] = v;
  EXPECT_LT((warp_densely(X, m.V, m.F, skin, target, 2.0, p) - X).cwiseAbs().maxCoeff(), 1e-6);
}

// A known similarity between the rest shape and the warped one is recovered, and composed with
// the placement; too few vertices leave the rest as it is.
TEST(Warps, RestOnWarpRecoversAKnownSimilarity) {
  const Mesh m = test::sphere_mesh(1.0, 2);
  const Similarity placed = test::make_similarity(1.5, 0.2, {1, 0, 0}, {0, 1, 0});
  const Similarity more = test::make_similarity(1.03, 0.05, {0, 0, 1}, {0.1, -0.2, 0.05});
  const Eigen::MatrixX3d rest = placed.apply(m.V), warped = more.apply(rest);
  const std::vector<int> pulling{0, 3, 7, 11, 20, 31, 40};
  const RestShape r = rest_on_warp(rest, warped, pulling, placed);
  EXPECT_LT((r.V - warped).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((r.similarity.apply(m.V) - warped).cwiseAbs().maxCoeff(), 1e-9);
  const RestShape few = rest_on_warp(rest, warped, {0, 3, 7}, placed);
  EXPECT_EQ(few.V, rest);
  EXPECT_LT((few.similarity.apply(m.V) - rest).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace fx::fit
