#include "core/geometry/loop_subdivision.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace fx {

namespace {

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
  return lo << 32 | hi;
}

}  // namespace

Subdivision loop_subdivide(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  const auto nv = static_cast<int>(V.rows());
  const auto nf = static_cast<int>(F.rows());
  // The distinct edges, each with the corners opposite it (the first two triangles' only).
  struct Edge {
    std::uint64_t key;
    int triangle, corner;  // the triangle and its corner opposite the edge
  };
  std::vector<Edge> half(static_cast<std::size_t>(nf) * 3);
  for (int t = 0; t < nf; ++t)
    for (int k = 0; k < 3; ++k) half[3 * t + k] = {edge_key(F(t, (k + 1) % 3), F(t, (k + 2) % 3)), t, k};
  std::vector<int> order(half.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return half[a].key < half[b].key; });
  std::vector<int> edge_of(half.size());  // half-edge → distinct edge
  struct EdgeInfo {
    int a, b, uses = 0;
    std::array<int, 2> opposite{-1, -1};
  };
  std::vector<EdgeInfo> edges;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Edge& h = half[order[i]];
    if (i == 0 || h.key != half[order[i - 1]].key)
      edges.push_back({static_cast<int>(h.key >> 32), static_cast<int>(h.key & 0xffffffffu)});
    EdgeInfo& e = edges.back();
    if (e.uses < 2) e.opposite[e.uses] = F(h.triangle, h.corner);
    ++e.uses;
    edge_of[order[i]] = static_cast<int>(edges.size()) - 1;
  }
  const auto ne = static_cast<int>(edges.size());
  Subdivision out;
  out.V.resize(nv + ne, 3);
  out.origin.resize(nv + ne);
  // Old vertices: Loop's rule inside, the crease rule on creases.
  std::vector<int> valence(nv, 0), creases(nv, 0);
  std::vector<Eigen::RowVector3d> ring(nv, Eigen::RowVector3d::Zero()), crease_ring(nv, Eigen::RowVector3d::Zero());
  for (const EdgeInfo& e : edges) {
    ++valence[e.a], ++valence[e.b];
    ring[e.a] += V.row(e.b), ring[e.b] += V.row(e.a);
    if (e.uses != 2) {
      ++creases[e.a], ++creases[e.b];
      crease_ring[e.a] += V.row(e.b), crease_ring[e.b] += V.row(e.a);
    }
  }
  for (int v = 0; v < nv; ++v) {
    out.origin[v] = {v, v};
    if (creases[v] == 2) {
      out.V.row(v) = 0.75 * V.row(v) + 0.125 * crease_ring[v];
    } else if (creases[v] == 0 && valence[v] >= 3) {
      const double n = valence[v], c = 0.375 + 0.25 * std::cos(2 * std::numbers::pi / n);
      const double beta = (0.625 - c * c) / n;
      out.V.row(v) = (1 - n * beta) * V.row(v) + beta * ring[v];
    } else {
      out.V.row(v) = V.row(v);  // a corner of creases, or an isolated vertex
    }
  }
  for (int i = 0; i < ne; ++i) {
    const EdgeInfo& e = edges[i];
    out.origin[nv + i] = {e.a, e.b};
    if (e.uses == 2)
      out.V.row(nv + i) = 0.375 * (V.row(e.a) + V.row(e.b)) + 0.125 * (V.row(e.opposite[0]) + V.row(e.opposite[1]));
    else
      out.V.row(nv + i) = 0.5 * (V.row(e.a) + V.row(e.b));
  }
  out.F.resize(4 * F.rows(), 3);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const int a = F(t, 0), b = F(t, 1), c = F(t, 2);
    // Edge k is opposite corner k: bc, ca, ab.
    const auto h = static_cast<std::size_t>(3 * t);
    const int bc = nv + edge_of[h], ca = nv + edge_of[h + 1], ab = nv + edge_of[h + 2];
    out.F.row(4 * t) << a, ab, ca;
    out.F.row(4 * t + 1) << ab, b, bc;
    out.F.row(4 * t + 2) << ca, bc, c;
    out.F.row(4 * t + 3) << ab, bc, ca;
  }
  return out;
}

}  // namespace fx
