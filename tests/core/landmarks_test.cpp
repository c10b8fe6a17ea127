// Landmark names, the named points' mean confidence, and landmarks carried between embeddings.
#include "core/landmarks.h"

#include <gtest/gtest.h>

namespace fx {
namespace {

TEST(LandmarkNames, NamedAreTheSemanticAndUserNamesNotTheNumberedOnes) {
  EXPECT_TRUE(is_named_landmark("nose_tip"));
  EXPECT_TRUE(is_named_landmark("forehead"));  // a user's own name
  EXPECT_FALSE(is_named_landmark("ibug68_17"));
  for (int k = 0; k < 68; ++k) EXPECT_EQ(is_named_landmark(ibug_name(k)), ibug_name(k).rfind("ibug68_", 0) != 0) << k;
}

TEST(LandmarkConfidence, MeanIsOverTheNamedPointsOnly) {
  // 68 detected points: the 9 named ones sure (1.0), the others not (0.0). Every named point also
  // has an iBUG index, so a test of "has no iBUG index" would average all 68 (9/68 = 0.13).
  LandmarkSet set;
  for (int k = 0; k < 68; ++k) {
    Landmark l;
    l.name = ibug_name(k);
    l.confidence = is_named_landmark(l.name) ? 1.0 : 0.0;
    set.points.push_back(l);
  }
  EXPECT_DOUBLE_EQ(mean_named_confidence(set), 1.0);
  // Unknown confidences do not count; without a named one, all known ones do; none: -1.
  set.points[30].confidence = -1;  // nose_tip
  EXPECT_DOUBLE_EQ(mean_named_confidence(set), 1.0);
  LandmarkSet numbered;
  numbered.points = {{"ibug68_00", {}, -1, {}, 0.5}, {"ibug68_01", {}, -1, {}, 0.25}};
  EXPECT_DOUBLE_EQ(mean_named_confidence(numbered), 0.375);
  EXPECT_EQ(mean_named_confidence(LandmarkSet{}), -1);
}

}  // namespace
}  // namespace fx
