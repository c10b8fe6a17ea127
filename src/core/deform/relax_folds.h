// facexfer — find and remove folded-over triangles (seed paper, Fig. 7: relaxation).
#pragma once

#include "core/geometry/closest_point.h"

#include <Eigen/Core>

#include <vector>

namespace fx {

//! Triangles (with checked[t]) whose unit normal makes a dot product below `min_dot` with
//! `reference_normals` (0: turned over; a small positive value also catches triangles stood on
//! edge) or whose area collapsed (below 1e-12 of their squared edge length).
std::vector<int> folded_triangles(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                  const Eigen::MatrixX3d& reference_normals, const std::vector<char>& checked,
                                  double min_dot = 0.0);

struct RelaxParams {
  int max_iterations = 200;  //!< rounds of relaxation, at most
  //! A phase (held on the target, fold corners released, their ring released) ends after this
  //! many rounds without a new lowest fold count; the last one ends the local rounds.
  int patience = 10;
  double step = 0.5;         //!< fraction of the way to the neighbours' centroid per round
  //! Grow the relaxed region by one ring every this many rounds that leave folds.
  int grow_every = 10;
  //! Relax triangles whose normal is more than acos(min_dot) from the reference, not only those
  //! turned over: thin lid and lip triangles stood on edge flip at the next nudge (≈ 80°).
  double min_dot = 0.17;
  //! Then up to this many sparse Laplacian-editing solves over growing rings (1, 2, ...): since
  //! the local rounds stop when they stall, the solves take the stubborn folds (measured on
  //! ict-dev: 4 rings left 2–4 folds on three cases, 12 leave none on any).
  int solve_rings = 12;
};

struct RelaxResult {
  Eigen::MatrixX3d V;
  int folded_before = 0;
  int folded_after = 0;
  int iterations = 0;
};

//! Relaxes the neighbourhoods of folded triangles towards the local shape of `rest` (a fold-free
//! mesh of the same topology, e.g. the warped template): each movable vertex moves towards its
//! neighbours' centroid plus its Laplacian coordinate in `rest` (so the template's own spacing is
//! kept, not a uniform one), tangentially and back onto `target` for vertices with snapped[v],
//! until no checked triangle is folded or the rounds run out.
RelaxResult relax_folds(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                        const Eigen::MatrixX3d& reference_normals,
                        const std::vector<char>& checked, const std::vector<char>& movable,
                        const std::vector<char>& snapped, const SurfaceIndex* target, const RelaxParams& params = {});

}  // namespace fx
