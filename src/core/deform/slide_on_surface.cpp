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

using Frame = Eigen::Matrix<double, 3, 2>;  // a tangent plane's two unit axes

// The sliding vertices (on the surface, with neighbours) numbered 0..count-1, their tangent
// frames and their last closest target triangles (hints for the next query).
struct Sliders {
  std::vector<int> index;  // per mesh vertex: its slider number, or -1
  int count = 0;
  std::vector<Frame> tangent;
  std::vector<int> on_triangle;
  Sliders(const std::vector<char>& on_surface, const Adjacency& vv) : index(on_surface.size(), -1) {
    for (std::size_t v = 0; v < on_surface.size(); ++v)
      if (on_surface[v] && !vv[static_cast<int>(v)].empty()) index[v] = count++;
    tangent.resize(count);
    on_triangle.assign(count, -1);
  }
};

double mean_rest_edge(const Eigen::MatrixX3d& rest, const Adjacency& vv, const Sliders& s) {
  double sum = 0;
  int edges = 0;
  for (int i = 0; i < vv.size(); ++i)
    if (s.index[i] >= 0)
      for (int j : vv[i]) sum += (rest.row(i) - rest.row(j)).norm(), ++edges;
  return sum / std::max(edges, 1);
}

// Preconditioner: the scalar graph Laplacian of the sliders (+ damping), factorised once. A
// tangent-plane residual is lifted to 3D through the frames, solved per coordinate and brought
// back: exact when the frames agree, close on a smooth surface.
class LaplacianPreconditioner {
public:
  LaplacianPreconditioner(const Adjacency& vv, const Sliders& s, double damping) : s_(s), lifted_(s.count, 3) {
    std::vector<Eigen::Triplet<double>> T;
    for (int i = 0; i < vv.size(); ++i) {
      if (s.index[i] < 0) continue;
      T.emplace_back(s.index[i], s.index[i], static_cast<double>(vv[i].size()) + damping);
      for (int j : vv[i])
        if (s.index[j] >= 0) T.emplace_back(s.index[i], s.index[j], -1.0);
    }
    Eigen::SparseMatrix<double> L(s.count, s.count);
    L.setFromTriplets(T.begin(), T.end());
    scalar_.compute(L);
  }
  Eigen::VectorXd operator()(const Eigen::VectorXd& residual) const {
    for (Eigen::Index a = 0; a < s_.count; ++a) lifted_.row(a) = (s_.tangent[a] * residual.segment<2>(2 * a)).transpose();
    const Eigen::MatrixX3d x = scalar_.solve(lifted_);
    Eigen::VectorXd z(residual.size());
    for (Eigen::Index a = 0; a < s_.count; ++a) z.segment<2>(2 * a) = s_.tangent[a].transpose() * x.row(a).transpose();
    return z;
  }

private:
  const Sliders& s_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> scalar_;
  mutable Eigen::MatrixX3d lifted_;
};

// Every slider back onto the target, with the tangent frame of the triangle under it.
void project_and_frame(Eigen::MatrixX3d& V, const SurfaceIndex& target, Sliders& s) {
  const Eigen::MatrixX3d& TV = target.V();
  const Eigen::MatrixX3i& TF = target.F();
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const int a = s.index[v];
    if (a < 0) continue;
    const ClosestPoint c = target.closest(V.row(v).transpose(), s.on_triangle[a]);
    s.on_triangle[a] = c.triangle;
    V.row(v) = c.point.transpose();
    Eigen::Vector3d nrm = Eigen::Vector3d::UnitZ();
    if (c.triangle >= 0) {
      const Eigen::Vector3d p = TV.row(TF(c.triangle, 0)), q = TV.row(TF(c.triangle, 1)), r = TV.row(TF(c.triangle, 2));
      const Eigen::Vector3d m = (q - p).cross(r - p);
      if (m.norm() > 0) nrm = m.normalized();
    }
    const Eigen::Vector3d t1 = nrm.unitOrthogonal(), t2 = nrm.cross(t1);
    s.tangent[a].col(0) = t1;
    s.tangent[a].col(1) = t2;
  }
}

