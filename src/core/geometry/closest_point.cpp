#include "core/geometry/closest_point.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fx {

ClosestPoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  ClosestPoint r;
  auto done = [&](double u, double v, double w) {
    r.barycentric = Eigen::Vector3d(u, v, w);
    r.point = u * a + v * b + w * c;
    r.distance = (p - r.point).norm();
    return r;
  };
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return done(1, 0, 0);
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return done(0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return done(1 - v, v, 0);
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return done(0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return done(1 - w, 0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return done(0, 1 - w, w);
  }
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return done(1, 0, 0);  // degenerate triangle
  const double v = vb / denom, w = vc / denom;
  return done(1 - v - w, v, w);
}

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
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>, PointCloud, 3, std::size_t>;
}  // namespace

struct SurfaceIndex::Impl {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  PointCloud centroids, vertices;
  std::unique_ptr<Tree> centroid_tree, vertex_tree;
  std::vector<double> radius;  // per triangle: centroid to farthest corner
  double max_radius = 0;
  std::vector<int> vertex_triangle;

  ClosestPoint exact(int t, const Eigen::Vector3d& p) const {
    ClosestPoint c = closest_point_on_triangle(p, V.row(F(t, 0)), V.row(F(t, 1)), V.row(F(t, 2)));
    c.triangle = t;
    return c;
  }
};

SurfaceIndex::SurfaceIndex(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.V = V;
  m.F = F;
  m.centroids.pts.resize(F.rows());
  m.radius.resize(F.rows());
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
    const Eigen::Vector3d g = (a + b + c) / 3;
    m.centroids.pts[t] = g;
    m.radius[t] = std::max({(a - g).norm(), (b - g).norm(), (c - g).norm()});
    m.max_radius = std::max(m.max_radius, m.radius[t]);
  }
  m.vertices.pts.resize(V.rows());
  for (Eigen::Index v = 0; v < V.rows(); ++v) m.vertices.pts[v] = V.row(v).transpose();
  m.vertex_triangle.assign(V.rows(), -1);
  for (Eigen::Index t = F.rows() - 1; t >= 0; --t)
    for (int k = 0; k < 3; ++k) m.vertex_triangle[F(t, k)] = static_cast<int>(t);
  m.centroid_tree = std::make_unique<Tree>(3, m.centroids, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  m.centroid_tree->buildIndex();
  m.vertex_tree = std::make_unique<Tree>(3, m.vertices, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  m.vertex_tree->buildIndex();
}

SurfaceIndex::~SurfaceIndex() = default;

const Eigen::MatrixX3d& SurfaceIndex::V() const { return impl_->V; }
const Eigen::MatrixX3i& SurfaceIndex::F() const { return impl_->F; }

ClosestPoint SurfaceIndex::closest(const Eigen::Vector3d& p) const {
  const Impl& m = *impl_;
  if (m.F.rows() == 0) return {};
  std::size_t seeds[4];
  double d2[4];
  const std::size_t n = m.centroid_tree->knnSearch(p.data(), 4, seeds, d2);
  ClosestPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const ClosestPoint c = m.exact(static_cast<int>(seeds[i]), p);
    if (c.distance < best.distance) best = c;
  }
  const double r = best.distance + m.max_radius;
  std::vector<std::pair<std::size_t, double>> hits;
  nanoflann::SearchParams sp;
  sp.sorted = false;
  m.centroid_tree->radiusSearch(p.data(), r * r, hits, sp);
  for (const auto& [t, dist2] : hits) {
    // A triangle's points are at least |p - centroid| - radius(t) away.
    if (std::sqrt(dist2) - m.radius[t] >= best.distance) continue;
    const ClosestPoint c = m.exact(static_cast<int>(t), p);
    if (c.distance < best.distance) best = c;
  }
  return best;
}

ClosestPoint SurfaceIndex::closest_vertex(const Eigen::Vector3d& p) const {
  const Impl& m = *impl_;
  std::size_t v;
  double d2;
  m.vertex_tree->knnSearch(p.data(), 1, &v, &d2);
  ClosestPoint c;
  c.point = m.V.row(static_cast<Eigen::Index>(v)).transpose();
  c.distance = std::sqrt(d2);
  c.triangle = m.vertex_triangle[v];
  if (c.triangle >= 0)
    for (int k = 0; k < 3; ++k) c.barycentric(k) = m.F(c.triangle, k) == static_cast<int>(v) ? 1.0 : 0.0;
  return c;
}

std::vector<int> SurfaceIndex::triangles_near(const Eigen::Vector3d& p, double radius) const {
  const Impl& m = *impl_;
  const double r = radius + m.max_radius;
  std::vector<std::pair<std::size_t, double>> hits;
  nanoflann::SearchParams sp;
  sp.sorted = false;
  m.centroid_tree->radiusSearch(p.data(), r * r, hits, sp);
  std::vector<int> out;
  for (const auto& [t, dist2] : hits)
    if (std::sqrt(dist2) - m.radius[t] <= radius) out.push_back(static_cast<int>(t));
  return out;
}

}  // namespace fx
