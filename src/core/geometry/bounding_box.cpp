#include "core/geometry/bounding_box.h"

#include <limits>

namespace fx {

BoundingBox bounding_box(const Eigen::MatrixX3d& V) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  BoundingBox b{Eigen::Vector3d::Constant(inf), Eigen::Vector3d::Constant(-inf)};
  bool any = false;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const Eigen::Vector3d p = V.row(i).transpose();
    if (!p.allFinite()) continue;
    b.min = b.min.cwiseMin(p);
    b.max = b.max.cwiseMax(p);
    any = true;
  }
  return any ? b : BoundingBox{};
}

}  // namespace fx
