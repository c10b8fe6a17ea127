#include "core/geometry/mirror_symmetry.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace fx {

MirrorPlane mirror_symmetry_plane(const Eigen::MatrixX3d& V, const TriangleBvh& bvh, const Eigen::Vector3d& center,
                                  const Eigen::Vector3d& normal, const MirrorParams& params) {
  std::vector<Eigen::Vector3d> near;
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if ((V.row(v).transpose() - center).squaredNorm() < params.radius * params.radius) near.push_back(V.row(v).transpose());
  const std::size_t stride = std::max<std::size_t>(1, near.size() / std::max(1, params.max_samples));
  MirrorPlane plane;
  plane.normal = normal;
  plane.offset = normal.dot(center);
  for (int round = 0; round < params.rounds; ++round) {
    Eigen::Vector3d direction = Eigen::Vector3d::Zero(), mid = Eigen::Vector3d::Zero();
    int pairs = 0;
    for (std::size_t i = 0; i < near.size(); i += stride) {
      const Eigen::Vector3d& p = near[i];
      const double side = plane.normal.dot(p) - plane.offset;
      if (std::abs(side) < params.midline) continue;
      const ClosestPoint image = bvh.closest(plane.reflect(p), params.gate);
      if (image.triangle < 0) continue;
      const Eigen::Vector3d across = p - image.point;
      direction += side > 0 ? across : Eigen::Vector3d(-across);
      mid += 0.5 * (p + image.point);
      ++pairs;
    }
    if (pairs < params.min_pairs || direction.norm() <= 0) break;
    plane.normal = direction.normalized();
    plane.offset = plane.normal.dot(mid / pairs);
    plane.pairs = pairs;
    plane.rounds = round + 1;
  }
  return plane;
}

std::vector<int> mirror_partners(const SurfaceIndex& mesh, const MirrorPlane& plane, double tolerance) {
  const Eigen::MatrixX3d& V = mesh.V();
  const Eigen::MatrixX3i& F = mesh.F();
  std::vector<int> out(V.rows(), -1);
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = V.row(v).transpose();
    const ClosestPoint c = mesh.closest_vertex(plane.reflect(p));
    if (c.triangle < 0 || c.distance > tolerance) continue;
    out[v] = nearest_corner(F, c.triangle, c.barycentric);
  }
  return out;
}

std::vector<int> mirror_map(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::Vector3d& center,
                            const Eigen::Vector3d& normal, double size) {
  const SurfaceIndex index(V, F);
  const MirrorPlane plane = mirror_symmetry_plane(V, index.bvh(), center, normal,
                                                  {.radius = 2 * size, .gate = 0.02 * size, .midline = 0.05 * size});
  constexpr double kMaxTurnCos = 0.9659;  // cos 15°: farther from the guess, no symmetry
  if (plane.rounds == 0 || plane.normal.dot(normal) < kMaxTurnCos) return {};
  return mirror_partners(index, plane, 0.01 * size);
}

}  // namespace fx
