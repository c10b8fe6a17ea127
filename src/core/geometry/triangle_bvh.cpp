#include "core/geometry/triangle_bvh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <exception>
#include <numeric>
#include <thread>

namespace fx {

TriangleBvh::TriangleBvh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int threads) : V_(V), F_(F) {
  // Centroids travel with their triangles' ids: the partitions below read them in order, not
  // through the ids (on a dense scan, random reads were most of the build).
  std::vector<Centroid> items(static_cast<std::size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    items[static_cast<std::size_t>(f)] = {(V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))).transpose() / 3.0,
                                          static_cast<int>(f)};
  nodes_.reserve(2 * F.rows() / 4 + 2);
  if (F.rows() > 0) build(0, static_cast<int>(F.rows()), items, nodes_, std::max(1, threads));
  order_.resize(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) order_[i] = items[i].face;
  corners_.resize(3 * order_.size());
  for (std::size_t i = 0; i < order_.size(); ++i)
    for (int k = 0; k < 3; ++k) corners_[3 * i + static_cast<std::size_t>(k)] = V.row(F(order_[i], k)).transpose();
}

int TriangleBvh::build(int begin, int end, std::vector<Centroid>& items, std::vector<Node>& nodes, int threads) const {
  const int index = static_cast<int>(nodes.size());
  nodes.push_back({});
  Eigen::Vector3d clo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), chi = -clo;
  for (int i = begin; i < end; ++i) {
    clo = clo.cwiseMin(items[static_cast<std::size_t>(i)].c);
    chi = chi.cwiseMax(items[static_cast<std::size_t>(i)].c);
  }
  const int n = end - begin;
  int axis;
  (chi - clo).maxCoeff(&axis);
  if (n <= 4 || chi[axis] - clo[axis] <= 0) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (int i = begin; i < end; ++i)
      for (int k = 0; k < 3; ++k) {
        lo = lo.cwiseMin(V_.row(F_(items[static_cast<std::size_t>(i)].face, k)).transpose());
        hi = hi.cwiseMax(V_.row(F_(items[static_cast<std::size_t>(i)].face, k)).transpose());
      }
    nodes[index].lo = lo;
    nodes[index].hi = hi;
    nodes[index].first = begin;
    nodes[index].count = n;
    return index;
  }
  const int mid = begin + n / 2;
  // The same comparisons on the same sequence as over the ids before: the same tree (ties
  // broken otherwise moved the template's landmarks by 1e-6 cm, which the fit amplifies).
  std::nth_element(items.begin() + begin, items.begin() + mid, items.begin() + end,
                   [axis](const Centroid& a, const Centroid& b) { return a.c[axis] < b.c[axis]; });
  // Below this many triangles a thread costs more than it saves.
  constexpr int kParallelTriangles = 1 << 16;
  int left, right;
  if (threads > 1 && n >= kParallelTriangles) {
    std::vector<Node> right_nodes;
    right_nodes.reserve(static_cast<std::size_t>(end - mid) / 2 + 2);
    std::exception_ptr error;
    std::thread other([&] {
      try {
        build(mid, end, items, right_nodes, threads / 2);
      } catch (...) {
        error = std::current_exception();
      }
    });
    try {
      left = build(begin, mid, items, nodes, threads - threads / 2);
    } catch (...) {
      other.join();
      throw;
    }
    other.join();
    if (error) std::rethrow_exception(error);
    // The right subtree follows the left in preorder: its inner nodes' child indices shift.
    right = static_cast<int>(nodes.size());
    for (Node& node : right_nodes)
      if (node.count == 0) node.first += right;
    nodes.insert(nodes.end(), right_nodes.begin(), right_nodes.end());
  } else {
    left = build(begin, mid, items, nodes, 1);
    right = build(mid, end, items, nodes, 1);
  }
  // An inner node's box is its children's union: every corner is read once, at the leaves.
  nodes[index].lo = nodes[left].lo.cwiseMin(nodes[right].lo);
  nodes[index].hi = nodes[left].hi.cwiseMax(nodes[right].hi);
  nodes[index].first = right;
  return index;
}

