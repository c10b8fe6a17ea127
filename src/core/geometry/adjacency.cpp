#include "core/geometry/adjacency.h"

#include <algorithm>
#include <cstdint>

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
  // Counting sort by the first vertex (linear), then each short list sorted and deduplicated.
  std::vector<int> count(vertex_count + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a == b) continue;
      ++count[a + 1];
      ++count[b + 1];
    }
  for (int v = 0; v < vertex_count; ++v) count[v + 1] += count[v];
  std::vector<int> all(count.back());
  std::vector<int> fill(count.begin(), count.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a == b) continue;
      all[fill[a]++] = b;
      all[fill[b]++] = a;
    }
  Adjacency adj;
  adj.offsets.assign(vertex_count + 1, 0);
  adj.indices.reserve(all.size() / 2 + 1);
  for (int v = 0; v < vertex_count; ++v) {
    const auto begin = all.begin() + count[v], end = all.begin() + count[v + 1];
    std::sort(begin, end);
    adj.indices.insert(adj.indices.end(), begin, std::unique(begin, end));
    adj.offsets[v + 1] = static_cast<int>(adj.indices.size());
  }
  return adj;
}

std::vector<ManifoldEdge> manifold_edges(const Eigen::MatrixX3i& F) {
  std::vector<ManifoldEdge> out;
  for_each_edge(F, [&](int, int, std::span<const EdgeUse> uses) {
    if (uses.size() == 2)
      out.push_back({uses[0].face, uses[1].face, (uses[0].from < uses[0].to) == (uses[1].from < uses[1].to)});
  });
  return out;
}

std::vector<std::vector<int>> marked_pieces(const Adjacency& adjacency, const std::vector<char>& marked) {
  const int n = adjacency.size();
  std::vector<std::vector<int>> pieces;
  std::vector<char> seen(n, 0);
  for (int seed = 0; seed < n; ++seed) {
    if (seen[seed] || !marked[seed]) continue;
    std::vector<int>& piece = pieces.emplace_back(1, seed);
    seen[seed] = 1;
    grow_rings(adjacency, {seed}, n, [&](int w) {
      if (seen[w] || !marked[w]) return false;
      seen[w] = 1;
      piece.push_back(w);
      return true;
    });
  }
  return pieces;
}

}  // namespace fx
