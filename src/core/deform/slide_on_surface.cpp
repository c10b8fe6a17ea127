#include "core/deform/slide_on_surface.h"

#include "core/geometry/adjacency.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>

namespace fx {

namespace {

double dirichlet_energy(const Eigen::MatrixX3d& V, const Eigen::MatrixX3d& rest, const Adjacency& vv,
                        const std::vector<char>& involved) {
  double e = 0;
  for (int i = 0; i < static_cast<int>(vv.size()); ++i)
    for (int j : vv[i])
      if (j > i && (involved[i] || involved[j])) e += ((V.row(i) - rest.row(i)) - (V.row(j) - rest.row(j))).squaredNorm();
  return e;
}

// Conjugate gradients on H u = g with the preconditioner z = M⁻¹ r; empty when
// `max_iterations` do not bring the residual below tolerance · |g|.
template <class Preconditioner>
Eigen::VectorXd preconditioned_cg(const Eigen::SparseMatrix<double>& H, const Eigen::VectorXd& g,
                                  const Preconditioner& precondition, int max_iterations, double tolerance) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(g.size()), r = g, z = precondition(r), p = z;
  double rz = r.dot(z);
  const double stop = tolerance * g.norm();
  if (g.norm() == 0) return u;
  for (int k = 0; k < max_iterations; ++k) {
    const Eigen::VectorXd Hp = H * p;
    const double alpha = rz / p.dot(Hp);
    u += alpha * p;
    r -= alpha * Hp;
    if (r.norm() <= stop) return u;
    z = precondition(r);
    const double next = r.dot(z);
    p = z + (next / rz) * p;
    rz = next;
  }
  return {};
}

}  // namespace