namespace {
constexpr double kEdgeTolerance = 1e-12;

// Slab test; returns the entry distance or +inf when the box is missed within [t_min, t_max].
double box_entry(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& o,
                 const Eigen::Vector3d& inv_d, double t_min, double t_max) {
  for (int a = 0; a < 3; ++a) {
    // A ray parallel to the slabs (a direction component of +0 or -0, inv_d = ±inf) meets the
    // box iff its origin lies between them, faces included. Left to the product, an origin on a
    // face gives 0 * inf = NaN and, with -0, a slab [NaN, -inf] that misses the box.
    if (std::isinf(inv_d[a])) {
      if (o[a] < lo[a] || o[a] > hi[a]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double t0 = (lo[a] - o[a]) * inv_d[a], t1 = (hi[a] - o[a]) * inv_d[a];
    if (t0 > t1) std::swap(t0, t1);
    t_min = std::max(t_min, t0);
    t_max = std::min(t_max, t1);
    if (t_min > t_max) return std::numeric_limits<double>::infinity();
  }
  return t_min;
}
}  // namespace

template <bool AnyHit>
std::optional<RayHit> TriangleBvh::traverse(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                                            double t_max) const {
  if (nodes_.empty()) return std::nullopt;
  const Eigen::Vector3d inv_d = d.cwiseInverse();
  std::optional<RayHit> best;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (box_entry(node.lo, node.hi, o, inv_d, t_min, t_max) == std::numeric_limits<double>::infinity()) continue;
    if (node.count == 0) {
      const int left = static_cast<int>(&node - nodes_.data()) + 1;
      stack[top++] = node.first;
      stack[top++] = left;
      continue;
    }
    for (int i = node.first; i < node.first + node.count; ++i) {
      const int f = order_[i];
      const std::size_t corner = 3 * static_cast<std::size_t>(i);
      const Eigen::Vector3d& a = corners_[corner];
      const Eigen::Vector3d& b = corners_[corner + 1];
      const Eigen::Vector3d& c = corners_[corner + 2];
      const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
      const double det = e1.dot(p);
      if (det == 0) continue;
      const double inv = 1.0 / det;
      const Eigen::Vector3d s = o - a;
      const double u = s.dot(p) * inv;
      // Barycentric bounds widened by kEdgeTolerance: a ray through an edge two triangles share,
      // or through a vertex, can round to just outside all of them (Möller & Trumbore 1997 test
      // exactly; on a turned grid 321 of 4,406 such rays missed). The error grows with the
      // origin's distance over the triangle's size; Woop, Benthin & Wald 2013 ("Watertight
      // ray/triangle intersection") is the exact alternative should 1e-12 ever not do.
      if (u < -kEdgeTolerance || u > 1 + kEdgeTolerance) continue;
      const Eigen::Vector3d q = s.cross(e1);
      const double v = d.dot(q) * inv;
      if (v < -kEdgeTolerance || u + v > 1 + kEdgeTolerance) continue;
      const double t = e2.dot(q) * inv;
      if (t <= t_min || t >= t_max) continue;
      best = RayHit{f, t, Eigen::Vector3d(1 - u - v, u, v)};
      if constexpr (AnyHit) return best;
      t_max = t;
    }
  }
  return best;
}

std::optional<RayHit> TriangleBvh::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min,
                                             double t_max) const {
  return traverse<false>(origin, direction, t_min, t_max);
}

namespace {
double box_distance2(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& p) {
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double e = std::max({lo[a] - p[a], p[a] - hi[a], 0.0});
    d2 += e * e;
  }
  return d2;
}
}  // namespace

ClosestPoint TriangleBvh::closest(const Eigen::Vector3d& p, double max_distance,
                                  const std::function<bool(int)>& accept) const {
  ClosestPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  if (nodes_.empty()) return best;
  double bound2 = max_distance * max_distance;  // inf stays inf
  double best_centroid2 = std::numeric_limits<double>::infinity();
  struct Entry {
    int node;
    double d2;
  };
  Entry stack[128];
  int top = 0;
  if (const double d2 = box_distance2(nodes_[0].lo, nodes_[0].hi, p); d2 <= bound2) stack[top++] = {0, d2};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 > bound2) continue;
    const Node& node = nodes_[e.node];
    if (node.count == 0) {
      const int left = e.node + 1, right = node.first;
      const double dl = box_distance2(nodes_[left].lo, nodes_[left].hi, p);
      const double dr = box_distance2(nodes_[right].lo, nodes_[right].hi, p);
      // The nearer child goes on top, so it is searched first and tightens the bound.
      const Entry near{dl <= dr ? left : right, std::min(dl, dr)}, far{dl <= dr ? right : left, std::max(dl, dr)};
      assert(top + 2 <= 128);
      if (far.d2 <= bound2) stack[top++] = far;
      if (near.d2 <= bound2) stack[top++] = near;
      continue;
    }
    for (int i = node.first; i < node.first + node.count; ++i) {
      const int f = order_[i];
      if (accept && !accept(f)) continue;
      const std::size_t corner = 3 * static_cast<std::size_t>(i);
      const Eigen::Vector3d& a = corners_[corner];
      const Eigen::Vector3d& b = corners_[corner + 1];
      const Eigen::Vector3d& c3 = corners_[corner + 2];
      const ClosestPoint c = closest_point_on_triangle(p, a, b, c3);
      if (c.distance * c.distance > bound2) continue;
      // Triangles sharing the closest point (an edge or a corner) tie: the one whose centroid
      // is nearest wins, so the choice depends on the geometry, not on the tree's order.
      const double centroid2 = ((a + b + c3) / 3.0 - p).squaredNorm();
      const double tie = 1e-12 * (1.0 + c.distance);
      if (best.triangle < 0 || c.distance < best.distance - tie ||
          (c.distance <= best.distance + tie && centroid2 < best_centroid2)) {
        best = c;
        best.triangle = f;
        best_centroid2 = centroid2;
        bound2 = c.distance * c.distance;
      }
    }
  }
  return best;
}

bool TriangleBvh::occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min,
                           double t_max) const {
  return traverse<true>(origin, direction, t_min, t_max).has_value();
}

}  // namespace fx
