// facexfer — boundary edges and loops of a triangle mesh.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fx {

struct EdgeTopology {
  int boundary_edges = 0;     //!< edges used by exactly one triangle
  int non_manifold_edges = 0; //!< edges used by three or more triangles
  int interior_edges = 0;     //!< edges used by exactly two triangles
};

//! Counts edges by how many triangles share them (orientation ignored).
EdgeTopology edge_topology(const Eigen::MatrixX3i& F);

//! Closed loops of boundary edges, each a vertex sequence following the triangles' orientation
//! (each boundary edge used once). Where a vertex joins several boundary edges (bow-tie), loops
//! are split at it. Longest loop first.
std::vector<std::vector<int>> boundary_loops(const Eigen::MatrixX3i& F);

}  // namespace fx
