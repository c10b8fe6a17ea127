// facexfer — axis-aligned bounding box.
#pragma once

#include <Eigen/Core>

namespace fx {

//! An axis-aligned box; all-zero when empty.
struct BoundingBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent() const { return max - min; }
  Eigen::Vector3d center() const { return 0.5 * (min + max); }
  double diagonal() const { return extent().norm(); }
};

//! Box of the finite rows of V (non-finite rows are skipped; all-zero box for no finite rows).
BoundingBox bounding_box(const Eigen::MatrixX3d& V);

}  // namespace fx
