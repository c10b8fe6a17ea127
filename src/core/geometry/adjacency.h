// facexfer — vertex adjacency in compressed (CSR) form.
#pragma once

#include <Eigen/Core>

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
