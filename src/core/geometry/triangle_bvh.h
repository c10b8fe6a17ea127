// facexfer — bounding-volume hierarchy over triangles for ray and closest-point queries.
#pragma once

#include "core/geometry/point_triangle.h"

#include <Eigen/Core>

#include <functional>

#include <limits>
#include <optional>
#include <vector>

namespace fx {

struct RayHit {
  int triangle = -1;
  //! The ray parameter: the hit is origin + t · direction (a distance only for a unit direction).
  double t = 0;
  //! Weights of the triangle's corners 0, 1, 2; each may be as low as −1e-12 (the bounds are
  //! widened by that much so that a ray through an edge two triangles share, or through a
  //! vertex, hits one of them whatever the rounding).
  Eigen::Vector3d barycentric;
};

//! Axis-aligned BVH (median split on the longest axis, leaves of ≤ 4 triangles) with
//! Möller–Trumbore ray/triangle tests and branch-and-bound closest-point queries. Keeps copies of V and F; immutable after
//! construction, so one instance may be queried from several threads. Distances are in units of V.
class TriangleBvh {
public:
  //! Precondition: F indexes rows of V (an empty F gives an empty hierarchy: no hits). Built on
  //! up to `threads` threads (subtrees of large nodes in parallel): the same tree for any count.
  TriangleBvh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int threads = 1);

  //! Closest hit of the ray origin + t · direction with t in (t_min, t_max), either side of the
  //! triangle; nullopt when none. `direction` need not be unit (t scales with it).
  std::optional<RayHit> intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min = 0,
                                  double t_max = std::numeric_limits<double>::infinity()) const;

  //! True when any triangle is hit with t in (t_min, t_max) (faster than intersect).
  bool occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min = 0,
                double t_max = std::numeric_limits<double>::infinity()) const;

  //! Exact closest point of the surface to p among the triangles t with accept(t) (every
  //! triangle when `accept` is empty) that lie within max_distance (units of V); triangle −1 and
  //! distance +inf when none does. Ties between triangles sharing the closest point go to the one
  //! whose centroid is nearest.
  //! Boxes are visited nearest first and skipped once they are farther than the best point so
  //! far, so the cost does not depend on how unevenly the triangles are sized.
  ClosestPoint closest(const Eigen::Vector3d& p, double max_distance = std::numeric_limits<double>::infinity(),
                       const std::function<bool(int)>& accept = {}) const;

  int triangle_count() const { return static_cast<int>(F_.rows()); }
  //! The copy of V.
  const Eigen::MatrixX3d& V() const { return V_; }
  //! The copy of F.
  const Eigen::MatrixX3i& F() const { return F_; }

private:
  struct Node {
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    int first = 0;  // leaf: first index into order_; inner: right child (left is next node)
    int count = 0;  // > 0 for leaves
  };
  struct Centroid {
    Eigen::Vector3d c;
    int face;
  };
  //! Builds the subtree of items[begin, end) into `nodes` (preorder) and returns its root's index
  //! there; with threads > 1 a large node's right subtree is built on another thread into a
  //! vector of its own, then appended (the preorder, hence the tree, is the serial one).
  int build(int begin, int end, std::vector<Centroid>& items, std::vector<Node>& nodes, int threads) const;
  template <bool AnyHit>
  std::optional<RayHit> traverse(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max) const;

  Eigen::MatrixX3d V_;
  Eigen::MatrixX3i F_;
  std::vector<Node> nodes_;
  std::vector<int> order_;
  //! Per entry of order_: its triangle's three corners, side by side, so that a leaf's
  //! triangles are read from one run of memory rather than through F_ into V_'s columns.
  std::vector<Eigen::Vector3d> corners_;
};

}  // namespace fx
