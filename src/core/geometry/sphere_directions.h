// facexfer — evenly spread directions on the unit sphere.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fx {

//! `n` unit vectors spread evenly over the sphere (a Fibonacci lattice: equal-area bands, each
//! turned by the golden angle). Deterministic.
std::vector<Eigen::Vector3d> fibonacci_sphere(int n);

}  // namespace fx
