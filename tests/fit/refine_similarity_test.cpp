// Tests of fit/refine_similarity.cpp: the robust similarity refinement (Ceres).
#include "fit/refine_similarity.h"

#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

namespace fx::fit {
namespace {

Similarity known() { return test::make_similarity(10.0, 0.7, {1, 2, -0.5}, {3, -40, 250}); }

TEST(RefineSimilarity, RecoversAKnownTransformFromAPerturbedStart) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-5, 5);
  Eigen::MatrixX3d P(40, 3);
  for (int i = 0; i < 40; ++i) P.row(i) << u(rng), u(rng), u(rng);
  const Similarity truth = known();
  Similarity start = truth;
  start.scale *= 1.1;
  start.R = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix() * start.R;
  start.t += Eigen::Vector3d(2, 1, -3);
  const SimilarityFitResult r = refine_similarity(P, truth.apply(P), start);
  EXPECT_NEAR(r.similarity.scale, truth.scale, 1e-9);
  EXPECT_LT((r.similarity.R - truth.R).norm(), 1e-9);
  EXPECT_LT((r.similarity.t - truth.t).norm(), 1e-7);
  EXPECT_LT(r.residuals.maxCoeff(), 1e-7);
  EXPECT_LT(r.final_cost, r.initial_cost);
}

TEST(RefineSimilarity, HuberLossResistsOutliers) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-5, 5);
  Eigen::MatrixX3d P(50, 3);
  for (int i = 0; i < 50; ++i) P.row(i) << u(rng), u(rng), u(rng);
  const Similarity truth = known();
  Eigen::MatrixX3d Q = truth.apply(P);
  for (int i = 0; i < 8; ++i) Q.row(i) += Eigen::RowVector3d(30, -20, 25);  // 16 % gross outliers
  const Similarity start = umeyama_similarity(P, Q);
  const auto plain = refine_similarity(P, Q, start);
  const auto robust = refine_similarity(P, Q, start, Eigen::VectorXd(), {.huber_scale = 0.5});
  EXPECT_LT(std::abs(robust.similarity.scale - truth.scale), 0.2 * std::abs(plain.similarity.scale - truth.scale));
  EXPECT_LT((robust.similarity.t - truth.t).norm(), (plain.similarity.t - truth.t).norm());
}

}  // namespace
}  // namespace fx::fit
