// facexfer — graph-Laplacian tools on a triangle mesh's edges.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fx {

//! Smoothly fills in the rows of `values` where `known` is false: minimises the squared
//! uniform-Laplacian of the field with the known rows fixed (harmonic interpolation, one sparse
//! Cholesky solve). Unknown rows with no path to a known one get zero. Rows are #V values.
Eigen::MatrixX3d harmonic_fill(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& values, const std::vector<char>& known);

}  // namespace fx
