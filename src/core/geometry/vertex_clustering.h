// facexfer — vertex clustering: a coarse stand-in of a dense mesh.
#pragma once

#include <Eigen/Core>

namespace fx {

struct ClusterParams {
  //! Roughly how many triangles the result should have (the grid cell is chosen from the
  //! surface area so that a smooth surface gives about this many).
  int target_triangles = 40000;
};

struct ClusteredMesh {
  Eigen::MatrixX3d V;  //!< one vertex per occupied grid cell: the mean of its vertices
  Eigen::MatrixX3i F;  //!< triangles whose corners fell into three different cells, once each
  double cell = 0;     //!< grid cell edge length, units of the input
};

//! Rossignac & Borrel, "Multi-resolution 3D approximations for rendering complex scenes" (1993):
//! vertices are merged per cell of a uniform grid, triangles that collapse are dropped, the rest
//! keep their orientation. For renders that only a 2D detector looks at (orientation search),
//! not for geometry: thin parts (lids, lips) may merge. Linear in the mesh size. Non-finite
//! vertices and their triangles are dropped; a surface without area is returned unchanged.
//! Precondition: F indexes rows of V.
ClusteredMesh cluster_vertices(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const ClusterParams& params = {});

}  // namespace fx
