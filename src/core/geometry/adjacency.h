// facexfer — vertex adjacency in compressed (CSR) form.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

namespace fx {

//! Lists per vertex: entries of vertex v are indices[offsets[v] .. offsets[v+1]).
struct Adjacency {
  std::vector<int> offsets{0};
  std::vector<int> indices;
  std::span<const int> operator[](int v) const { return {indices.data() + offsets[v], indices.data() + offsets[v + 1]}; }
  int size() const { return static_cast<int>(offsets.size()) - 1; }
};

//! For each of `vertex_count` vertices, the triangles of F that use it (ascending; a triangle
//! that repeats the vertex is listed once). Precondition: F's indices lie in [0, vertex_count).
Adjacency vertex_face_adjacency(const Eigen::MatrixX3i& F, int vertex_count);

//! For each of `vertex_count` vertices, its distinct edge neighbours in F (ascending, never the
//! vertex itself). Precondition: F's indices lie in [0, vertex_count).
Adjacency vertex_vertex_adjacency(const Eigen::MatrixX3i& F, int vertex_count);

//! One use of an undirected edge: triangle `face` runs along it from `from` to `to`, the edge
//! opposite its corner `corner`.
struct EdgeUse {
  int face, corner, from, to;
};

//! Calls visit(lo, hi, uses) for every edge {lo < hi} of F, in ascending (lo, hi), with its uses
//! in ascending (face, corner); degenerate edges (a == b) are skipped. Linear in F: each vertex's
//! triangles (vertex_face_adjacency) hold its edges, so no global sort of the 3·#F half-edges is
//! needed (on a 2M-triangle scan the sort took 0.7 s a call, and cleaning, fit and review call it
//! several times).
template <class Visit>
void for_each_edge(const Eigen::MatrixX3i& F, Visit visit) {
  const int n = F.rows() > 0 ? F.maxCoeff() + 1 : 0;
  const Adjacency faces = vertex_face_adjacency(F, n);
  std::vector<std::pair<int, EdgeUse>> local;  // (hi, use)
  std::vector<EdgeUse> uses;
  for (int lo = 0; lo < n; ++lo) {
    local.clear();
    for (const int f : faces[lo])
      for (int k = 0; k < 3; ++k) {
        const int a = F(f, (k + 1) % 3), b = F(f, (k + 2) % 3);
        if (a != b && std::min(a, b) == lo) local.push_back({std::max(a, b), EdgeUse{f, k, a, b}});
      }
    std::sort(local.begin(), local.end(), [](const auto& x, const auto& y) {
      return x.first != y.first
                 ? x.first < y.first
                 : (x.second.face != y.second.face ? x.second.face < y.second.face : x.second.corner < y.second.corner);
    });
    for (std::size_t i = 0; i < local.size();) {
      std::size_t j = i;
      uses.clear();
      while (j < local.size() && local[j].first == local[i].first) uses.push_back(local[j++].second);
      visit(lo, local[i].first, std::span<const EdgeUse>(uses));
      i = j;
    }
  }
}

//! An edge that exactly two triangles use: `t` and `u` (t < u), and whether both run along it in
//! the same direction — consistently wound neighbours run along their shared edge in opposite
//! directions.
struct ManifoldEdge {
  int t = -1, u = -1;
  bool same_direction = false;
};

//! Every manifold edge of F, ordered by their vertex pair. Edges of a single triangle (borders)
//! or of three or more (non-manifold) are left out; so are degenerate edges (a == b).
std::vector<ManifoldEdge> manifold_edges(const Eigen::MatrixX3i& F);

//! Breadth-first growth by `rings` rings around `front` (the k-ring of a vertex set): every
//! neighbour w of the current front for which `join(w)` returns true — it records and marks w,
//! and refuses vertices already marked or not wanted — forms the next front, in order.
template <class Join>
void grow_rings(const Adjacency& adjacency, std::vector<int> front, int rings, Join&& join) {
  std::vector<int> next;
  for (int ring = 0; ring < rings && !front.empty(); ++ring) {
    next.clear();
    for (int v : front)
      for (int w : adjacency[v])
        if (join(w)) next.push_back(w);
    std::swap(front, next);
  }
}

//! The connected pieces of the vertices with marked[v] (joined by `adjacency`'s edges between
//! marked vertices): each piece's vertices in breadth-first order from its lowest id, the pieces
//! in order of their lowest ids. Precondition: `marked` has adjacency.size() entries.
std::vector<std::vector<int>> marked_pieces(const Adjacency& adjacency, const std::vector<char>& marked);

}  // namespace fx
