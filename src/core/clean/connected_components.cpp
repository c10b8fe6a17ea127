#include "core/clean/connected_components.h"

#include "core/geometry/adjacency.h"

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
    // An edge with exactly two triangles joins them.
    UnionFind uf(nf);
    for (const ManifoldEdge& e : manifold_edges(F)) uf.unite(e.t, e.u);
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
