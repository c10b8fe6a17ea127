#include "fit/outline_pairs.h"

#include "core/geometry/adjacency.h"
#include "core/geometry/boundary_loops.h"
#include "core/geometry/ray_consensus.h"
#include "core/geometry/silhouette.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <map>

namespace fx::fit {

namespace {

// Behind the camera a point is no nearer the ray for being near its line.
double distance_to_ray(const OutlinePoint& p, const Eigen::Vector3d& x) {
  if ((x - p.eye).dot(p.direction) <= 0) return std::numeric_limits<double>::infinity();
  return distance_to_line(p.eye, p.direction, x);
}

}  // namespace

std::vector<OutlinePoint> outline_on_target(const std::vector<OutlinePoint>& outline, const Eigen::MatrixX3d& V,
                                            const Eigen::MatrixX3i& F, const OutlinePairParams& params) {
  const auto n = static_cast<int>(V.rows());
  const Adjacency vertex_faces = vertex_face_adjacency(F, n);
  const std::vector<char> border = border_vertices(F, n);
  std::vector<int> inner;
  for (int v = 0; v < n; ++v)
    if (!border[v]) inner.push_back(v);
  std::map<std::array<double, 3>, std::vector<int>> silhouettes;
  std::vector<OutlinePoint> out;
  for (const OutlinePoint& p : outline) {
    const std::array<double, 3> key{p.eye.x(), p.eye.y(), p.eye.z()};
    auto it = silhouettes.find(key);
    if (it == silhouettes.end()) it = silhouettes.emplace(key, silhouette_vertices(V, F, vertex_faces, p.eye, inner)).first;
    const bool near = std::any_of(it->second.begin(), it->second.end(),
                                  [&](int v) { return distance_to_ray(p, V.row(v).transpose()) < params.max_distance; });
    if (near) out.push_back(p);
  }
  return out;
}

OutlinePairs pair_outline(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, const Adjacency& vertex_faces,
                          const std::vector<int>& candidates, const std::vector<OutlinePoint>& outline,
                          const OutlinePairParams& params) {
  OutlinePairs out;
  if (outline.empty()) return out;
  // One silhouette per camera: the points of a view share its eye.
  std::map<std::array<double, 3>, std::vector<int>> silhouettes;
  std::vector<Eigen::Vector3d> from, to;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const OutlinePoint& p = outline[i];
    const std::array<double, 3> key{p.eye.x(), p.eye.y(), p.eye.z()};
    auto it = silhouettes.find(key);
    if (it == silhouettes.end())
      it = silhouettes.emplace(key, silhouette_vertices(X, F, vertex_faces, p.eye, candidates)).first;
    int best = -1;
    double best_distance = params.max_distance;
    Eigen::Vector3d best_point;
    for (int v : it->second) {
      const Eigen::Vector3d x = X.row(v).transpose();
      const double d = distance_to_ray(p, x);
      if (d < best_distance) best_distance = d, best = v, best_point = p.eye + (x - p.eye).dot(p.direction) * p.direction;
    }
    if (best < 0 || best_distance <= params.dead_zone) continue;
    const Eigen::Vector3d x = X.row(best).transpose();
    best_point += (x - best_point) * (params.dead_zone / best_distance);
    out.point.push_back(static_cast<int>(i));
    out.vertex.push_back(best);
    from.push_back(X.row(best).transpose());
    to.push_back(best_point);
  }
  out.from.resize(static_cast<Eigen::Index>(from.size()), 3);
  out.to.resize(static_cast<Eigen::Index>(to.size()), 3);
  for (std::size_t i = 0; i < from.size(); ++i)
    out.from.row(static_cast<Eigen::Index>(i)) = from[i].transpose(),
    out.to.row(static_cast<Eigen::Index>(i)) = to[i].transpose();
  return out;
}

}  // namespace fx::fit
