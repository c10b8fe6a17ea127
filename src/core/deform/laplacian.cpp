#include "core/deform/laplacian.h"

#include "core/geometry/adjacency.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace fx {

Eigen::MatrixX3d harmonic_fill(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& values, const std::vector<char>& known) {
  return laplacian_edit(F, values, known, Eigen::MatrixX3d::Zero(values.rows(), 3));
}

Eigen::MatrixX3d laplacian_edit(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& values, const std::vector<char>& known,
                                const Eigen::MatrixX3d& rest) {
  const int n = static_cast<int>(values.rows());
  const Adjacency adj = vertex_vertex_adjacency(F, n);
  std::vector<int> index(n, -1);
  int u = 0;
  for (int v = 0; v < n; ++v)
    if (!known[v]) index[v] = u++;
  Eigen::MatrixX3d out = values;
  if (u == 0) return out;
  // For each unknown v: deg(v) x_v − Σ_{unknown nb} x_nb = Σ_{known nb} x_nb + deg(v) δ_v, with
  // δ_v = rest_v − mean(rest_nb) its Laplacian coordinate in the rest shape.
  std::vector<Eigen::Triplet<double>> T;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(u, 3);
  for (int v = 0; v < n; ++v) {
    if (known[v]) continue;
    const int i = index[v];
    const auto nb = adj[v];
    T.emplace_back(i, i, static_cast<double>(nb.size()) + 1e-8);
    rhs.row(i) += static_cast<double>(nb.size()) * rest.row(v);
    for (int w : nb) rhs.row(i) -= rest.row(w);
    for (int w : nb) {
      if (known[w])
        rhs.row(i) += values.row(w);
      else
        T.emplace_back(i, index[w], -1.0);
    }
  }
  Eigen::SparseMatrix<double> A(u, u);
  A.setFromTriplets(T.begin(), T.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  const Eigen::MatrixXd x = solver.solve(rhs);
  for (int v = 0; v < n; ++v)
    if (!known[v]) out.row(v) = x.row(index[v]);
  return out;
}

Eigen::MatrixX3d move_and_rebuild(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& values, const Eigen::MatrixX3d& rest,
                                  const std::vector<std::pair<int, Eigen::Vector3d>>& goals, const std::vector<char>& skin,
                                  const std::vector<char>& absent, int rings, std::vector<int>& moved) {
  const int n = static_cast<int>(values.rows());
  Eigen::MatrixX3d out = values;
  std::vector<char> known(n, 1), goal(n, 0);
  std::vector<int> front;
  moved.clear();
  for (const auto& [v, p] : goals) {
    out.row(v) = p.transpose();
    if (!goal[v]) goal[v] = 1, front.push_back(v), moved.push_back(v);
  }
  if (front.empty()) return out;
  grow_rings(vertex_vertex_adjacency(F, n), front, rings, [&](int w) {
    if (goal[w] || !known[w] || !skin[w]) return false;
    known[w] = 0;
    moved.push_back(w);
    return true;
  });
  for (int v = 0; v < n; ++v)
    if (absent[v]) known[v] = 0;
  return laplacian_edit(F, out, known, rest);
}

}  // namespace fx
