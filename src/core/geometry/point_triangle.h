// facexfer — closest point of a triangle to a point.
#pragma once

#include <Eigen/Core>

namespace fx {

struct ClosestPoint {
  int triangle = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  double distance = 0;
};

//! Closest point of triangle (a, b, c) to p (Ericson, "Real-Time Collision Detection", 5.1.5).
ClosestPoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace fx
