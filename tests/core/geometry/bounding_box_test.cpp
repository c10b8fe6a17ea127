// Tests of src/core/geometry/bounding_box.cpp: bounding boxes.
#include "core/geometry/bounding_box.h"
#include "core/geometry/triangle_bvh.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <numbers>
#include <random>
#include <set>

namespace fx {
namespace {

TEST(BoundingBox, IgnoresNonFinite) {
  Eigen::MatrixX3d V(3, 3);
  V << 0, -1, 2, std::nan(""), 100, 100, 3, 1, -2;
  const BoundingBox b = bounding_box(V);
  EXPECT_EQ(b.min, Eigen::Vector3d(0, -1, -2));
  EXPECT_EQ(b.max, Eigen::Vector3d(3, 1, 2));
  EXPECT_DOUBLE_EQ(b.diagonal(), std::sqrt(9 + 4 + 16.0));
}

}  // namespace
}  // namespace fx
