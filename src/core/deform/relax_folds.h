// facexfer — find and remove folded-over triangles (seed paper, Fig. 7: relaxation).
#pragma once

#include "core/geometry/closest_point.h"

#include <Eigen/Core>

#include <vector>

namespace fx {

//! Ids (ascending) of the triangles with checked[t] whose unit normal makes a dot product below
//! `min_dot` with `reference_normals` (0: turned over; a small positive value also catches
//! triangles stood on edge) or whose area collapsed (|cross product| ≤ 1e-12 × their longest
//! squared edge). Preconditions: F indexes rows of V; `reference_normals` (unit rows) and
//! `checked` have one entry per triangle.
std::vector<int> folded_triangles(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                  const Eigen::MatrixX3d& reference_normals, const std::vector<char>& checked,
                                  double min_dot = 0.0);

struct RelaxParams {
  //! The bound covers the local rounds of all phases together.
  int max_iterations = 200;  //!< rounds of relaxation, at most
  //! A phase (held on the target, fold corners released, their ring released) ends after this
  //! many rounds without a new lowest fold count; the last one ends the local rounds.
  int patience = 10;
  //! Fraction of the way to the target position (neighbours' centroid plus the rest Laplacian
  //! coordinate) a vertex moves per round.
  double step = 0.5;  //!< fraction of the way to the neighbours' centroid per round
  //! Grow the relaxed region by one ring every this many rounds that leave folds.
  int grow_every = 10;
  //! Relax triangles whose normal is more than acos(min_dot) from the reference, not only those
  //! turned over: thin lid and lip triangles stood on edge flip at the next nudge (≈ 80°).
  double min_dot = 0.17;
  //! Then up to this many sparse Laplacian-editing solves over growing rings (1, 2, ...) of
  //! movable vertices around the folds left: since the local rounds stop when they stall, the
  //! solves take the stubborn folds, and the default reaches far enough for them
  //! (docs/algorithms.md#measured-reasons-for-the-defaults).
  int solve_rings = 12;
};

struct RelaxResult {
  //! Relaxed positions.
  Eigen::MatrixX3d V;
  //! folded_triangles(…, min_dot = 0) before and after: turned over or collapsed, not the
  //! stricter RelaxParams::min_dot the relaxation works to.
  int folded_before = 0;
  int folded_after = 0;
  //! Local rounds run.
  int iterations = 0;
};

//! Relaxes the neighbourhoods of folded triangles towards the local shape of `rest` (a fold-free
//! mesh of the same topology, e.g. the warped template): each movable vertex moves towards its
//! neighbours' centroid plus its Laplacian coordinate in `rest` (so the template's own spacing is
//! kept, not a uniform one), tangentially and back onto `target` for vertices with snapped[v]
//! (only tangentially when `target` is null), until no checked triangle is folded by
//! RelaxParams::min_dot or the phases end; then the Laplacian solves of `solve_rings`.
//! Preconditions: `rest` and V have the same rows and F indexes both; `reference_normals` and
//! `checked` per triangle; `movable` and `snapped` per vertex. Returns the relaxed positions and
//! the fold counts. Throws nothing.
RelaxResult relax_folds(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                        const Eigen::MatrixX3d& reference_normals, const std::vector<char>& checked,
                        const std::vector<char>& movable, const std::vector<char>& snapped, const SurfaceIndex* target,
                        const RelaxParams& params = {});

}  // namespace fx
