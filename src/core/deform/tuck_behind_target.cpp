#include "core/deform/tuck_behind_target.h"

#include "core/deform/laplacian.h"
#include "core/geometry/adjacency.h"

#include <Eigen/Geometry>

#include <algorithm>

namespace fx {

namespace {

Eigen::Vector3d triangle_normal(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int t) {
  const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
  return (b - a).cross(c - a);
}

// inside_out_on_target over the triangles `candidates` yields (ascending ids).
template <class Candidates>
std::vector<int> inside_out_among(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const std::vector<char>& checked,
                                  const SurfaceIndex& target, const Eigen::MatrixX3d& target_normals, double on_surface,
                                  const Candidates& candidates) {
  // Each vertex's distance once (a search bounded by `on_surface`), then the triangles whose
  // corners are all on the surface.
  std::vector<signed char> near_state(V.rows(), -1);
  auto near = [&](int v) {
    if (near_state[v] < 0) near_state[v] = target.closest(V.row(v).transpose(), on_surface, {}).triangle >= 0;
    return near_state[v] == 1;
  };
  std::vector<int> out;
  candidates([&](int t) {
    if (!checked[t] || !near(F(t, 0)) || !near(F(t, 1)) || !near(F(t, 2))) return;
    const Eigen::Vector3d centroid = (V.row(F(t, 0)) + V.row(F(t, 1)) + V.row(F(t, 2))).transpose() / 3.0;
    const ClosestPoint cp = target.closest(centroid);
    if (cp.triangle >= 0 && triangle_normal(V, F, t).dot(target_normals.row(cp.triangle).transpose()) < 0) out.push_back(t);
  });
  return out;
}

}  // namespace

std::vector<int> inside_out_on_target(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const std::vector<char>& checked,
                                      const SurfaceIndex& target, const Eigen::MatrixX3d& target_normals,
                                      double on_surface) {
  return inside_out_among(V, F, checked, target, target_normals, on_surface, [&](const auto& visit) {
    for (int t = 0; t < static_cast<int>(F.rows()); ++t) visit(t);
  });
}

std::vector<int> inside_out_on_target(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const std::vector<char>& checked,
                                      const SurfaceIndex& target, const Eigen::MatrixX3d& target_normals, double on_surface,
                                      const std::vector<int>& among) {
  std::vector<int> out = inside_out_among(V, F, checked, target, target_normals, on_surface, [&](const auto& visit) {
    for (int t : among) visit(t);
  });
  std::sort(out.begin(), out.end());
  return out;
}

TuckResult tuck_behind_target(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                              const std::vector<char>& checked, const std::vector<char>& movable, const SurfaceIndex& target,
                              const Eigen::MatrixX3d& target_normals, const TuckParams& params,
                              const std::vector<int>* inside_out) {
  TuckResult r;
  r.V = V;
  std::vector<int> bad =
      inside_out ? *inside_out : inside_out_on_target(r.V, F, checked, target, target_normals, params.on_surface);
  r.inside_out_before = static_cast<int>(bad.size());
  const Adjacency vv = vertex_vertex_adjacency(F, static_cast<int>(V.rows()));
  const Adjacency vf = vertex_face_adjacency(F, static_cast<int>(V.rows()));
  std::vector<char> freed(V.rows(), 0);
  std::vector<int> free_list;
  for (int round = 0; round < params.rounds && !bad.empty(); ++round) {
    // Where the target has a layer facing the triangle's way close by (the other lip, the lid over
    // the eyeball), its corners belong there; elsewhere they go behind the surface.
    std::vector<int> front, layer_moved;
    for (int t : bad) {
      const Eigen::Vector3d normal = triangle_normal(r.V, F, t);
      for (int k = 0; k < 3; ++k) {
        const int v = F(t, k);
        if (!movable[v] || freed[v]) continue;
        const ClosestPoint same_way = target.closest(r.V.row(v).transpose(), params.other_layer, [&](int u) {
          return normal.dot(target_normals.row(u).transpose()) > 0;
        });
        if (same_way.triangle >= 0) {
          r.V.row(v) = same_way.point.transpose();
          layer_moved.push_back(v);
          ++r.moved_to_layer;
        } else {
          freed[v] = 1, front.push_back(v), free_list.push_back(v);
        }
      }
    }
    grow_rings(vv, front, round, [&](int w) {  // from the second round on, rings around them too
      if (!movable[w] || freed[w]) return false;
      freed[w] = 1;
      free_list.push_back(w);
      return true;
    });
    if (!free_list.empty()) {
      std::vector<char> known(V.rows(), 1);
      for (int v : free_list) known[v] = 0;
      r.V = laplacian_edit(F, r.V, known, rest);
    }
    for (int v : free_list) {
      const ClosestPoint c = target.closest(r.V.row(v).transpose());
      if (c.triangle < 0) continue;
      const Eigen::Vector3d n = target_normals.row(c.triangle).transpose();
      const double depth = (r.V.row(v).transpose() - c.point).dot(n);  // > 0: in front of the surface
      if (depth > -params.margin) r.V.row(v) -= (depth + params.margin) * n.transpose();
    }
    // Only the triangles around what moved can have changed.
    std::vector<char> touched(F.rows(), 0);
    for (const std::vector<int>* moved : {&free_list, &layer_moved})
      for (int v : *moved)
        for (int t : vf[v]) touched[t] = 1;
    bad = inside_out_among(r.V, F, checked, target, target_normals, params.on_surface, [&](const auto& visit) {
      for (int t = 0; t < static_cast<int>(F.rows()); ++t)
        if (touched[t]) visit(t);
    });
  }
  r.inside_out_after = static_cast<int>(bad.size());
  r.moved = static_cast<int>(free_list.size());
  r.freed = std::move(free_list);
  return r;
}

}  // namespace fx
