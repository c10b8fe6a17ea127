// facexfer — consistent, outward winding of every piece of a mesh.
#pragma once

#include "core/clean/connected_components.h"

#include <Eigen/Core>

#include <vector>

namespace fx {

struct OrientParams {
  //! Open pieces: the side of the surface more of whose rays escape is outside. Triangle
  //! centroids sampled per piece (spread evenly over its triangles) and rays per sample (half on
  //! each side of the triangle).
  int samples = 64;
  int directions = 64;
  //! Threads that build the hierarchy the rays are cast against (the same one for any count).
  int threads = 1;
};

struct OrientResult {
  //! Per triangle of F: 1 when its winding is to be reversed (reverse_triangles in core/mesh.h),
  //! for its piece to be wound consistently and outward.
  std::vector<char> turned;
  //! Triangles turned to agree with their neighbours across manifold edges (a piece whose
  //! triangles disagree: half of a soup turned, a bad export); the smaller part of each piece is
  //! turned.
  int turned_for_consistency = 0;
  //! Triangles of pieces turned outward as a whole (a piece wound inward, as some scanners export).
  int turned_outward = 0;
  int pieces_turned_outward = 0;
  //! Manifold edges whose two triangles still disagree (a non-orientable piece, e.g. a Möbius
  //! strip): 0 for any real head.
  int inconsistent_edges = 0;
};

//! Winds every piece of `components` (ids per triangle of F) consistently across its manifold
//! edges — each triangle like its neighbours, turning the smaller part — and then outward: a
//! closed piece by the sign of its volume, an open one by which side of it more rays escape from
//! (cast against every triangle of F). Only the pieces with `orient[c]` are touched (e.g. those
//! cleaning keeps). Preconditions: F indexes rows of V; `components` was computed from F.
OrientResult orient_outward(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Components& components,
                            const std::vector<char>& orient, const OrientParams& params = {});

}  // namespace fx
