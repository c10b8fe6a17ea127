// facexfer — move mesh vertices onto a target surface, where a trustworthy target point exists.
#pragma once

#include "core/geometry/closest_point.h"

#include <Eigen/Core>

#include <vector>

namespace fx {

enum class ProjectionMode {
  ClosestPoint,   //!< closest point on the target's triangles (default)
  NearestVertex,  //!< the seed paper's mapping to the nearest target vertex, for comparison
};

struct ProjectionParams {
  //! What a vertex snaps to.
  ProjectionMode mode = ProjectionMode::ClosestPoint;
  //! Farthest a vertex may move, in mesh units (the caller scales it, e.g. a fraction of the
  //! inter-ocular distance). Farther vertices are not snapped: no trustworthy target there.
  double max_distance = 1.0;
  //! The target triangle's normal must agree with the vertex normal: cos of the largest angle.
  //! Keeps upper lips off lower lips and eyelids off each other (60°).
  double min_normal_dot = 0.5;
  //! Reject points on the target's open border unless the vertex lies right over the surface
  //! (its offset within about 18° of the triangle's normal): a cropped or holed target has no
  //! skin beyond its border.
  bool reject_border = true;
};

struct ProjectionResult {
  Eigen::MatrixX3d V;  //!< snapped positions (unsnapped vertices unchanged)
  //! 1 when the vertex was moved onto the target.
  std::vector<char> snapped;  //!< per vertex
  std::vector<int> triangle;  //!< target triangle per snapped vertex (-1 otherwise)
  int snapped_count = 0;
  //! Movable vertices not snapped: farther than max_distance (or an empty target), no
  //! compatible normal within reach, beside the target's border.
  int rejected_far = 0, rejected_normal = 0, rejected_border = 0;
};

//! Projects the vertices with `movable[v]` onto the target: the closest point (or vertex), else,
//! when its normal disagrees, the nearest compatible point within max_distance (ClosestPoint
//! mode only). `normals` are the vertices' #V unit normals (for the compatibility test);
//! `target_face_normals` the target's unit face normals and `target_border_triangle` its
//! border_triangles(), both one row/entry per target triangle; `movable` has #V entries.
//! Distances are in the units of V and the target. Throws nothing.
ProjectionResult project_to_surface(const Eigen::MatrixX3d& V, const Eigen::MatrixX3d& normals,
                                    const std::vector<char>& movable, const SurfaceIndex& target,
                                    const Eigen::MatrixX3d& target_face_normals,
                                    const std::vector<char>& target_border_triangle, const ProjectionParams& params = {});

//! Per triangle of F: 1 when at least one of its edges is used by no other triangle.
std::vector<char> border_triangles(const Eigen::MatrixX3i& F);

}  // namespace fx
