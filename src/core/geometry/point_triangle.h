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

//! The corner of triangle `triangle` (a row of F) with the largest barycentric weight: the mesh
//! vertex nearest a point given on the surface as a triangle and weights (a landmark, a closest
//! point). Ties go to the lower corner. Precondition: 0 ≤ triangle < F.rows().
int nearest_corner(const Eigen::MatrixX3i& F, int triangle, const Eigen::Vector3d& barycentric);

}  // namespace fx
