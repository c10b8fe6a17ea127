// facexfer — stage 10 of the fit: skin lying on the target inside-out tucked behind it.
#pragma once

#include "fit/dense_pairs.h"
#include "fit/fit_types.h"
#include "fit/skin_triangles.h"

#include <Eigen/Core>

#include <vector>

namespace fx::fit {

struct TuckedSkin {
  Eigen::MatrixX3d V;
  //! Skin triangles lying on the target inside-out (every corner within
  //! FitParams::inside_out_on_surface_iod, facing against it) before the tuck.
  int inside_out_before = 0;
  int tucked = 0;  //!< vertices the tuck moved behind the target's surface, kept
};

//! Triangles of X lying on the target inside-out go behind it (tuck_behind_target, distances of
//! FitParams::tuck in inter-ocular distances `iod`); what that folds is relaxed with the
//! tucked vertices off the target; again for what the relaxation turned back, up to
//! FitParams::tuck.cycles times. The relaxation can turn more triangles back than the tuck moved
//! away, and the fit must not end worse than it was: after each cycle, each connected piece of
//! vertices where the cycle's mesh differs from the best one is taken into the best only if it
//! leaves fewer faults (skin triangles inside-out or folded) among the triangles it touches.
//! Deciding per piece keeps a change at the eyes from undoing, or being undone by, one at the
//! mouth; the cycles go on from the cycle's mesh, not the best one (from the best, a cycle
//! repeats the one before and stalls). X itself without FitParams::tuck or when nothing lies
//! inside-out.
TuckedSkin tuck_cycles(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const Eigen::MatrixX3d& rest,
                       const SkinTriangles& triangles, const std::vector<char>& skin, const std::vector<char>& snapped,
                       const TargetSurface& target, double iod, const FitParams& params);

//! The skin triangles of X lying on the target inside-out (inside_out_on_target, every corner
//! within FitParams::inside_out_on_surface_iod · `iod`).
int inside_out_count(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const SkinTriangles& triangles,
                     const TargetSurface& target, double iod, const FitParams& params);

}  // namespace fx::fit
