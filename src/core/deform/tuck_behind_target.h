// facexfer — no fitted triangle may lie on the target inside-out: those that do go behind it.
#pragma once

#include "core/geometry/closest_point.h"

#include <Eigen/Core>

#include <vector>

namespace fx {

//! Triangles t of F with checked[t] that lie on the target — every corner within `on_surface`
//! (units of V) of it — but face against it: their normal and the target's normal at the closest
//! point to their centroid point opposite ways. They show as dark, inside-out patches wherever two layers of a template (the
//! walls of a nostril, two lips) are pressed onto one layer of a target. `target_normals` are the target's unit face
//! normals.
std::vector<int> inside_out_on_target(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const std::vector<char>& checked,
                                      const SurfaceIndex& target, const Eigen::MatrixX3d& target_normals, double on_surface);

//! inside_out_on_target among the triangles `among` only (ids into F; the result ascending).
std::vector<int> inside_out_on_target(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const std::vector<char>& checked,
                                      const SurfaceIndex& target, const Eigen::MatrixX3d& target_normals, double on_surface,
                                      const std::vector<int>& among);

struct TuckParams {
  double on_surface = 0.01;   //!< see inside_out_on_target (units of V)
  double other_layer = 0.01;  //!< how far a corner may move to a layer facing its way (units of V)
  double margin = 0.01;       //!< how far behind the target's surface tucked vertices go (units of V)
  int rounds = 4;             //!< each round frees one more ring around what is still inside-out
};

struct TuckResult {
  Eigen::MatrixX3d V;
  int inside_out_before = 0, inside_out_after = 0;
  int moved = 0;           //!< vertices let off the surface and rebuilt behind it
  std::vector<int> freed;  //!< those vertices
  int moved_to_layer = 0;  //!< vertices moved onto a target layer facing their triangle's way
};

//! Moves the corners of every inside-out triangle (inside_out_on_target) onto the nearest target
//! layer facing the triangle's way, when one lies within `other_layer` (a target with two layers
//! close together: two lips, a lid over the eyeball); lets the others off the target, rebuilds
//! them in the local shape of `rest` (Laplacian editing, the other vertices fixed) and moves those
//! that end in front of the target's surface, or less than `margin` behind it, to `margin` behind
//! it; repeats with a ring more around what is still inside-out, up to `rounds` times. Only
//! vertices with movable[v] move. `inside_out`, when given, is what inside_out_on_target returns
//! for V with params.on_surface (a caller that keeps it up to date saves the search over every
//! triangle). Preconditions: V, rest have the rows F indexes; checked has one entry per triangle,
//! movable one per vertex.
TuckResult tuck_behind_target(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                              const std::vector<char>& checked, const std::vector<char>& movable, const SurfaceIndex& target,
                              const Eigen::MatrixX3d& target_normals, const TuckParams& params = {},
                              const std::vector<int>* inside_out = nullptr);

}  // namespace fx
