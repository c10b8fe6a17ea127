#include "core/geometry/adjacency.h"

#include <algorithm>

namespace fx {

Adjacency vertex_face_adjacency(const Eigen::MatrixX3i& F, int vertex_count) {
  Adjacency a;
  a.offsets.assign(vertex_count + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++a.offsets[F(f, k) + 1];
  for (int v = 0; v < vertex_count; ++v) a.offsets[v + 1] += a.offsets[v];
  a.indices.resize(a.offsets.back());
  std::vector<int> fill(a.offsets.begin(), a.offsets.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      // A triangle that repeats a vertex is listed once for it.
      if (fill[v] > a.offsets[v] && a.indices[fill[v] - 1] == f) continue;
      a.indices[fill[v]++] = static_cast<int>(f);
    }
  // Compact away the slots left by repeated vertices.
  std::vector<int> offsets(vertex_count + 1, 0);
  std::size_t w = 0;
  for (int v = 0; v < vertex_count; ++v) {
    for (int i = a.offsets[v]; i < fill[v]; ++i) a.indices[w++] = a.indices[i];
    offsets[v + 1] = static_cast<int>(w);
  }
  a.indices.resize(w);
  a.offsets = std::move(offsets);
  return a;
}

Adjacency vertex_vertex_adjacency(const Eigen::MatrixX3i& F, int vertex_count) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(F.rows() * 6);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a == b) continue;
      edges.emplace_back(a, b);
      edges.emplace_back(b, a);
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  Adjacency adj;
  adj.offsets.assign(vertex_count + 1, 0);
  adj.indices.reserve(edges.size());
  for (const auto& [a, b] : edges) {
    ++adj.offsets[a + 1];
    adj.indices.push_back(b);
  }
  for (int v = 0; v < vertex_count; ++v) adj.offsets[v + 1] += adj.offsets[v];
  return adj;
}

}  // namespace fx
