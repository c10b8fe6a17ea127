// Tests of src/core/deform/similarity.cpp: the Umeyama similarity.
#include "core/deform/similarity.h"
#include "core/errors.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

namespace fx {
namespace {

Similarity known_similarity() { return test::make_similarity(0.0137, 1.1, {0.3, -1, 0.4}, {40, -25, 300}); }

TEST(Similarity, UmeyamaRecoversAKnownTransform) {
  const Eigen::MatrixX3d P = test::random_points(30, 1, 10);
  const Similarity truth = known_similarity();
  const Similarity s = umeyama_similarity(P, truth.apply(P));
  EXPECT_NEAR(s.scale, truth.scale, 1e-12);
  EXPECT_LT((s.R - truth.R).norm(), 1e-9);
  EXPECT_LT((s.t - truth.t).norm(), 1e-9);
  const Similarity id = umeyama_similarity(P, P);
  EXPECT_NEAR(id.scale, 1.0, 1e-12);
  EXPECT_LT((id.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(Similarity, InverseUndoes) {
  const Similarity s = known_similarity();
  const Eigen::MatrixX3d P = test::random_points(5, 2);
  EXPECT_LT((s.inverse().apply(s.apply(P)) - P).norm(), 1e-9);
}

TEST(Similarity, ComposeAppliesTheInnerThenTheOuter) {
  const Similarity outer = known_similarity(), inner = test::make_similarity(3.0, 0.4, {1, 1, 0}, {-2, 5, 7});
  const Eigen::MatrixX3d P = test::random_points(5, 3);
  EXPECT_LT((compose(outer, inner).apply(P) - outer.apply(inner.apply(P))).norm(), 1e-9);
  EXPECT_LT((compose(inner, outer).apply(P) - inner.apply(outer.apply(P))).norm(), 1e-9);
  EXPECT_LT((compose(outer, outer.inverse()).apply(P) - P).norm(), 1e-9);
}

TEST(Similarity, RejectsTooFewOrCollinearPoints) {
  Eigen::MatrixX3d two(2, 3), line(4, 3);
  two << 0, 0, 0, 1, 0, 0;
  line << 0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0;
  EXPECT_THROW(umeyama_similarity(two, two), InvalidInputError);
  EXPECT_THROW(umeyama_similarity(line, line), InvalidInputError);
}

}  // namespace
}  // namespace fx
