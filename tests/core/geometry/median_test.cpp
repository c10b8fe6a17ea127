// Tests of core/geometry/median.
#include "core/geometry/median.h"

#include <gtest/gtest.h>

namespace fx {
namespace {

// The value of rank n/2: the middle one, the upper middle one for an even count; any order in.
TEST(Median, TheValueOfRankHalfTheCount) {
  EXPECT_EQ(median({3.0}), 3.0);
  EXPECT_EQ(median({5.0, 1.0, 4.0}), 4.0);
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 3.0);  // upper middle
  EXPECT_EQ(median({2.0, 2.0, 9.0, -1.0, 2.0}), 2.0);
}

TEST(Median, NthSmallestIsTheValueOfThatRank) {
  const std::vector<double> v{9, 3, 7, 1, 5};
  for (std::size_t k = 0; k < v.size(); ++k) EXPECT_EQ(nth_smallest(v, k), static_cast<double>(2 * k + 1)) << k;
}

}  // namespace
}  // namespace fx
