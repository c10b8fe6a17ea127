// facexfer — the fit's view of the target surface, and dense correspondences to it.
#pragma once

#include "core/geometry/closest_point.h"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace fx::fit {

//! The target surface with what the fit's dense stages test against it.
struct TargetSurface {
  //! Builds the index over V and F unless the caller keeps one (`given`, of exactly V and F).
  TargetSurface(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const SurfaceIndex* given = nullptr);
  std::unique_ptr<const SurfaceIndex> own;  //!< when the caller gives none
  const SurfaceIndex& index;
  Eigen::MatrixX3d normals;  //!< per triangle
  std::vector<char> border;  //!< triangles on the target's open border
};

//! Dense correspondences: template vertices, where they are and their points on the target.
struct Pairs {
  std::vector<int> index;  //!< template vertex ids
  Eigen::MatrixX3d from, to;
};

//! For the vertices `candidates` of X (with unit normals N): the closest target point within
//! `gate` (target units), normals agreeing, not beside the target's border (project_to_surface's
//! tests). Pairs keep the candidates' order.
Pairs dense_pairs(const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& N, const std::vector<int>& candidates,
                  const TargetSurface& target, double gate);

//! `count` of the vertices `ids`, spread by farthest-point sampling over the template's own
//! positions TV: the ICP's samples and the dense warp's centres. Sampled on the template, not on
//! a placed or warped copy of it, so that rounding there cannot break the sampling's ties (a
//! left–right symmetric template is full of them; see warp_densely).
std::vector<int> spread_on_template(const Eigen::MatrixX3d& TV, const std::vector<int>& ids, int count);

}  // namespace fx::fit
