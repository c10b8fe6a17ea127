// facexfer — the plane of left–right mirror symmetry of a surface near a first guess.
#pragma once

#include "core/geometry/closest_point.h"
#include "core/geometry/triangle_bvh.h"

#include <Eigen/Core>

#include <vector>

namespace fx {

struct MirrorParams {
  //! Surface points this far from `center` take part (units of V).
  double radius = 1.0;
  //! A mirrored point's image is its closest surface point within this distance (units of V).
  double gate = 0.1;
  //! Points closer to the plane than this tell nothing of its direction (units of V).
  double midline = 0.05;
  int rounds = 10;         //!< re-fits of the plane, at most
  int max_samples = 3000;  //!< of the vertices within `radius`, every k-th, so many at most
  int min_pairs = 50;      //!< fewer mirror pairs end the rounds
};

struct MirrorPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  //!< unit, on the side of the first guess
  double offset = 0;                                  //!< the plane: normal · x = offset
  int pairs = 0;                                      //!< mirror pairs of the last round
  int rounds = 0;                                     //!< rounds run
  //! p reflected in the plane.
  Eigen::Vector3d reflect(const Eigen::Vector3d& p) const { return p - 2 * (normal.dot(p) - offset) * normal; }
};

//! The plane of mirror symmetry of the surface (V with its BVH) near the plane through `center`
//! with unit normal `normal`: an ICP of the surface against its own mirror image (Mitra, Guibas
//! & Pauly, "Partial and approximate symmetry detection for 3D geometry", SIGGRAPH 2006, for a
//! single plane refined from a guess). Each round reflects the sampled vertices in the plane,
//! takes each one's closest surface point as its image, and re-fits the plane to the pairs: its
//! normal the mean direction from image to point, its offset through their midpoints. Exact for
//! a mirror-symmetric surface whose plane is near the guess; for one that is not, where the
//! rounds lead (callers check how far it turned). Preconditions: `bvh` indexes V's triangles,
//! `normal` is unit.
MirrorPlane mirror_symmetry_plane(const Eigen::MatrixX3d& V, const TriangleBvh& bvh, const Eigen::Vector3d& center,
                                  const Eigen::Vector3d& normal, const MirrorParams& params = {});

//! Each vertex's mirror image across `plane`: the vertex of the indexed mesh nearest its
//! reflection, or −1 when none lies within `tolerance` (units of the mesh). A vertex on the
//! plane is its own image; on a surface that is not symmetric, most vertices have none. The
//! index is the one whose BVH found the plane (mirror_symmetry_plane), so nothing is built twice.
std::vector<int> mirror_partners(const SurfaceIndex& mesh, const MirrorPlane& plane, double tolerance);

//! Each vertex's mirror image (mirror_partners) across the plane of symmetry of the mesh (V, F)
//! found near the plane through `center` with unit normal `normal` (mirror_symmetry_plane), for
//! a face of eye distance `size` (units of V): points within 2 `size` of `center` take part,
//! images within 0.02 `size`, the mid-line band 0.05 `size`, partners within 0.01 `size`. Empty
//! when the plane does not converge or ends more than 15° from the guess (the surface is not
//! symmetric there). One index serves the plane and the partners.
std::vector<int> mirror_map(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::Vector3d& center,
                            const Eigen::Vector3d& normal, double size);

}  // namespace fx
