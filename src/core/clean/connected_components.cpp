#include "core/clean/connected_components.h"

#include <algorithm>
#include <numeric>

namespace fx {

namespace {
struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};
}  // namespace

Components connected_components(const Eigen::MatrixX3i& F, int vertex_count, Connectivity connectivity) {
  const int nf = static_cast<int>(F.rows());
  Components c;
  c.face_component.resize(nf);
  c.vertex_component.assign(vertex_count, -1);
  std::vector<int> root_of_face(nf);
  if (connectivity == Connectivity::SharedVertex) {
    UnionFind uf(vertex_count);
    for (int f = 0; f < nf; ++f) uf.unite(F(f, 0), F(f, 1)), uf.unite(F(f, 0), F(f, 2));
    for (int f = 0; f < nf; ++f) root_of_face[f] = uf.find(F(f, 0));
  } else {
    // Sort undirected edges; an edge with exactly two triangles joins them.
    std::vector<std::pair<std::uint64_t, int>> edges;
    edges.reserve(static_cast<std::size_t>(nf) * 3);
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = F(f, k), b = F(f, (k + 1) % 3);
        if (a == b) continue;
        edges.emplace_back((std::uint64_t(std::min(a, b)) << 32) | std::uint32_t(std::max(a, b)), f);
      }
    std::sort(edges.begin(), edges.end());
    UnionFind uf(nf);
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i;
      while (j < edges.size() && edges[j].first == edges[i].first) ++j;
      if (j - i == 2) uf.unite(edges[i].second, edges[i + 1].second);
      i = j;
    }
    for (int f = 0; f < nf; ++f) root_of_face[f] = uf.find(f);
  }
  std::vector<int> id(std::max(vertex_count, nf), -1);
  for (int f = 0; f < nf; ++f) {
    int& cid = id[root_of_face[f]];
    if (cid < 0) cid = c.count++;
    c.face_component[f] = cid;
    for (int k = 0; k < 3; ++k)
      if (c.vertex_component[F(f, k)] < 0) c.vertex_component[F(f, k)] = cid;
  }
  return c;
}

}  // namespace fx
