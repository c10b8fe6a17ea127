// facexfer — the least-squares sphere through points.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fx {

//! Least-squares sphere through points (algebraic fit: |p|² = 2 c·p + (r² − |c|²)), with the RMS
//! of the points' distances to it. Needs 4 points not on one plane (radius 0 otherwise).
struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0, rms = 0;
};
Sphere fit_sphere(const std::vector<Eigen::Vector3d>& points);

}  // namespace fx
