#include "core/geometry/layer_gaps.h"

#include "core/geometry/triangle_bvh.h"

#include <Eigen/Geometry>

#include <limits>

namespace fx {

std::vector<double> layer_gaps(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const std::vector<int>& outer,
                               const std::vector<int>& inner, double max_distance) {
  Eigen::MatrixX3i below(inner.size(), 3);
  for (std::size_t i = 0; i < inner.size(); ++i) below.row(static_cast<Eigen::Index>(i)) = F.row(inner[i]);
  const TriangleBvh bvh(V, below);
  std::vector<double> out(outer.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < outer.size(); ++i) {
    const int t = outer[i];
    const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() <= 0) continue;
    if (const auto hit = bvh.intersect((a + b + c) / 3.0, -n.normalized(), 0.0, max_distance)) out[i] = hit->t;
  }
  return out;
}

}  // namespace fx
