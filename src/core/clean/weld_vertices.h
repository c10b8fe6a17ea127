// facexfer — merge coincident vertices (turns polygon soup into a connected mesh).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fx {

struct WeldParams {
  //! Vertices closer than this fraction of the bounding-box diagonal are merged. 1e-6 is far
  //! below any real edge (0.4 µm on a 40 cm head) yet absorbs the rounding of 6-decimal exports.
  double relative_tolerance = 1e-6;
};

struct WeldResult {
  Eigen::MatrixX3d V;           //!< welded positions (each the position of its lowest old id)
  std::vector<int> old_to_new;  //!< #V_in map into the welded vertices
  std::vector<int> new_to_old;  //!< representative (lowest) old id of each welded vertex
  int merged = 0;               //!< input vertices that were merged into another one
  double tolerance = 0;         //!< absolute tolerance used, in mesh units
};

//! Merges every pair of vertices within the tolerance (distance ≤ relative_tolerance × the
//! diagonal of V's bounding box, finite rows), transitively. Returns the welded positions and the
//! maps both ways. Order is kept: welded vertex ids follow their lowest input id, so a mesh
//! without duplicates maps to itself. Non-finite vertices are never merged. Throws nothing.
WeldResult weld_vertices(const Eigen::MatrixX3d& V, const WeldParams& params = {});

}  // namespace fx
