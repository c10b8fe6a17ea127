// facexfer — the fitted skin's triangles and what folds and faces are judged against.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fx::fit {

//! The skin's triangles (every corner skin) and the rest shape's normals, which the relaxation,
//! the smoothing, the tuck and the measures judge folds against.
struct SkinTriangles {
  Eigen::MatrixX3d reference_normals;  //!< per template triangle, of the rest shape
  std::vector<char> checked;           //!< per template triangle: every corner is skin
};

SkinTriangles skin_triangles(const Eigen::MatrixX3d& rest, const Eigen::MatrixX3i& TF, const std::vector<char>& skin);

}  // namespace fx::fit
