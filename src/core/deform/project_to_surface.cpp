#include "core/deform/project_to_surface.h"

#include "core/geometry/adjacency.h"
#include "core/geometry/boundary_loops.h"

#include <algorithm>
#include <cmath>

namespace fx {

std::vector<char> border_triangles(const Eigen::MatrixX3i& F) {
  const std::vector<unsigned char> edges = border_edges(F);
  return {edges.begin(), edges.end()};  // any edge set: a border triangle
}

ProjectionResult project_to_surface(const Eigen::MatrixX3d& V, const Eigen::MatrixX3d& normals,
                                    const std::vector<char>& movable, const SurfaceIndex& target,
                                    const Eigen::MatrixX3d& target_face_normals, const std::vector<char>& border,
                                    const ProjectionParams& params) {
  ProjectionResult r;
  r.V = V;
  r.snapped.assign(V.rows(), 0);
  r.triangle.assign(V.rows(), -1);
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    if (!movable[v]) continue;
    const Eigen::Vector3d p = V.row(v).transpose(), n = normals.row(v).transpose();
    ClosestPoint c = params.mode == ProjectionMode::NearestVertex ? target.closest_vertex(p) : target.closest(p);
    if (c.triangle < 0 || c.distance > params.max_distance) {
      ++r.rejected_far;
      continue;
    }
    auto compatible = [&](int t) { return target_face_normals.row(t).dot(n) >= params.min_normal_dot; };
    if (!compatible(c.triangle)) {
      // The nearest compatible surface within reach (the other lip, the other lid, ...).
      ClosestPoint best;
      if (params.mode == ProjectionMode::ClosestPoint) best = target.closest(p, params.max_distance, compatible);
      if (best.triangle < 0 || best.distance > params.max_distance) {
        ++r.rejected_normal;
        continue;
      }
      c = best;
    }
    if (params.reject_border && border[c.triangle] && c.distance > 0) {
      // On a border triangle, only accept when the vertex sits over the surface (the offset runs
      // along the normal), not beside the border edge.
      const Eigen::Vector3d off = p - c.point;
      if (std::abs(off.dot(target_face_normals.row(c.triangle).transpose())) < 0.95 * off.norm()) {
        ++r.rejected_border;
        continue;
      }
    }
    r.V.row(v) = c.point.transpose();
    r.snapped[v] = 1;
    r.triangle[v] = c.triangle;
    ++r.snapped_count;
  }
  return r;
}

}  // namespace fx
