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

}  // namespace fx
