#include "core/geometry/exposure.h"

#include "core/geometry/bounding_box.h"
#include "core/geometry/measures.h"
#include "core/geometry/sphere_directions.h"
#include "core/geometry/triangle_bvh.h"

#include <cmath>
#include <numbers>
#include <thread>

namespace fx {

ExposureCone::ExposureCone(const ExposureParams& params)
    : cos_cone_(std::cos(params.cone_deg * std::numbers::pi / 180)), decided_at_(params.decided_at) {
  // A sphere dense enough that about `directions` of its directions fall in the cone.
  dirs_ = fibonacci_sphere(static_cast<int>(std::ceil(params.directions * 2.0 / (1.0 - cos_cone_))));
}

double ExposureCone::exposure(const TriangleBvh& bvh, const Eigen::Vector3d& p, const Eigen::Vector3d& normal,
                              double eps) const {
  std::vector<const Eigen::Vector3d*> in_cone;
  for (const Eigen::Vector3d& d : dirs_)
    if (d.dot(normal) >= cos_cone_) in_cone.push_back(&d);
  if (in_cone.empty()) return -1.0;
  const double total = static_cast<double>(in_cone.size());
  int escaped = 0;
  for (const Eigen::Vector3d* d : in_cone) {
    escaped += !bvh.occluded(p + eps * normal, *d, eps);
    if (decided_at_ >= 0 && escaped >= decided_at_ * total) break;
  }
  return escaped / total;
}

std::vector<double> vertex_exposure(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const std::vector<char>& which,
                                    const ExposureParams& params) {
  const Eigen::Index n = V.rows();
  std::vector<double> out(n, -1.0);
  if (F.rows() == 0) return out;
  const TriangleBvh bvh(V, F);
  const Eigen::MatrixX3d N = vertex_normals(V, F);
  const ExposureCone cone(params);
  const double eps = 1e-9 * bounding_box(V).diagonal();
  auto work = [&](Eigen::Index begin, Eigen::Index end) {
    for (Eigen::Index v = begin; v < end; ++v)
      if ((which.empty() || which[v]) && N.row(v).squaredNorm() > 0)
        out[v] = cone.exposure(bvh, V.row(v).transpose(), N.row(v).transpose(), eps);
  };
  // Two halves on two threads: the rays are independent and the hierarchy is read-only.
  std::thread other(work, n / 2, n);
  work(0, n / 2);
  other.join();
  return out;
}

}  // namespace fx
