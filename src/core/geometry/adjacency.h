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

//! Sorts edge entries by `key(e)` (lower vertex << 32 | higher vertex, as the edge lists here
//! make them), then by `face(e)`, in linear time: a counting sort by the lower vertex, then each
//! vertex's few entries sorted. A global sort of a dense scan's 6M edge entries cost the cleaning
//! more than a second, several times over.
template <class Entry, class Key, class Face>
void sort_edge_entries(std::vector<Entry>& entries, Key key, Face face) {
  std::size_t buckets = 0;
  for (const Entry& e : entries) buckets = std::max<std::size_t>(buckets, (key(e) >> 32) + 1);
  std::vector<std::size_t> start(buckets + 1, 0);
  for (const Entry& e : entries) ++start[(key(e) >> 32) + 1];
  for (std::size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
  std::vector<Entry> sorted(entries.size());
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (const Entry& e : entries) sorted[fill[key(e) >> 32]++] = e;
  auto before = [&](const Entry& x, const Entry& y) { return key(x) != key(y) ? key(x) < key(y) : face(x) < face(y); };
  for (std::size_t b = 0; b < buckets; ++b)
    std::sort(sorted.begin() + static_cast<long>(start[b]), sorted.begin() + static_cast<long>(start[b + 1]), before);
  entries = std::move(sorted);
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
