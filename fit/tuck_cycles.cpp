#include "fit/tuck_cycles.h"

#include "core/deform/relax_folds.h"
#include "core/deform/tuck_behind_target.h"
#include "core/geometry/adjacency.h"

#include <algorithm>
#include <numeric>

namespace fx::fit {

namespace {

// Ids of the triangles touching any of `vertices`, ascending.
std::vector<int> triangles_around(const Adjacency& vertex_faces, const std::vector<int>& vertices) {
  std::vector<int> out;
  for (int v : vertices) out.insert(out.end(), vertex_faces[v].begin(), vertex_faces[v].end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The vertices where A and B differ.
std::vector<int> differing(const Eigen::MatrixX3d& A, const Eigen::MatrixX3d& B) {
  std::vector<int> out;
  for (Eigen::Index v = 0; v < A.rows(); ++v)
    if (A.row(v) != B.row(v)) out.push_back(static_cast<int>(v));
  return out;
}

// The cycles (tuck_cycles' comment); returns the vertices tucked in the best mesh. `faults(Y,
// among)`: the triangles of `among` inside-out or folded.
template <class Faults>
int tuck(Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const Eigen::MatrixX3d& rest,
         const Eigen::MatrixX3d& reference_normals, const std::vector<char>& checked, const std::vector<char>& skin,
         const std::vector<char>& snapped, const TargetSurface& target, double iod, const FitParams& params,
         const Faults& faults) {
  const TuckParams tp = params.tuck.in_target_units(iod);
  const int n = static_cast<int>(X.rows());
  const Adjacency vv = vertex_vertex_adjacency(TF, n), vf = vertex_face_adjacency(TF, n);
  std::vector<int> all(TF.rows());
  std::iota(all.begin(), all.end(), 0);
  std::vector<char> held = snapped, tucked_in_best(n, 0), best_faults(TF.rows(), 0);
  for (int t : faults(X, all)) best_faults[t] = 1;
  Eigen::MatrixX3d best = X;
  // What the tuck starts from: X's inside-out triangles (by the tuck's own distance), kept up to
  // date around what each cycle moves instead of searched for over every triangle.
  std::vector<int> inside_out = inside_out_on_target(X, TF, checked, target.index, target.normals, tp.on_surface);
  for (int cycle = 0; cycle < params.tuck.cycles; ++cycle) {
    const Eigen::MatrixX3d before_cycle = X;
    TuckResult tucked = tuck_behind_target(X, TF, rest, checked, skin, target.index, target.normals, tp, &inside_out);
    X = std::move(tucked.V);
    std::vector<char> freed_now(n, 0);
    for (int v : tucked.freed) held[v] = 0, freed_now[v] = 1;
    if (params.relax && !folded_triangles(X, TF, reference_normals, checked).empty())
      X = relax_folds(X, TF, rest, reference_normals, checked, skin, held, &target.index, params.relax_params).V;
    {
      const std::vector<int> changed = triangles_around(vf, differing(X, before_cycle));
      std::vector<char> is_bad(TF.rows(), 0);
      for (int t : inside_out) is_bad[t] = 1;
      for (int t : changed) is_bad[t] = 0;
      for (int t : inside_out_on_target(X, TF, checked, target.index, target.normals, tp.on_surface, changed)) is_bad[t] = 1;
      inside_out.clear();
      for (int t = 0; t < static_cast<int>(TF.rows()); ++t)
        if (is_bad[t]) inside_out.push_back(t);
    }
    // The cycle's faults where its mesh differs from the best; elsewhere they are the best's.
    const std::vector<int> unlike_best = differing(X, best);
    std::vector<char> now = best_faults;
    const std::vector<int> judged = triangles_around(vf, unlike_best);
    for (int t : judged) now[t] = 0;
    for (int t : faults(X, judged)) now[t] = 1;
    std::vector<char> in_piece(n, 0);
    for (int v : unlike_best) in_piece[v] = 1;
    for (const std::vector<int>& piece : marked_pieces(vv, in_piece)) {
      const std::vector<int> touched = triangles_around(vf, piece);
      int faults_best = 0, faults_now = 0;
      for (int t : touched) faults_best += best_faults[t], faults_now += now[t];
      if (faults_now >= faults_best) continue;
      for (int v : piece) best.row(v) = X.row(v), tucked_in_best[v] = tucked_in_best[v] || freed_now[v];
      for (int t : touched) best_faults[t] = now[t];
    }
    if (tucked.moved == 0) break;
  }
  X = std::move(best);
  return static_cast<int>(std::count(tucked_in_best.begin(), tucked_in_best.end(), 1));
}

}  // namespace

int inside_out_count(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const SkinTriangles& triangles,
                     const TargetSurface& target, double iod, const FitParams& params) {
  const double on_surface = params.inside_out_on_surface_iod * iod;
  return static_cast<int>(inside_out_on_target(X, TF, triangles.checked, target.index, target.normals, on_surface).size());
}

TuckedSkin tuck_cycles(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const Eigen::MatrixX3d& rest,
                       const SkinTriangles& triangles, const std::vector<char>& skin, const std::vector<char>& snapped,
                       const TargetSurface& target, double iod, const FitParams& params) {
  TuckedSkin out{X, inside_out_count(X, TF, triangles, target, iod, params), 0};
  if (!params.tuck.enabled || out.inside_out_before == 0) return out;
  const double on_surface = params.inside_out_on_surface_iod * iod;
  const std::vector<char>& checked = triangles.checked;
  out.tucked = tuck(out.V, TF, rest, triangles.reference_normals, checked, skin, snapped, target, iod, params,
                    [&](const Eigen::MatrixX3d& Y, const std::vector<int>& among) {
                      std::vector<char> checked_among(TF.rows(), 0);
                      for (int t : among) checked_among[t] = checked[t];
                      std::vector<int> out_faults =
                          inside_out_on_target(Y, TF, checked, target.index, target.normals, on_surface, among);
                      const std::vector<int> folded =
                          folded_triangles(Y, TF, triangles.reference_normals, checked_among, params.relax_params.min_dot);
                      out_faults.insert(out_faults.end(), folded.begin(), folded.end());
                      return out_faults;
                    });
  return out;
}

}  // namespace fx::fit
