// facexfer — the contour generator of a mesh seen from a camera: where its surface turns away.
#pragma once

#include "core/geometry/adjacency.h"

#include <Eigen/Core>

#include <vector>

namespace fx {

//! The vertices of `candidates` on the contour generator of (V, F) seen from `eye` (a perspective
//! camera's centre): at least one of their triangles faces the eye and one faces away. Outlines
//! against the background and occluding contours inside the picture (a cheek in front of an ear)
//! alike. `vertex_faces` is vertex_face_adjacency(F, #V). Preconditions: F indexes rows of V, the
//! candidates are vertex ids.
std::vector<int> silhouette_vertices(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Adjacency& vertex_faces,
                                     const Eigen::Vector3d& eye, const std::vector<int>& candidates);

}  // namespace fx
