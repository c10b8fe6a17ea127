#include "core/deform/relax_folds.h"

#include "core/deform/laplacian.h"
#include "core/geometry/adjacency.h"
#include "core/geometry/measures.h"

#include <Eigen/Geometry>

#include <algorithm>

namespace fx {

std::vector<int> folded_triangles(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                  const Eigen::MatrixX3d& reference_normals, const std::vector<char>& checked,
                                  double min_dot) {
  std::vector<int> out;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    if (!checked[t]) continue;
    const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double scale = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
    const double len = n.norm();
    if (len <= 1e-12 * scale || n.dot(reference_normals.row(t).transpose()) < min_dot * len) out.push_back(static_cast<int>(t));
  }
  return out;
}

RelaxResult relax_folds(const Eigen::MatrixX3d& V0, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                        const Eigen::MatrixX3d& reference_normals,
                        const std::vector<char>& checked, const std::vector<char>& movable,
                        const std::vector<char>& snapped, const SurfaceIndex* target, const RelaxParams& params) {
  RelaxResult r;
  r.V = V0;
  const int n = static_cast<int>(V0.rows());
  const Adjacency vv = vertex_vertex_adjacency(F, n);
  std::vector<int> folds = folded_triangles(r.V, F, reference_normals, checked, params.min_dot);
  r.folded_before = static_cast<int>(folded_triangles(r.V, F, reference_normals, checked).size());
  std::vector<char> held = snapped;  // vertices kept on the target

  // Each round touches only the region around the folds: normals, moves and the fold test are
  // computed there (other vertices do not move, so their triangles keep their state).
  const Adjacency vf = vertex_face_adjacency(F, n);
  std::vector<char> active(n, 0), face_seen(F.rows(), 0), is_fold(F.rows(), 0);
  for (int t : folds) is_fold[t] = 1;
  auto folded = [&](int t) {
    if (!checked[t]) return false;
    const Eigen::Vector3d a = r.V.row(F(t, 0)), b = r.V.row(F(t, 1)), c = r.V.row(F(t, 2));
    const Eigen::Vector3d nrm = (b - a).cross(c - a);
    const double scale = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
    const double len = nrm.norm();
    return len <= 1e-12 * scale || nrm.dot(reference_normals.row(t).transpose()) < params.min_dot * len;
  };
  std::vector<int> region, front, grown;
  std::vector<Eigen::Vector3d> moved;
  std::vector<int> on_triangle(n, -1);  // each held vertex's last closest triangle: the search's hint
  int rings = 1;
  // Three phases: (0) every snapped vertex held on the target; (1) the corners of the folds
  // still left let off the surface; (2) also the ring around them. Folds the target surface
  // itself forces (closest points out of order along a lid or lip crease) cannot be undone on it.
  // A phase ends when its fold count has not reached a new low for `patience` rounds.
  int phase = 0, best = static_cast<int>(folds.size()), since_best = 0;
  for (int it = 0; it < params.max_iterations && !folds.empty(); ++it) {
    r.iterations = it + 1;
    if (it > 0 && it % params.grow_every == 0) ++rings;
    if (static_cast<int>(folds.size()) < best) best = static_cast<int>(folds.size()), since_best = 0;
    else if (++since_best >= params.patience) {
      if (phase == 2) break;
      ++phase;
      best = static_cast<int>(folds.size());
      since_best = 0;
      std::vector<int> release;
      for (int t : folds)
        for (int k = 0; k < 3; ++k) release.push_back(F(t, k));
      if (phase == 2) {
        const std::size_t corners = release.size();
        for (std::size_t i = 0; i < corners; ++i)
          for (int w : vv[release[i]]) release.push_back(w);
      }
      for (int v : release) held[v] = 0;
    }
    // The region: vertices of folded triangles and `rings` rings around them.
    for (int v : region) active[v] = 0;
    region.clear();
    front.clear();
    for (int t : folds)
      for (int k = 0; k < 3; ++k)
        if (!active[F(t, k)]) active[F(t, k)] = 1, front.push_back(F(t, k)), region.push_back(F(t, k));
    for (int ring = 0; ring < rings; ++ring) {
      grown.clear();
      for (int v : front)
        for (int w : vv[v])
          if (!active[w]) active[w] = 1, grown.push_back(w), region.push_back(w);
      std::swap(front, grown);
    }
    // Jacobi step: every move from the positions of the previous round.
    moved.assign(region.size(), Eigen::Vector3d::Zero());
    for (std::size_t i = 0; i < region.size(); ++i) {
      const int v = region[i];
      moved[i] = r.V.row(v).transpose();
      if (!movable[v] || vv[v].empty()) continue;
      Eigen::Vector3d c = Eigen::Vector3d::Zero(), rest_c = Eigen::Vector3d::Zero();
      for (int w : vv[v]) c += r.V.row(w).transpose(), rest_c += rest.row(w).transpose();
      c /= static_cast<double>(vv[v].size());
      rest_c /= static_cast<double>(vv[v].size());
      c += rest.row(v).transpose() - rest_c;  // the rest shape's Laplacian coordinate
      Eigen::Vector3d d = params.step * (c - moved[i]);
      // Area-weighted vertex normal from the incident triangles.
      Eigen::Vector3d nv = Eigen::Vector3d::Zero();
      for (int t : vf[v]) {
        const Eigen::Vector3d a = r.V.row(F(t, 0)), b = r.V.row(F(t, 1)), cc = r.V.row(F(t, 2));
        nv += (b - a).cross(cc - a);
      }
      if (nv.norm() > 0) nv.normalize();
      // Tangential for vertices held on the target (they will be re-projected anyway); free
      // vertices take the full Laplacian step, which also irons out folds across the normal.
      if (held[v] && nv.squaredNorm() > 0) d -= nv * nv.dot(d);
      moved[i] += d;
      if (held[v] && target) {
        const ClosestPoint hit = target->closest(moved[i], on_triangle[v]);
        moved[i] = hit.point;
        on_triangle[v] = hit.triangle;
      }
    }
    for (std::size_t i = 0; i < region.size(); ++i) r.V.row(region[i]) = moved[i].transpose();
    // Re-test the triangles the moves touched; the others keep their state.
    std::vector<int> touched;
    for (int v : region)
      for (int t : vf[v])
        if (!face_seen[t]) face_seen[t] = 1, touched.push_back(t);
    for (int t : touched) is_fold[t] = folded(t), face_seen[t] = 0;
    std::vector<int> still;
    for (int t : folds)
      if (is_fold[t]) still.push_back(t), face_seen[t] = 1;
    for (int t : touched)
      if (is_fold[t] && !face_seen[t]) still.push_back(t), face_seen[t] = 1;
    for (int t : still) face_seen[t] = 0;
    std::sort(still.begin(), still.end());
    folds = std::move(still);
  }
  // What the local rounds could not undo: rebuild growing regions around the folds in the rest
  // shape's local form with one sparse solve each (their border stays where it is).
  for (int ring = 1; ring <= params.solve_rings && !folds.empty(); ++ring) {
    std::vector<char> known(n, 1);
    std::vector<int> frontier;
    for (int t : folds)
      for (int k = 0; k < 3; ++k)
        if (movable[F(t, k)] && known[F(t, k)]) known[F(t, k)] = 0, frontier.push_back(F(t, k));
    for (int g = 0; g < ring; ++g) {
      std::vector<int> next;
      for (int v : frontier)
        for (int w : vv[v])
          if (movable[w] && known[w]) known[w] = 0, next.push_back(w);
      frontier = std::move(next);
    }
    r.V = laplacian_edit(F, r.V, known, rest);
    folds = folded_triangles(r.V, F, reference_normals, checked, params.min_dot);
  }
  r.folded_after = static_cast<int>(folded_triangles(r.V, F, reference_normals, checked).size());
  return r;
}

}  // namespace fx