// Normal equations H u = g of Σ_edges |e_ij + T_i u_i − T_j u_j|² + damping Σ |u_i|², with
// e_ij = d_i − d_j the current displacement difference.
void assemble(const Eigen::MatrixX3d& V, const Eigen::MatrixX3d& rest, const Adjacency& vv, const Sliders& s, double damping,
              Eigen::SparseMatrix<double>& H, Eigen::VectorXd& g) {
  std::vector<Eigen::Triplet<double>> T;
  g.setZero(2 * static_cast<Eigen::Index>(s.count));
  std::vector<double> degree(s.count, 0.0);
  for (int i = 0; i < vv.size(); ++i) {
    const Eigen::Index a = s.index[i];
    if (a < 0) continue;
    const Frame& Ti = s.tangent[a];
    for (int j : vv[i]) {
      const Eigen::Vector3d e = ((V.row(i) - rest.row(i)) - (V.row(j) - rest.row(j))).transpose();
      degree[a] += 1.0;
      g.segment<2>(2 * a) -= Ti.transpose() * e;
      if (s.index[j] >= 0) {
        const Eigen::Matrix2d off = -Ti.transpose() * s.tangent[s.index[j]];
        for (int p = 0; p < 2; ++p)
          for (int q = 0; q < 2; ++q) T.emplace_back(2 * a + p, 2 * s.index[j] + q, off(p, q));
      }
    }
  }
  for (int a = 0; a < s.count; ++a)
    for (int p = 0; p < 2; ++p) T.emplace_back(2 * a + p, 2 * a + p, degree[a] + damping);
  H.resize(2 * static_cast<Eigen::Index>(s.count), 2 * static_cast<Eigen::Index>(s.count));
  H.setFromTriplets(T.begin(), T.end());
}

// The round's step: conjugate gradients, or a direct solve when they do not converge; empty
// when that fails too.
Eigen::VectorXd solve_step(const Eigen::SparseMatrix<double>& H, const Eigen::VectorXd& g,
                           const LaplacianPreconditioner& precondition, const SlideParams& params) {
  Eigen::VectorXd u = preconditioned_cg(H, g, precondition, params.cg_iterations, params.cg_tolerance);
  if (u.size() > 0) return u;
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> direct(H);
  if (direct.info() != Eigen::Success) return {};
  return direct.solve(g);
}

}  // namespace

SlideResult slide_on_surface(const Eigen::MatrixX3d& V0, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                             const std::vector<char>& on_surface, const SurfaceIndex& target, const SlideParams& params) {
  SlideResult r;
  r.V = V0;
  const int n = static_cast<int>(V0.rows());
  const Adjacency vv = vertex_vertex_adjacency(F, n);
  Sliders s(on_surface, vv);
  r.energy_before = r.energy_after = dirichlet_energy(r.V, rest, vv, on_surface);
  r.triangle.assign(n, -1);
  if (s.count == 0) return r;
  const double mean_edge = mean_rest_edge(rest, vv, s);
  const LaplacianPreconditioner precondition(vv, s, params.damping);
  Eigen::SparseMatrix<double> H;
  Eigen::VectorXd g;
  for (int round = 0; round < params.rounds; ++round) {
    project_and_frame(r.V, target, s);
    assemble(r.V, rest, vv, s, params.damping, H, g);
    const Eigen::VectorXd u = solve_step(H, g, precondition, params);
    if (u.size() == 0) break;
    double step = 0;
    for (int v = 0; v < n; ++v) {
      if (s.index[v] < 0) continue;
      const Eigen::Index a = s.index[v];
      r.V.row(v) += (s.tangent[a] * u.segment<2>(2 * a)).transpose();
      step += u.segment<2>(2 * a).norm();
    }
    r.rounds = round + 1;
    r.last_step = step / s.count;
    if (r.last_step < params.step_tolerance * mean_edge) break;
  }
  for (int v = 0; v < n; ++v)
    if (s.index[v] >= 0) {
      const ClosestPoint c = target.closest(r.V.row(v).transpose(), s.on_triangle[s.index[v]]);
      r.V.row(v) = c.point.transpose();
      r.triangle[v] = c.triangle;
    }
  r.energy_after = dirichlet_energy(r.V, rest, vv, on_surface);
  return r;
}

}  // namespace fx
