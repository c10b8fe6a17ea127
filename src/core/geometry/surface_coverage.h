// facexfer — which points a surface covers: those whose closest point lies inside it, not on an
// open border.
#pragma once

#include "core/geometry/boundary_loops.h"
#include "core/geometry/closest_point.h"

#include <Eigen/Core>

#include <vector>

namespace fx {

//! The surface's closest point to each of `points` and whether the surface covers the point
//! there: its closest point lies inside the surface, not on an open border. A point beyond a
//! crop, over a hole or past a mask's edge has its closest point on the border (a corner or an
//! edge of a border triangle, within barycentric `tolerance`); a point in front of or behind the
//! surface, however far, is covered; so is one within `reach` of the surface wherever its closest
//! point lies (over a hole narrower than about twice that). `border` is border_edges of surface.F().
struct SurfaceCoverage {
  std::vector<ClosestPoint> closest;  //!< per point
  std::vector<char> covered;          //!< per point
};
SurfaceCoverage surface_coverage(const SurfaceIndex& surface, const std::vector<unsigned char>& border,
                                 const Eigen::MatrixX3d& points, double reach = 0, double tolerance = 1e-6);

}  // namespace fx
