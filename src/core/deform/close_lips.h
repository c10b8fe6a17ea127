// facexfer — a template's lips closed where a target's lips are one surface.
#pragma once

#include "core/geometry/closest_point.h"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace fx {

struct LipClosureParams {
  //! Rings of skin around the contact lines rebuilt in the rest shape's form after the lines meet.
  int rings = 2;
  //! Units of V: how far behind the target's surface the two contact lines meet (the lips' seam
  //! lies in a fold of the surface; on it, the template's inner lips would face against it).
  double depth = 0;
  //! The lips close only where some vertex within this many rings of the contact lines belongs
  //! to an absent part (a target whose inner lips are there keeps them apart as they are).
  int absent_reach = 3;
  //! Units of V (0: no bound): a pair of line vertices closes only where the target's surface
  //! passes within this of their midpoint — lips that meet, not a mouth standing open (a scan's
  //! open mouth leaves the midpoint in the air); with fewer than half of the pairs closing, the
  //! lips are left as they are.
  double max_seam_distance = 0;
};

struct LipClosure {
  Eigen::MatrixX3d V;
  bool closed = false;     //!< the lines were brought together
  std::vector<int> moved;  //!< the line vertices and the rings rebuilt around them (not the absent parts)
};

//! Where a target's lips are one surface (a scan closes the mouth over; the template's inner lips
//! next to its lip contact lines were judged absent), the template's lips are closed on it: the
//! upper and lower contact lines — shortest edge paths on `rest` through the template's inner-lip
//! points `inner_lip` (iBUG 60–67 order: corner, three upper, corner, three lower) — meet, each
//! vertex with its nearest one on the other line, at the target's surface point nearest their
//! midpoint, `params.depth` behind it, where that point lies within `params.max_seam_distance` of
//! the midpoint; the skin within `params.rings` rings of the lines and the absent parts are
//! rebuilt in the local shape of `rest` (Laplacian editing) around them.
//! Without a line (unreachable points) or without absent vertices near the lines, V is returned
//! as it is. Preconditions: V, rest have the rows F indexes; skin and absent one entry per row;
//! `target_normals` the target's unit face normals.
LipClosure close_lips(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                      const std::vector<char>& skin, const std::vector<char>& absent, const std::array<int, 8>& inner_lip,
                      const SurfaceIndex& target, const Eigen::MatrixX3d& target_normals,
                      const LipClosureParams& params = {});

}  // namespace fx
