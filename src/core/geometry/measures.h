// facexfer — per-face and per-vertex measures of a triangle mesh.
#pragma once

#include <Eigen/Core>

namespace fx {

//! #F triangle areas, squared units of V. Every function here requires F to index rows of V.
Eigen::VectorXd face_areas(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

//! #F unit normals (right-hand rule over the corner order); zero rows for degenerate triangles.
Eigen::MatrixX3d face_normals(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

//! #V unit normals: area-weighted average of incident face normals; zero for isolated vertices
//! (and where the incident normals cancel).
Eigen::MatrixX3d vertex_normals(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

//! #F by 3 edge lengths, units of V; column k is the edge from corner k to corner (k+1)%3.
Eigen::MatrixX3d edge_lengths(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

//! Total area of the triangles, squared units of V.
double surface_area(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

}  // namespace fx
