// facexfer — boundary edges and loops of a triangle mesh.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fx {

struct EdgeTopology {
  int boundary_edges = 0;      //!< edges used by exactly one triangle
  int non_manifold_edges = 0;  //!< edges used by three or more triangles
  int interior_edges = 0;      //!< edges used by exactly two triangles
};

//! Counts the distinct edges of F by how many triangles share them (orientation ignored; edges
//! of a triangle that repeats a vertex are skipped).
EdgeTopology edge_topology(const Eigen::MatrixX3i& F);

//! Per triangle of F: bit k set when its edge opposite corner k (bc, ca, ab for k = 0, 1, 2) is a
//! border edge (used by this triangle alone; degenerate edges are no border).
std::vector<unsigned char> border_edges(const Eigen::MatrixX3i& F);

//! Per vertex (vertex_count of them): on a border edge (border_edges).
std::vector<char> border_vertices(const Eigen::MatrixX3i& F, int vertex_count);
//! The same from F's border edges as border_edges gave them (one flag byte per triangle), for a
//! caller that has them already.
std::vector<char> border_vertices(const Eigen::MatrixX3i& F, int vertex_count, const std::vector<unsigned char>& border);

//! Loops of boundary edges (edges used by one triangle), each a vertex sequence following the
//! triangles' orientation, each boundary edge used once; longest loop first. Where a vertex
//! starts several boundary edges (bow-tie) the walk takes any of them, so such a vertex may
//! appear twice in one loop; a chain that does not close is returned as far as it goes.
std::vector<std::vector<int>> boundary_loops(const Eigen::MatrixX3i& F);

}  // namespace fx
