// Automatic against manual landmarks: the comparison's measures.
#include "pipeline/compare.h"
#include "bench_cases.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace fx::pipeline {
namespace {

namespace fs = std::filesystem;

TEST(Compare, IdenticalLandmarksAreZeroAndAMovedOneShowsAlone) {
  FX_REQUIRE_SHARED(shared);
  test::TempDir dir;
  const FaceTemplate tmpl = load_template((shared / "data/ict-facekit/template").string());
  const fs::path case_dir = shared / "bench/ict-dev/ict-04-coarse-zup";
  const std::string gt = test::write_ground_truth_landmarks(case_dir, dir.file("gt.json"));
  const TargetParams p;
  const TargetResult a = compute_target(tmpl, {"a", (case_dir / "target.obj").string(), gt}, nullptr, p);
  const FitComparison same = compare_fits(tmpl, a, a);
  EXPECT_EQ(same.landmarks.size(), 68u);
  EXPECT_EQ(same.landmark_mean, 0.0);
  EXPECT_EQ(same.neutral_max, 0.0);
  EXPECT_EQ(same.expressions_max, 0.0);
  EXPECT_EQ(same.expressions, 53);
  // Every one of the template's 68 landmarks has a point refined by the fit (fitted_distance −1:
  // none), and each lies near the given (true) one.
  for (const LandmarkDifference& d : same.landmarks) {
    EXPECT_NE(d.fitted_distance, -1.0) << d.name;
    EXPECT_LT(d.fitted_distance, 0.25 * same.interocular) << d.name;
  }
  EXPECT_LT(same.fitted_landmark_mean, 0.1 * same.interocular);
  // Moving one landmark by 1 unit shows up in that landmark only; the refined points are the
  // automatic side's fitted landmarks.
  TargetResult b = a;
  b.landmarks.points[30].xyz.x() += 1.0;
  b.fitted_landmarks = a.landmarks;
  b.fit.V.array() += 0.5;
  const FitComparison moved = compare_fits(tmpl, b, a);
  EXPECT_NEAR(moved.landmarks[30].distance, 1.0, 1e-12);
  EXPECT_NEAR(moved.landmark_mean, 1.0 / 68, 1e-12);
  EXPECT_EQ(moved.fitted_landmark_mean, 0.0);
  EXPECT_NEAR(moved.neutral_mean, 0.5 * std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(moved.expressions_max, 0.5 * std::sqrt(3.0), 1e-9);
}

}  // namespace
}  // namespace fx::pipeline
