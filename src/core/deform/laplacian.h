// facexfer — graph-Laplacian tools on a triangle mesh's edges.
#pragma once

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace fx {

//! Smoothly fills in the rows of `values` where `known` is false: minimises the squared
//! uniform-Laplacian of the field with the known rows fixed (harmonic interpolation, one sparse
//! Cholesky solve). Unknown rows with no path to a known one get zero. Returns all #V rows (known
//! ones unchanged). Preconditions: F indexes rows of `values`, `known` has one entry per row.
Eigen::MatrixX3d harmonic_fill(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& values, const std::vector<char>& known);

//! Laplacian editing (Sorkine et al., "Laplacian Surface Editing", SGP 2004, with the uniform
//! Laplacian): solves for the rows where `known` is false so that every unknown vertex's offset
//! from its neighbours' centroid equals the one it has in `rest`; known rows stay fixed. With a
//! fold-free `rest` this rebuilds a region in the rest's local shape. harmonic_fill is the case
//! rest = 0. Preconditions as for harmonic_fill, and `rest` has the rows of `values`; every
//! unknown region should touch a known row (otherwise it is placed only up to a translation).
Eigen::MatrixX3d laplacian_edit(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& values, const std::vector<char>& known,
                                const Eigen::MatrixX3d& rest);

//! Moves the rows `goals` names (vertex, position) there and rebuilds around them in the local
//! shape of `rest` (laplacian_edit): the skin within `rings` rings of them and every `absent`
//! vertex — a goal too: an absent part keeps its own shape, hanging from what is fixed — are
//! solved for, the rest stays. Returns the new rows and, in `moved`, the goal vertices and the
//! rings rebuilt (not the absent vertices). Preconditions as laplacian_edit; `skin` and `absent`
//! one entry per row.
Eigen::MatrixX3d move_and_rebuild(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& values, const Eigen::MatrixX3d& rest,
                                  const std::vector<std::pair<int, Eigen::Vector3d>>& goals, const std::vector<char>& skin,
                                  const std::vector<char>& absent, int rings, std::vector<int>& moved);

}  // namespace fx
