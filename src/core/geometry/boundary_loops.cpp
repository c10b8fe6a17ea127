#include "core/geometry/boundary_loops.h"

#include "core/geometry/adjacency.h"

#include <algorithm>
#include <unordered_map>

namespace fx {

EdgeTopology edge_topology(const Eigen::MatrixX3i& F) {
  EdgeTopology t;
  for_each_edge(F, [&](int, int, std::span<const EdgeUse> uses) {
    if (uses.size() == 1)
      ++t.boundary_edges;
    else if (uses.size() == 2)
      ++t.interior_edges;
    else
      ++t.non_manifold_edges;
  });
  return t;
}

std::vector<unsigned char> border_edges(const Eigen::MatrixX3i& F) {
  std::vector<unsigned char> border(static_cast<std::size_t>(F.rows()), 0);
  for_each_edge(F, [&](int, int, std::span<const EdgeUse> uses) {
    if (uses.size() == 1) border[static_cast<std::size_t>(uses[0].face)] |= static_cast<unsigned char>(1u << uses[0].corner);
  });
  return border;
}

std::vector<char> border_vertices(const Eigen::MatrixX3i& F, int vertex_count) {
  return border_vertices(F, vertex_count, border_edges(F));
}

std::vector<char> border_vertices(const Eigen::MatrixX3i& F, int vertex_count, const std::vector<unsigned char>& border) {
  std::vector<char> out(static_cast<std::size_t>(vertex_count), 0);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (border[static_cast<std::size_t>(t)] >> k & 1u)
        out[static_cast<std::size_t>(F(t, (k + 1) % 3))] = out[static_cast<std::size_t>(F(t, (k + 2) % 3))] = 1;
  return out;
}

std::vector<std::vector<int>> boundary_loops(const Eigen::MatrixX3i& F) {
  // boundary edge a->b, keyed by a; several per vertex at bow-ties.
  std::unordered_multimap<int, int> next;
  for_each_edge(F, [&](int, int, std::span<const EdgeUse> uses) {
    if (uses.size() == 1) next.emplace(uses[0].from, uses[0].to);
  });
  std::vector<int> starts;
  for (const auto& [a, b] : next) starts.push_back(a);
  std::sort(starts.begin(), starts.end());
  std::vector<std::vector<int>> loops;
  for (int s : starts) {
    if (next.find(s) == next.end()) continue;
    std::vector<int> loop;
    int v = s;
    for (;;) {
      auto it = next.find(v);
      if (it == next.end()) break;  // open chain at a non-manifold spot: keep what we have
      loop.push_back(v);
      const int w = it->second;
      next.erase(it);
      v = w;
      if (v == s) break;
    }
    if (!loop.empty()) loops.push_back(std::move(loop));
  }
  std::stable_sort(loops.begin(), loops.end(), [](const auto& x, const auto& y) { return x.size() > y.size(); });
  return loops;
}

}  // namespace fx
