#include "core/geometry/boundary_loops.h"

#include "core/geometry/adjacency.h"

#include <algorithm>
#include <unordered_map>

namespace fx {

namespace {
struct Edge {
  int a, b;  // directed as in its triangle
  int t, k;  // the triangle and its edge opposite corner k (a, b are corners k + 1, k + 2)
};

// Sorted list of undirected edges with their use counts and one directed instance.
std::vector<std::pair<std::uint64_t, Edge>> directed_edges(const Eigen::MatrixX3i& F) {
  std::vector<std::pair<std::uint64_t, Edge>> e;
  e.reserve(F.rows() * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, (k + 1) % 3), b = F(f, (k + 2) % 3);
      if (a == b) continue;
      const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::uint32_t(std::max(a, b));
      e.push_back({key, {a, b, static_cast<int>(f), k}});
    }
  sort_edge_entries(
      e, [](const auto& x) { return x.first; }, [](const auto& x) { return x.second.t; });
  return e;
}
}  // namespace

EdgeTopology edge_topology(const Eigen::MatrixX3i& F) {
  const auto e = directed_edges(F);
  EdgeTopology t;
  for (std::size_t i = 0; i < e.size();) {
    std::size_t j = i;
    while (j < e.size() && e[j].first == e[i].first) ++j;
    const std::size_t n = j - i;
    if (n == 1)
      ++t.boundary_edges;
    else if (n == 2)
      ++t.interior_edges;
    else
      ++t.non_manifold_edges;
    i = j;
  }
  return t;
}

std::vector<unsigned char> border_edges(const Eigen::MatrixX3i& F) {
  const auto e = directed_edges(F);
  std::vector<unsigned char> border(static_cast<std::size_t>(F.rows()), 0);
  for (std::size_t i = 0; i < e.size();) {
    std::size_t j = i;
    while (j < e.size() && e[j].first == e[i].first) ++j;
    if (j - i == 1) border[static_cast<std::size_t>(e[i].second.t)] |= static_cast<unsigned char>(1u << e[i].second.k);
    i = j;
  }
  return border;
}

std::vector<char> border_vertices(const Eigen::MatrixX3i& F, int vertex_count) {
  const std::vector<unsigned char> border = border_edges(F);
  std::vector<char> out(static_cast<std::size_t>(vertex_count), 0);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (border[static_cast<std::size_t>(t)] >> k & 1u)
        out[static_cast<std::size_t>(F(t, (k + 1) % 3))] = out[static_cast<std::size_t>(F(t, (k + 2) % 3))] = 1;
  return out;
}

std::vector<std::vector<int>> boundary_loops(const Eigen::MatrixX3i& F) {
  const auto e = directed_edges(F);
  // boundary edge a->b, keyed by a; several per vertex at bow-ties.
  std::unordered_multimap<int, int> next;
  for (std::size_t i = 0; i < e.size();) {
    std::size_t j = i;
    while (j < e.size() && e[j].first == e[i].first) ++j;
    if (j - i == 1) next.emplace(e[i].second.a, e[i].second.b);
    i = j;
  }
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