SlideResult slide_on_surface(const Eigen::MatrixX3d& V0, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                             const std::vector<char>& on_surface, const SurfaceIndex& target, const SlideParams& params) {
  SlideResult r;
  r.V = V0;
  const int n = static_cast<int>(V0.rows());
  const Adjacency vv = vertex_vertex_adjacency(F, n);
  std::vector<int> index(n, -1);
  int unknowns = 0;
  for (int v = 0; v < n; ++v)
    if (on_surface[v] && !vv[v].empty()) index[v] = unknowns++;
  r.energy_before = r.energy_after = dirichlet_energy(r.V, rest, vv, on_surface);
  r.triangle.assign(n, -1);
  if (unknowns == 0) return r;
  double mean_edge = 0;
  int edges = 0;
  for (int i = 0; i < n; ++i)
    if (index[i] >= 0)
      for (int j : vv[i]) mean_edge += (rest.row(i) - rest.row(j)).norm(), ++edges;
  mean_edge /= std::max(edges, 1);
  const Eigen::MatrixX3d& TV = target.V();
  const Eigen::MatrixX3i& TF = target.F();
  std::vector<Eigen::Matrix<double, 3, 2>> tangent(unknowns);
  std::vector<int> on_triangle(unknowns, -1);  // each vertex's last closest triangle: the search's hint
  std::vector<Eigen::Triplet<double>> T;
  Eigen::VectorXd g(2 * unknowns);
  // Preconditioner: the scalar graph Laplacian of the movable vertices (+ damping), factorised
  // once. A tangent-plane residual is lifted to 3D through the frames, solved per coordinate and
  // brought back: exact when the frames agree, close on a smooth surface.
  for (int i = 0; i < n; ++i) {
    if (index[i] < 0) continue;
    T.emplace_back(index[i], index[i], static_cast<double>(vv[i].size()) + params.damping);
    for (int j : vv[i])
      if (index[j] >= 0) T.emplace_back(index[i], index[j], -1.0);
  }
  Eigen::SparseMatrix<double> L(unknowns, unknowns);
  L.setFromTriplets(T.begin(), T.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> scalar(L);
  Eigen::MatrixX3d lifted(unknowns, 3);
  auto precondition = [&](const Eigen::VectorXd& residual) {
    for (int a = 0; a < unknowns; ++a) lifted.row(a) = (tangent[a] * residual.segment<2>(2 * a)).transpose();
    const Eigen::MatrixX3d x = scalar.solve(lifted);
    Eigen::VectorXd z(residual.size());
    for (int a = 0; a < unknowns; ++a) z.segment<2>(2 * a) = tangent[a].transpose() * x.row(a).transpose();
    return z;
  };
  for (int round = 0; round < params.rounds; ++round) {
    // Tangent frames from the target triangle under each vertex.
    for (int v = 0; v < n; ++v) {
      if (index[v] < 0) continue;
      const ClosestPoint c = target.closest(r.V.row(v).transpose(), on_triangle[index[v]]);
      on_triangle[index[v]] = c.triangle;
      r.V.row(v) = c.point.transpose();
      Eigen::Vector3d nrm = Eigen::Vector3d::UnitZ();
      if (c.triangle >= 0) {
        const Eigen::Vector3d a = TV.row(TF(c.triangle, 0)), b = TV.row(TF(c.triangle, 1)), cc = TV.row(TF(c.triangle, 2));
        const Eigen::Vector3d m = (b - a).cross(cc - a);
        if (m.norm() > 0) nrm = m.normalized();
      }
      const Eigen::Vector3d t1 = nrm.unitOrthogonal(), t2 = nrm.cross(t1);
      tangent[index[v]].col(0) = t1;
      tangent[index[v]].col(1) = t2;
    }
    // Normal equations of Σ_edges |e_ij + T_i u_i − T_j u_j|² + damping Σ |u_i|², with
    // e_ij = d_i − d_j the current displacement difference.
    T.clear();
    g.setZero();
    std::vector<double> degree(unknowns, 0.0);
    for (int i = 0; i < n; ++i) {
      if (index[i] < 0) continue;
      const int a = index[i];
      const Eigen::Matrix<double, 3, 2>& Ti = tangent[a];
      for (int j : vv[i]) {
        const Eigen::Vector3d e = ((r.V.row(i) - rest.row(i)) - (r.V.row(j) - rest.row(j))).transpose();
        degree[a] += 1.0;
        g.segment<2>(2 * a) -= Ti.transpose() * e;
        if (index[j] >= 0) {
          const Eigen::Matrix2d off = -Ti.transpose() * tangent[index[j]];
          for (int p = 0; p < 2; ++p)
            for (int q = 0; q < 2; ++q) T.emplace_back(2 * a + p, 2 * index[j] + q, off(p, q));
        }
      }
    }
    for (int a = 0; a < unknowns; ++a)
      for (int p = 0; p < 2; ++p) T.emplace_back(2 * a + p, 2 * a + p, degree[a] + params.damping);
    Eigen::SparseMatrix<double> H(2 * unknowns, 2 * unknowns);
    H.setFromTriplets(T.begin(), T.end());
    Eigen::VectorXd u = preconditioned_cg(H, g, precondition, params.cg_iterations, params.cg_tolerance);
    if (u.size() == 0) {  // not converged: solve directly
      const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> direct(H);
      if (direct.info() != Eigen::Success) break;
      u = direct.solve(g);
    }
    double step = 0;
    for (int v = 0; v < n; ++v) {
      if (index[v] < 0) continue;
      r.V.row(v) += (tangent[index[v]] * u.segment<2>(2 * index[v])).transpose();
      step += u.segment<2>(2 * index[v]).norm();
    }
    r.rounds = round + 1;
    r.last_step = step / unknowns;
    if (r.last_step < params.step_tolerance * mean_edge) break;
  }
  for (int v = 0; v < n; ++v)
    if (index[v] >= 0) {
      const ClosestPoint c = target.closest(r.V.row(v).transpose(), on_triangle[index[v]]);
      r.V.row(v) = c.point.transpose();
      r.triangle[v] = c.triangle;
    }
  r.energy_after = dirichlet_energy(r.V, rest, vv, on_surface);
  return r;
}

}  // namespace fx
