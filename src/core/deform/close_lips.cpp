#include "core/deform/close_lips.h"

#include "core/deform/laplacian.h"
#include "core/geometry/adjacency.h"
#include "core/geometry/edge_path.h"

#include <algorithm>

namespace fx {

LipClosure close_lips(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                      const std::vector<char>& skin, const std::vector<char>& absent, const std::array<int, 8>& inner_lip,
                      const SurfaceIndex& target, const Eigen::MatrixX3d& target_normals, const LipClosureParams& params) {
  LipClosure r{V, false, {}};
  const auto n = static_cast<int>(V.rows());
  const Adjacency vv = vertex_vertex_adjacency(F, n);
  const auto& p = inner_lip;
  const std::vector<int> upper = edge_path_through(rest, vv, {p[0], p[1], p[2], p[3], p[4]});
  const std::vector<int> lower = edge_path_through(rest, vv, {p[4], p[5], p[6], p[7], p[0]});
  if (upper.size() < 3 || lower.size() < 3) return r;
  // The target's lips are one surface where the template's inner lips beside the lines are absent.
  std::vector<char> near(n, 0);
  std::vector<int> front;
  for (const std::vector<int>* line : {&upper, &lower})
    for (int v : *line) near[v] = 1, front.push_back(v);
  bool any_absent = false;
  grow_rings(vv, front, params.absent_reach, [&](int w) {
    if (near[w]) return false;
    near[w] = 1;
    any_absent = any_absent || absent[w];
    return true;
  });
  if (!any_absent) return r;
  // Each line vertex but the corners meets the nearest vertex (on the rest) of the other line at
  // the target's surface point nearest their midpoint, `depth` behind it.
  Eigen::MatrixX3d goal = Eigen::MatrixX3d::Zero(n, 3);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(n);
  int pairs = 0, meeting = 0;
  const auto meet = [&](const std::vector<int>& from, const std::vector<int>& to) {
    for (std::size_t i = 1; i + 1 < from.size(); ++i) {
      const int u = from[i];
      int partner = to[1];
      for (std::size_t j = 1; j + 1 < to.size(); ++j)
        if ((rest.row(to[j]) - rest.row(u)).squaredNorm() < (rest.row(partner) - rest.row(u)).squaredNorm()) partner = to[j];
      ++pairs;
      const ClosestPoint c = target.closest(0.5 * (V.row(u) + V.row(partner)).transpose());
      if (c.triangle < 0 || (params.max_seam_distance > 0 && c.distance > params.max_seam_distance)) continue;
      ++meeting;
      const Eigen::Vector3d seam = c.point - params.depth * target_normals.row(c.triangle).transpose();
      goal.row(u) += seam.transpose(), count(u) += 1;
      goal.row(partner) += seam.transpose(), count(partner) += 1;
    }
  };
  meet(upper, lower);
  meet(lower, upper);
  if (2 * meeting < pairs) return r;  // the mouth stands open: the target's lips do not meet
  std::vector<std::pair<int, Eigen::Vector3d>> goals;
  for (int v = 0; v < n; ++v)
    if (count(v) > 0) goals.emplace_back(v, goal.row(v).transpose() / count(v));
  if (goals.empty()) return r;
  r.V = move_and_rebuild(F, V, rest, goals, skin, absent, params.rings, r.moved);
  r.closed = true;
  return r;
}

}  // namespace fx
