// Tests of src/core/geometry/close_pairs.cpp: every pair of points within a distance.
#include "core/geometry/close_pairs.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <utility>
#include <vector>

namespace fx {
namespace {

std::vector<std::pair<int, int>> brute_force(const Eigen::MatrixX3d& P, double radius, const std::vector<char>& among) {
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < P.rows(); ++i)
    for (int j = i + 1; j < P.rows(); ++j)
      if ((among.empty() || (among[i] && among[j])) && P.row(i).allFinite() && P.row(j).allFinite() &&
          (P.row(i) - P.row(j)).norm() <= radius)
        out.emplace_back(i, j);
  return out;
}

// Clustered random points far from the origin: pairs straddle cell faces in every axis.
Eigen::MatrixX3d clustered_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> centre(-5, 5), jitter(-0.3, 0.3);
  Eigen::MatrixX3d P(n, 3);
  for (int i = 0; i < n; i += 4) {
    const Eigen::RowVector3d c(1e3 + centre(rng), -2e3 + centre(rng), centre(rng));
    for (int k = i; k < std::min(n, i + 4); ++k) P.row(k) = c + Eigen::RowVector3d(jitter(rng), jitter(rng), jitter(rng));
  }
  return P;
}

TEST(ClosePairs, FindsExactlyThePairsABruteForceSearchFinds) {
  const Eigen::MatrixX3d P = clustered_points(800, 7);
  for (const double radius : {0.05, 0.2, 0.5, 2.0}) {
    const auto found = close_pairs(P, radius);
    EXPECT_EQ(found, brute_force(P, radius, {})) << "radius " << radius;
    EXPECT_FALSE(found.empty()) << "radius " << radius;
  }
}

TEST(ClosePairs, OnlyAmongTheMarkedRows) {
  const Eigen::MatrixX3d P = clustered_points(400, 11);
  std::vector<char> among(P.rows(), 0);
  for (std::size_t i = 0; i < among.size(); i += 3) among[i] = 1;
  const auto found = close_pairs(P, 0.4, among);
  EXPECT_EQ(found, brute_force(P, 0.4, among));
  for (const auto& [i, j] : found) EXPECT_TRUE(among[i] && among[j]);
}

TEST(ClosePairs, TheRadiusIsInclusiveAndZeroPairsCoincidentPoints) {
  Eigen::MatrixX3d P(4, 3);
  P << 0, 0, 0, 1, 0, 0, 0, 0, 0, 3, 0, 0;
  EXPECT_EQ(close_pairs(P, 1.0), (std::vector<std::pair<int, int>>{{0, 1}, {0, 2}, {1, 2}}));
  EXPECT_EQ(close_pairs(P, 0.0), (std::vector<std::pair<int, int>>{{0, 2}}));
  EXPECT_TRUE(close_pairs(P, 0.999).size() == 1);
}

TEST(ClosePairs, NonFiniteRowsNeverPair) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixX3d P(4, 3);
  P << 0, 0, 0, nan, 0, 0, inf, inf, inf, 0, 0, 0.5;
  EXPECT_EQ(close_pairs(P, 10.0), (std::vector<std::pair<int, int>>{{0, 3}}));
  EXPECT_TRUE(close_pairs(Eigen::MatrixX3d(0, 3), 1.0).empty());
}

}  // namespace
}  // namespace fx
