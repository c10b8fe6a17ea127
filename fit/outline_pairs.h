// facexfer — landmark marching: outline points paired with the fitted template's own silhouette.
#pragma once

#include "core/geometry/adjacency.h"
#include "core/landmarks.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace fx::fit {

struct OutlinePairParams {
  //! Target units, > 0: a silhouette vertex farther than this from the outline point's ray is no
  //! partner for it (the point is left out rather than pinned).
  double max_distance = 1.0;
  //! Target units, ≥ 0: a silhouette vertex this close to its ray already lies on the outline
  //! as far as a detector can tell (its jaw line sits a pixel or two off any outline it draws):
  //! no pair; one farther is pulled only to within this distance.
  double dead_zone = 0.0;
};

//! Each paired outline point: the template vertex, and the point of the ray nearest to it (where
//! the vertex should be for the template's outline to pass through the detected one).
struct OutlinePairs {
  std::vector<int> point;   //!< index into the outline points
  std::vector<int> vertex;  //!< template vertex
  Eigen::MatrixX3d from;    //!< the vertices' positions in X
  Eigen::MatrixX3d to;      //!< the nearest points of the rays
};

//! The outline points that mark an outline of the target itself: whose ray passes within
//! params.max_distance of a vertex on the target's own silhouette seen from their camera
//! (silhouette_vertices) that is not on an open border. A 2D detector draws its jaw line on
//! whatever edge the picture shows: where the target ends in a crop below the chin, or a mask's
//! rim, that edge is a border, not the face's outline, and the template's silhouette belongs
//! nowhere near it. Preconditions: F indexes rows of V.
std::vector<OutlinePoint> outline_on_target(const std::vector<OutlinePoint>& outline, const Eigen::MatrixX3d& V,
                                            const Eigen::MatrixX3i& F, const OutlinePairParams& params = {});

//! Landmark marching (Zhu, Lei, Yan, Yi, Li, "High-Fidelity Pose and Expression Normalization for
//! Face Recognition in the Wild", CVPR 2015; the contour correspondence of eos, Huber et al.
//! 2016): each outline point (a jaw-line point a detector drew on a view's outline, as its
//! camera's ray) is paired with the vertex of the template's silhouette, seen from that camera,
//! that lies nearest to the ray (the one that projects nearest to the detected pixel, for rays
//! through it), among `candidates` (the skin every target shows). The pairs hold for this
//! placement `X` of the template only: the fit pairs them anew as it moves. Points with no
//! silhouette vertex within params.max_distance, or only behind the camera, are left out.
//! `vertex_faces` is vertex_face_adjacency(F, #X). Preconditions: F indexes rows of X,
//! candidates are vertex ids.
OutlinePairs pair_outline(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, const Adjacency& vertex_faces,
                          const std::vector<int>& candidates, const std::vector<OutlinePoint>& outline,
                          const OutlinePairParams& params = {});

}  // namespace fx::fit
