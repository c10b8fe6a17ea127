// facexfer — how far one layer of a mesh stands off another beneath it (an eyeball's outer shell
// over its inner ball).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fx {

//! For each triangle of `outer` (ids into F), the distance from its centroid, against its
//! normal (into the surface it bounds), to the first triangle of `inner` (ids into F) the ray
//! meets; +inf when it meets none within `max_distance` (units of V), or the triangle is
//! degenerate. On ICT-FaceKit's eyes the sclera shell lies a small, even gap over the inner ball,
//! except at the cornea, which bulges away from it. Preconditions: F indexes rows of V, wound
//! outward; the ids index rows of F.
std::vector<double> layer_gaps(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const std::vector<int>& outer,
                               const std::vector<int>& inner, double max_distance);

}  // namespace fx
