// Tests of src/core/geometry/ray_consensus.cpp: the point nearest to several rays.
#include "core/geometry/ray_consensus.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace fx {
namespace {

// Rays from cameras on a circle of radius 10 around `target`, all through it.
std::vector<Ray> rays_through(const Eigen::Vector3d& target, int cameras) {
  std::vector<Ray> rays;
  for (int i = 0; i < cameras; ++i) {
    const double a = 0.3 * (i - cameras / 2);
    const Eigen::Vector3d eye = target + 10 * Eigen::Vector3d(std::sin(a), 0.2 * i - 0.3, std::cos(a));
    rays.push_back({eye, (target - eye).normalized()});
  }
  return rays;
}

TEST(RayConsensus, RaysThroughOnePointFindItWhateverThePrior) {
  const Eigen::Vector3d p(1, 2, 3);
  const RayConsensus c = nearest_to_rays(rays_through(p, 5), Eigen::Vector3d(40, -7, 9));
  ASSERT_TRUE(c.found);
  EXPECT_LT((c.point - p).norm(), 1e-4);
  EXPECT_EQ(c.inliers, 5);
  EXPECT_LT(c.rms, 1e-4);
}

TEST(RayConsensus, AnOutlierRayIsRejectedAndTheOthersAgree) {
  const Eigen::Vector3d p(1, 2, 3);
  std::vector<Ray> rays = rays_through(p, 5);
  // One camera's point is 2 units off (a detector's misplaced point in one view).
  const Eigen::Vector3d off = p + Eigen::Vector3d(2, 0, 0);
  rays[3].direction = (off - rays[3].origin).normalized();
  const RayConsensus all = nearest_to_rays(rays, p, {.outlier_distance = 100});
  EXPECT_GT((all.point - p).norm(), 0.2);  // kept, it drags the point
  const RayConsensus c = nearest_to_rays(rays, p, {.outlier_distance = 0.5});
  ASSERT_TRUE(c.found);
  EXPECT_EQ(c.inliers, 4);
  EXPECT_FALSE(c.inlier[3]);
  EXPECT_LT((c.point - p).norm(), 1e-4);
  // Two rays that miss each other by more than the outlier distance: no consensus.
  std::vector<Ray> two = {{Eigen::Vector3d(0, 0, 10), -Eigen::Vector3d::UnitZ()},
                          {Eigen::Vector3d(10, 5, 0), -Eigen::Vector3d::UnitX()}};
  EXPECT_FALSE(nearest_to_rays(two, Eigen::Vector3d::Zero(), {.outlier_distance = 1}).found);
  EXPECT_TRUE(nearest_to_rays(two, Eigen::Vector3d::Zero(), {.outlier_distance = 3}).found);
}

TEST(RayConsensus, ParallelRaysFixOnlyTheirLineNearestThePrior) {
  std::vector<Ray> rays = {{Eigen::Vector3d(0, 0, 10), -Eigen::Vector3d::UnitZ()},
                           {Eigen::Vector3d(0, 0, 12), -Eigen::Vector3d::UnitZ()}};
  const RayConsensus c = nearest_to_rays(rays, Eigen::Vector3d(3, 4, 5));
  ASSERT_TRUE(c.found);
  EXPECT_LT((c.point - Eigen::Vector3d(0, 0, 5)).norm(), 1e-9);
  // Too few rays for min_rays: none found.
  EXPECT_FALSE(nearest_to_rays({rays[0]}, Eigen::Vector3d::Zero(), {.min_rays = 2}).found);
}

}  // namespace
}  // namespace fx
