// facexfer — closest point of a triangle to a point.
#pragma once

#include <Eigen/Core>

namespace fx {

//! A closest point on a surface.
struct ClosestPoint {
  //! Triangle id; −1: none found.
  int triangle = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  //! Weights of the corners 0, 1, 2.
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  //! |point − query|, units of the mesh.
  double distance = 0;
};

//! Closest point of triangle (a, b, c) to p (Ericson, "Real-Time Collision Detection", 5.1.5),
//! with its barycentric weights and distance; `triangle` is left −1 for the caller to set. A
//! degenerate triangle whose closest point is interior answers corner a.
ClosestPoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c);

}  // namespace fx
