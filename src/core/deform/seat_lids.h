// facexfer — a template's lid margins seated in the crease where a scan's lids meet its eyeball.
#pragma once

#include "core/geometry/closest_point.h"
#include "core/geometry/fit_sphere.h"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace fx {

//! Lengths in units of V (0 by default: the fit sets them from the inter-ocular distance).
struct LidSeatParams {
  //! Rings of skin around the margins rebuilt in the rest shape's form after the margins move
  //! (with two, the fit's tuck after the seating dented the real scan's upper lid again).
  int rings = 4;
  //! The eye is closed over where the target's surface seen through the inner half of the loop
  //! (rays along the loop's axis, from in front) lies on average at most `max_recess` behind the
  //! loop's centre (an open socket, as on a target whose eyeballs were cleaned away, lies a third
  //! of an inter-ocular distance deep) and fits a sphere — the scanned eyeball, or the flatter or
  //! hollow surface a photogrammetry scan closes the eye with — of a radius of at least
  //! `min_radius` with an RMS residual of at most `max_rms`; otherwise the eye is left as it is.
  double max_recess = 0, min_radius = 0, max_rms = 0;
  //! The crease, walking out from the fissure's centre along the target's surface towards each
  //! margin vertex: where the surface first stands this far in front of the sphere (the lid
  //! rising from the eyeball). At least 3 times the sphere's RMS residual is used.
  double rise = 0;
  //! Degrees: with two eyes, margin vertices seen from the fissure's centre within this of the
  //! inner corner (the one nearer the eyes' midpoint) keep no goal and follow the rebuilt lids:
  //! there the caruncle stands in front of the eyeball and the walk stops about half way. The
  //! measurements behind 45° are in docs/experiments.md, "Lids seated on a scan". 0: none.
  double corner_sector_deg = 45;
  //! Distance between samples of that walk.
  double step = 0;
  //! How far in front of the loop the rays start (they must begin outside the face).
  double ray_start = 0;
};

//! One eye's outcome.
struct EyeSeat {
  bool seated = false;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  //!< the scanned eyeball's sphere
  double radius = 0, rms = 0;
  int margin_vertices = 0;  //!< on the margin loop
  //! How far the template's eyeball moved along the eye's axis (out of the face) onto the
  //! target's.
  double eyeball_shift = 0;
};

struct LidSeating {
  Eigen::MatrixX3d V;
  std::vector<EyeSeat> eyes;  //!< one per entry of `eyes`
  std::vector<int> moved;     //!< margin vertices and the rings rebuilt around them (not the absent parts)
};

//! Where a target's eyes are closed over (a scan: the surface inside the margin loop is the
//! scanned eyeball, not an open socket; see LidSeatParams), the template's lid margin — the loop of shortest edge paths on
//! `rest` through an eye's six iBUG points (`eyes`: corner, two upper, corner, two lower, as
//! iBUG 36–41 and 42–47) — goes to the crease where the target's lids rise from that surface;
//! the skin within `params.rings` rings of the loop and the absent parts are rebuilt in the local
//! shape of `rest` (Laplacian editing) around it, and the template's inner pieces behind the
//! fissure (the eyeball and its shells; vertices not in `skin`) move along the eye's axis until
//! their front lies on the target's eyeball. Otherwise the eye is returned as it is.
//! Preconditions: V, rest have the rows F indexes; skin and absent one entry per row.
LidSeating seat_lids(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                     const std::vector<char>& skin, const std::vector<char>& absent,
                     const std::vector<std::array<int, 6>>& eyes, const SurfaceIndex& target, const LidSeatParams& params);

}  // namespace fx
