// Landmark names, the named points' mean confidence, and landmarks carried between embeddings.
#include "core/landmarks.h"
#include "test_support.h"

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

TEST(LandmarkNames, SemanticAndIbug) {
  EXPECT_EQ(ibug_name(30), "nose_tip");
  EXPECT_EQ(ibug_name(7), "ibug68_07");
  EXPECT_EQ(ibug_index("left_mouth_corner"), 54);
  EXPECT_EQ(ibug_index("ibug68_61"), 61);
  EXPECT_FALSE(ibug_index("ibug68_68").has_value());
  EXPECT_FALSE(ibug_index("elbow").has_value());
}

TEST(CarryLandmarks, SurfacePointsFollowTheMeshAndOthersAreLeftOut) {
  const Mesh cube = test::cube_mesh();
  LandmarkSet s;
  s.points.push_back({"nose_tip", Eigen::Vector3d::Zero(), 3, Eigen::Vector3d(0.2, 0.3, 0.5), 0.7});
  s.points.push_back({"chin", Eigen::Vector3d(9, 9, 9), -1, Eigen::Vector3d::Zero(), -1});       // no triangle
  s.points.push_back({"subnasale", Eigen::Vector3d::Zero(), 12, Eigen::Vector3d(1, 0, 0), -1});  // not in F
  // The same triangles, moved by a known affine map: a point keeps its barycentric place.
  Eigen::Matrix3d A;
  A << 2, 0.5, 0, 0, 1, -1, 0.3, 0, 3;
  const Eigen::Vector3d t(1, -2, 4);
  const Eigen::MatrixX3d moved = (cube.V * A.transpose()).rowwise() + t.transpose();
  const LandmarkSet c = carry_landmarks(s, cube.F, moved);
  ASSERT_EQ(c.points.size(), 1u);
  const Eigen::Vector3d before =
      0.2 * cube.V.row(cube.F(3, 0)) + 0.3 * cube.V.row(cube.F(3, 1)) + 0.5 * cube.V.row(cube.F(3, 2));
  EXPECT_LT((c.points[0].xyz - (A * before + t)).norm(), 1e-12);
  EXPECT_EQ(c.points[0].triangle, 3);
  EXPECT_EQ(c.points[0].confidence, 0.7);
  // Identity: on its own mesh a point stays where it is.
  EXPECT_LT((carry_landmarks(s, cube.F, cube.V).points[0].xyz - before).norm(), 1e-15);
}

}  // namespace
}  // namespace fx
