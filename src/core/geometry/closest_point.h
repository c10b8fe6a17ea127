// facexfer — exact closest points on a triangle mesh.
#pragma once

#include "core/geometry/point_triangle.h"
#include "core/geometry/triangle_bvh.h"

#include <Eigen/Core>

#include <functional>

#include <memory>
#include <vector>

namespace fx {

//! Point-to-surface queries on a fixed mesh: exact closest points on triangles through a
//! bounding-volume hierarchy (TriangleBvh: branch and bound, exact whatever the triangle sizes),
//! nearest vertices through a k-d tree (nanoflann).
//! Immutable after construction: safe to query from several threads.
class SurfaceIndex {
public:
  //! Builds both indices over copies of V and F, the triangles' on up to `threads` threads (the
  //! same index for any count). Precondition: F indexes rows of V.
  SurfaceIndex(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int threads = 1);
  ~SurfaceIndex();
  SurfaceIndex(const SurfaceIndex&) = delete;
  SurfaceIndex& operator=(const SurfaceIndex&) = delete;

  //! Exact closest point on the surface, with its triangle, barycentric weights and distance
  //! (mesh units); triangle −1 and distance 0 on a mesh without triangles.
  ClosestPoint closest(const Eigen::Vector3d& p) const;
  //! The same exact closest point, searched within the distance to `hint` (a triangle the point
  //! was near before, e.g. before a small step): the search only opens boxes that close, which
  //! makes repeated projection of slowly moving points cheaper. Any hint (or −1, or one out of
  //! range) gives an exact closest point.
  ClosestPoint closest(const Eigen::Vector3d& p, int hint) const;
  //! Exact closest point among the triangles with accept(t) (all when `accept` is empty), no
  //! farther than max_distance in mesh units (e.g. the nearest surface whose normal agrees);
  //! triangle −1 and distance +inf when there is none.
  ClosestPoint closest(const Eigen::Vector3d& p, double max_distance, const std::function<bool(int)>& accept) const;
  //! Closest vertex (the seed paper's nearest-vertex mapping), as a ClosestPoint with the
  //! vertex's lowest-numbered triangle and a unit barycentric weight (triangle −1 for a vertex no
  //! triangle uses, and on a mesh without vertices).
  ClosestPoint closest_vertex(const Eigen::Vector3d& p) const;

  //! The hierarchy behind the closest-point queries (for ray casts against the same surface).
  const TriangleBvh& bvh() const;
  //! The indexed vertices.
  const Eigen::MatrixX3d& V() const;
  //! The indexed triangles.
  const Eigen::MatrixX3i& F() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fx
