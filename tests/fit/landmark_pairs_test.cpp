// Tests of fit/landmark_pairs: which landmark pairs the fit places the template by.
#include "fit/landmark_pairs.h"

#include "core/errors.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx::fit {
namespace {

LandmarkSet ibug_set(double offset) {
  LandmarkSet s;
  for (int k = 0; k < 68; ++k)
    s.points.push_back({ibug_name(k), Eigen::Vector3d(k, 0.5 * k, offset), -1, Eigen::Vector3d::Zero(), -1});
  return s;
}

// Pairs by name in the target's order; the jaw line and the brows left out on request.
TEST(LandmarkPairs, PairByNameAndLeaveOutTheJawAndBrowsOnRequest) {
  const LandmarkSet tmpl = ibug_set(0), target = ibug_set(1);
  FitInput in;
  in.template_landmarks = &tmpl;
  in.target_landmarks = &target;
  const LandmarkPairs all = pair_landmarks(in, {});
  ASSERT_EQ(all.names.size(), 68u);
  EXPECT_EQ(all.names[30], ibug_name(30));
  EXPECT_EQ(all.to(30, 2) - all.from(30, 2), 1.0);
  EXPECT_DOUBLE_EQ(all.weight.mean(), 1.0);
  FitParams p;
  p.landmark_pairs.ignore_jaw_contour = true;
  EXPECT_EQ(pair_landmarks(in, p).names.size(), 68u - 17u);
  p.landmark_pairs.ignore_brows = true;
  const LandmarkPairs some = pair_landmarks(in, p);
  EXPECT_EQ(some.names.size(), 68u - 27u);
  EXPECT_EQ(some.names.front(), ibug_name(27));
}

// Fewer than four shared names: no similarity can be placed.
TEST(LandmarkPairs, FewerThanFourSharedThrows) {
  LandmarkSet tmpl = ibug_set(0), target;
  for (int k : {30, 36, 45}) target.points.push_back(tmpl.points[static_cast<std::size_t>(k)]);
  target.points.push_back({"not_in_the_template", Eigen::Vector3d::Zero(), -1, Eigen::Vector3d::Zero(), -1});
  FitInput in;
  in.template_landmarks = &tmpl;
  in.target_landmarks = &target;
  EXPECT_THROW(pair_landmarks(in, {}), InvalidInputError);
}

// The outer eye corners' distance, or without them half the landmarks' RMS spread.
TEST(LandmarkPairs, TemplateInterocularFromTheOuterEyeCorners) {
  const LandmarkSet s = ibug_set(0);
  EXPECT_DOUBLE_EQ(template_interocular(s, Eigen::MatrixX3d()), (s.points[45].xyz - s.points[36].xyz).norm());
  Eigen::MatrixX3d from(2, 3);
  from << -1, 0, 0, 1, 0, 0;
  EXPECT_DOUBLE_EQ(template_interocular(LandmarkSet{}, from), 0.5);
}

}  // namespace
}  // namespace fx::fit
