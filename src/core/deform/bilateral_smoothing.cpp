#include "core/deform/bilateral_smoothing.h"

#include "core/geometry/adjacency.h"
#include "core/geometry/measures.h"

#include <algorithm>
#include <cmath>

namespace fx {

Eigen::MatrixX3d bilateral_normal_smoothing(const Eigen::MatrixX3d& V0, const Eigen::MatrixX3i& F,
                                            const std::vector<char>& movable, const BilateralParams& p) {
  Eigen::MatrixX3d V = V0;
  const int nv = static_cast<int>(V.rows()), nf = static_cast<int>(F.rows());
  const Adjacency vf = vertex_face_adjacency(F, nv);
  // Face neighbourhoods: faces sharing a vertex.
  std::vector<std::vector<int>> ring(nf);
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k)
      for (int g : vf[F(f, k)])
        if (g != f) ring[f].push_back(g);
    std::sort(ring[f].begin(), ring[f].end());
    ring[f].erase(std::unique(ring[f].begin(), ring[f].end()), ring[f].end());
  }
  auto centroids = [&](const Eigen::MatrixX3d& X) {
    Eigen::MatrixX3d C(nf, 3);
    for (int f = 0; f < nf; ++f) C.row(f) = (X.row(F(f, 0)) + X.row(F(f, 1)) + X.row(F(f, 2))) / 3.0;
    return C;
  };
  Eigen::MatrixX3d C = centroids(V);
  double sigma_s = p.sigma_spatial;
  if (sigma_s <= 0) {
    double sum = 0;
    long count = 0;
    for (int f = 0; f < nf; ++f)
      for (int g : ring[f]) sum += (C.row(f) - C.row(g)).norm(), ++count;
    sigma_s = count ? sum / count : 1.0;
  }
  const Eigen::VectorXd A = face_areas(V, F);
  Eigen::MatrixX3d N = face_normals(V, F);
  for (int it = 0; it < p.normal_iterations; ++it) {
    Eigen::MatrixX3d next(nf, 3);
    for (int f = 0; f < nf; ++f) {
      Eigen::RowVector3d s = Eigen::RowVector3d::Zero();
      for (int g : ring[f]) {
        const double ws = std::exp(-(C.row(f) - C.row(g)).squaredNorm() / (2 * sigma_s * sigma_s));
        const double wr = std::exp(-(N.row(f) - N.row(g)).squaredNorm() / (2 * p.sigma_range * p.sigma_range));
        s += A(g) * ws * wr * N.row(g);
      }
      s += A(f) * N.row(f);
      const double len = s.norm();
      next.row(f) = len > 0 ? Eigen::RowVector3d(s / len) : N.row(f);
    }
    N = std::move(next);
  }
  for (int it = 0; it < p.vertex_iterations; ++it) {
    C = centroids(V);
    Eigen::MatrixX3d next = V;
    for (int v = 0; v < nv; ++v) {
      if (!movable[v] || vf[v].empty()) continue;
      Eigen::RowVector3d d = Eigen::RowVector3d::Zero();
      for (int f : vf[v]) d += N.row(f) * N.row(f).dot(C.row(f) - V.row(v));
      next.row(v) += d / static_cast<double>(vf[v].size());
    }
    V = std::move(next);
  }
  return V;
}

}  // namespace fx
