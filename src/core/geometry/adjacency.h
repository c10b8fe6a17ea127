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
  std::span<const int> operator[](int v) const {
    return {indices.data() + offsets[v], indices.data() + offsets[v + 1]};
  }
  int size() const { return static_cast<int>(offsets.size()) - 1; }
};

//! For each of `vertex_count` vertices, the triangles that use it (ascending).
Adjacency vertex_face_adjacency(const Eigen::MatrixX3i& F, int vertex_count);

//! For each vertex, its distinct edge neighbours (ascending).
Adjacency vertex_vertex_adjacency(const Eigen::MatrixX3i& F, int vertex_count);

}  // namespace fx
