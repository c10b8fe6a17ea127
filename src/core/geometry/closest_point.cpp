#include "core/geometry/closest_point.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fx {

namespace {
struct PointCloud {
  std::vector<Eigen::Vector3d> pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return pts[i][static_cast<int>(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using Tree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>, PointCloud, 3, std::size_t>;
}  // namespace

struct SurfaceIndex::Impl {
  TriangleBvh triangles;
  PointCloud vertices;
  std::unique_ptr<Tree> vertex_tree;
  std::vector<int> vertex_triangle;
  Impl(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int threads) : triangles(V, F, threads) {}
};

SurfaceIndex::SurfaceIndex(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int threads)
    : impl_(std::make_unique<Impl>(V, F, threads)) {
  Impl& m = *impl_;
  m.vertices.pts.resize(V.rows());
  for (Eigen::Index v = 0; v < V.rows(); ++v) m.vertices.pts[v] = V.row(v).transpose();
  m.vertex_triangle.assign(V.rows(), -1);
  for (Eigen::Index t = F.rows() - 1; t >= 0; --t)
    for (int k = 0; k < 3; ++k) m.vertex_triangle[F(t, k)] = static_cast<int>(t);
  m.vertex_tree = std::make_unique<Tree>(3, m.vertices, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  m.vertex_tree->buildIndex();
}

SurfaceIndex::~SurfaceIndex() = default;

const TriangleBvh& SurfaceIndex::bvh() const { return impl_->triangles; }
const Eigen::MatrixX3d& SurfaceIndex::V() const { return impl_->triangles.V(); }
const Eigen::MatrixX3i& SurfaceIndex::F() const { return impl_->triangles.F(); }

ClosestPoint SurfaceIndex::closest(const Eigen::Vector3d& p) const {
  ClosestPoint c = impl_->triangles.closest(p);
  if (c.triangle < 0) c.distance = 0;
  return c;
}

ClosestPoint SurfaceIndex::closest(const Eigen::Vector3d& p, int hint) const {
  const Eigen::MatrixX3i& F = impl_->triangles.F();
  if (hint < 0 || hint >= F.rows()) return closest(p);
  const Eigen::MatrixX3d& V = impl_->triangles.V();
  const ClosestPoint h = closest_point_on_triangle(p, V.row(F(hint, 0)), V.row(F(hint, 1)), V.row(F(hint, 2)));
  // The hint itself lies inside the bound, so the search sees it and breaks ties as always.
  const ClosestPoint c = impl_->triangles.closest(p, h.distance * (1 + 1e-9) + 1e-300);
  return c.triangle >= 0 ? c : closest(p);
}

ClosestPoint SurfaceIndex::closest(const Eigen::Vector3d& p, double max_distance,
                                   const std::function<bool(int)>& accept) const {
  return impl_->triangles.closest(p, max_distance, accept);
}

ClosestPoint SurfaceIndex::closest_vertex(const Eigen::Vector3d& p) const {
  const Impl& m = *impl_;
  if (m.vertices.pts.empty()) return {};
  std::size_t v = 0;
  double d2 = 0;
  m.vertex_tree->knnSearch(p.data(), 1, &v, &d2);
  ClosestPoint c;
  c.point = m.vertices.pts[v];
  c.distance = std::sqrt(d2);
  c.triangle = m.vertex_triangle[v];
  if (c.triangle >= 0)
    for (int k = 0; k < 3; ++k) c.barycentric(k) = m.triangles.F()(c.triangle, k) == static_cast<int>(v) ? 1.0 : 0.0;
  return c;
}

}  // namespace fx
