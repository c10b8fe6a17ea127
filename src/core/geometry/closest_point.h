// facexfer — exact closest points on a triangle mesh (nanoflann for candidates).
#pragma once

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace fx {

struct ClosestPoint {
  int triangle = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  double distance = 0;
};

//! Closest point of triangle (a, b, c) to p (Ericson, "Real-Time Collision Detection", 5.1.5).
ClosestPoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

//! Point-to-surface queries on a fixed mesh. A k-d tree (nanoflann) over triangle centroids gives
//! candidates: once one triangle at distance d is known, every triangle with a point closer than
//! d has its centroid within d + (largest centroid-to-corner radius), so a radius search over
//! centroids followed by exact point–triangle tests returns the exact closest point.
//! Immutable after construction: safe to query from several threads.
class SurfaceIndex {
public:
  SurfaceIndex(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);
  ~SurfaceIndex();
  SurfaceIndex(const SurfaceIndex&) = delete;
  SurfaceIndex& operator=(const SurfaceIndex&) = delete;

  //! Exact closest point on the surface.
  ClosestPoint closest(const Eigen::Vector3d& p) const;
  //! Closest vertex (the seed paper's nearest-vertex mapping), as a ClosestPoint with the
  //! vertex's first triangle and a unit barycentric weight.
  ClosestPoint closest_vertex(const Eigen::Vector3d& p) const;
  //! Triangles whose points come within `radius` of p: candidates for custom tests (e.g. with
  //! normal compatibility). Exact distances are up to the caller.
  std::vector<int> triangles_near(const Eigen::Vector3d& p, double radius) const;

  const Eigen::MatrixX3d& V() const;
  const Eigen::MatrixX3i& F() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fx
