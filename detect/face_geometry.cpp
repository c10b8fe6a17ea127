#include "detect/face_geometry.h"

#include "core/geometry/vertex_clustering.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace fx::detect::internal {

using render::Render;

// A point dlib puts at the edge of an opening (eye corners, lips) may land a pixel inside it and
// back-project into the socket behind, a centimetre deep. Such a point moves to the nearest pixel
// within `radius` px whose depth is within `step` of the nearest surface there: the rim.
Eigen::Vector2d onto_rim(const Render& r, const Eigen::Vector2d& p, int radius, double step) {
  const int px = static_cast<int>(std::floor(p.x())), py = static_cast<int>(std::floor(p.y()));
  if (px < 0 || py < 0 || px >= r.width || py >= r.height) return p;
  float nearest = std::numeric_limits<float>::infinity();
  for (int y = std::max(0, py - radius); y <= std::min(r.height - 1, py + radius); ++y)
    for (int x = std::max(0, px - radius); x <= std::min(r.width - 1, px + radius); ++x) nearest = std::min(nearest, r.depth_at(x, y));
  if (!std::isfinite(nearest) || r.depth_at(px, py) <= nearest + step) return p;
  Eigen::Vector2d best = p;
  double best_d = std::numeric_limits<double>::infinity();
  for (int y = std::max(0, py - radius); y <= std::min(r.height - 1, py + radius); ++y)
    for (int x = std::max(0, px - radius); x <= std::min(r.width - 1, px + radius); ++x) {
      if (r.depth_at(x, y) > nearest + step) continue;
      const Eigen::Vector2d q(x + 0.5, y + 0.5);
      const double d = (q - p).squaredNorm();
      if (d < best_d) best_d = d, best = q;
    }
  return best;
}

// Directions on the unit sphere: 6 axes first, then 12 edge and 8 corner diagonals.
std::vector<Eigen::Vector3d> search_directions(bool axes_only) {
  std::vector<Eigen::Vector3d> dirs;
  for (int a = 0; a < 3; ++a)
    for (int s : {1, -1}) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d(a) = s;
      dirs.push_back(d);
    }
  if (axes_only) return dirs;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z) {
        const int nonzero = (x != 0) + (y != 0) + (z != 0);
        if (nonzero >= 2) dirs.push_back(Eigen::Vector3d(x, y, z).normalized());
      }
  return dirs;
}

std::vector<Eigen::Vector3d> up_vectors(const Eigen::Vector3d& dir, int count) {
  const Eigen::Vector3d base = dir.unitOrthogonal();
  std::vector<Eigen::Vector3d> ups;
  for (int i = 0; i < count; ++i) ups.push_back(Eigen::AngleAxisd(2 * std::numbers::pi * i / count, dir) * base);
  return ups;
}

// Geometric median (Weiszfeld), started from the component-wise median.
Eigen::Vector3d geometric_median(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d m;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> c;
    for (const auto& p : pts) c.push_back(p(a));
    std::nth_element(c.begin(), c.begin() + c.size() / 2, c.end());
    m(a) = c[c.size() / 2];
  }
  for (int it = 0; it < 50; ++it) {
    Eigen::Vector3d num = Eigen::Vector3d::Zero();
    double den = 0;
    for (const auto& p : pts) {
      const double w = 1.0 / std::max((p - m).norm(), 1e-12);
      num += w * p;
      den += w;
    }
    const Eigen::Vector3d next = num / den;
    if ((next - m).norm() < 1e-12) break;
    m = next;
  }
  return m;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}


// Where the eye is an opening into a socket (eyeballs removed, or never modelled), the eye's
// outline is the rim of a pocket that the depth image shows far behind the lids. On untextured
// renders dlib draws the eye a few millimetres high, on the upper-lid fold; the pocket's rim is
// where the lids really meet. Replaces the six points of one eye (corners `a`, `b`, upper lid
// `up1`, `up2`, lower lid `lo1`, `lo2`, each pair ordered from a to b) by the pocket's ends and
// its upper/lower rim at 1/3 and 2/3 of the way. Leaves them when no pocket of plausible size is
// found near dlib's eye (eyes closed, eyeballs in place).
void snap_eye_to_opening(const Render& r, FaceDetection2D& d, std::array<int, 6> ids, double depth_step,
                         const LandmarkParams& params) {
  const auto [a, up1, up2, b, lo2, lo1] = ids;
  const Eigen::Vector2d pa = d.points.row(a).transpose(), pb = d.points.row(b).transpose();
  const double w = (pb - pa).norm();
  if (w < 6) return;
  const Eigen::Vector2d u = (pb - pa) / w, v(-u.y(), u.x());  // v points down in the image
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int k : ids) c += d.points.row(k).transpose();
  c /= 6;
  const double half_u = (0.5 + params.corner_search) * w, half_v = 0.7 * w;
  const int x0 = std::max(0, static_cast<int>(c.x() - half_u - half_v)), x1 = std::min(r.width - 1, static_cast<int>(c.x() + half_u + half_v));
  const int y0 = std::max(0, static_cast<int>(c.y() - half_u - half_v)), y1 = std::min(r.height - 1, static_cast<int>(c.y() + half_u + half_v));
  const int W = x1 - x0 + 1, H = y1 - y0 + 1;
  auto in_roi = [&](int x, int y) {
    const Eigen::Vector2d q(x + 0.5, y + 0.5);
    return std::abs((q - c).dot(u)) <= half_u && std::abs((q - c).dot(v)) <= half_v;
  };
  std::vector<double> depths;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (in_roi(x, y) && std::isfinite(r.depth_at(x, y))) depths.push_back(r.depth_at(x, y));
  if (depths.size() < 32) return;
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 4, depths.end());
  const double reference = depths[depths.size() / 4];  // lids, brow and cheek: the front of the ROI
  std::vector<char> deep(static_cast<std::size_t>(W) * H, 0);
  auto at = [&](std::vector<char>& m, int x, int y) -> char& { return m[static_cast<std::size_t>(y - y0) * W + (x - x0)]; };
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) at(deep, x, y) = in_roi(x, y) && r.depth_at(x, y) > reference + depth_step;
  // The pocket: grown from the deepest pixel near dlib's eye centre over deep pixels whose depth
  // changes smoothly (the socket floor); the lids rise by a jump, which stops the growth.
  int sx = -1, sy = -1;
  double deepest = -std::numeric_limits<double>::infinity();
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (at(deep, x, y) && (Eigen::Vector2d(x + 0.5, y + 0.5) - c).norm() < 0.4 * w && r.depth_at(x, y) > deepest)
        deepest = r.depth_at(x, y), sx = x, sy = y;
  if (sx < 0) return;
  const double smooth = params.pocket_smoothness * depth_step;
  std::vector<char> mark(deep.size(), 0);
  std::vector<std::pair<int, int>> stack{{sx, sy}}, region;
  at(mark, sx, sy) = 1;
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    stack.pop_back();
    region.emplace_back(x, y);
    for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int nx = x + dx, ny = y + dy;
      if (nx < x0 || ny < y0 || nx > x1 || ny > y1 || at(mark, nx, ny) || !at(deep, nx, ny)) continue;
      if (std::abs(r.depth_at(nx, ny) - r.depth_at(x, y)) > smooth) continue;
      at(mark, nx, ny) = 1, stack.emplace_back(nx, ny);
    }
  }
  double tmin = std::numeric_limits<double>::infinity(), tmax = -tmin;
  for (const auto& [x, y] : region) {
    const double t = (Eigen::Vector2d(x + 0.5, y + 0.5) - c).dot(u);
    tmin = std::min(tmin, t), tmax = std::max(tmax, t);
  }
  const double width = tmax - tmin;
  if (region.size() < 12 || width < 0.5 * w || width > 1.8 * w) return;
  // Rim point: from a pocket pixel, step along `dir` until the raw deep mask ends.
  auto rim = [&](Eigen::Vector2d q, const Eigen::Vector2d& dir) {
    for (int step = 0; step < 6; ++step) {
      const Eigen::Vector2d n = q + dir;
      const int nx = static_cast<int>(std::floor(n.x())), ny = static_cast<int>(std::floor(n.y()));
      if (nx < x0 || ny < y0 || nx > x1 || ny > y1 || !at(deep, nx, ny)) return n;
      q = n;
    }
    return q;
  };
  // Corners: mean of the pocket pixels within a pixel of each end, then out to the rim.
  auto end_point = [&](double t_end, double sign) {
    Eigen::Vector2d s = Eigen::Vector2d::Zero();
    int n = 0;
    for (const auto& [x, y] : region) {
      const Eigen::Vector2d q(x + 0.5, y + 0.5);
      if (std::abs((q - c).dot(u) - t_end) <= 1.0) s += q, ++n;
    }
    return rim(s / n, sign * u);
  };
  // Lid points: the pocket's extreme along ±v in the column at fraction f from corner a.
  auto lid_point = [&](double f, double sign) {
    const double t = tmin + f * width;
    std::optional<Eigen::Vector2d> e;
    double ext = -std::numeric_limits<double>::infinity();
    for (const auto& [x, y] : region) {
      const Eigen::Vector2d q(x + 0.5, y + 0.5);
      if (std::abs((q - c).dot(u) - t) > 0.75) continue;
      const double h = sign * (q - c).dot(v);
      if (h > ext) ext = h, e = q;
    }
    return e ? rim(*e, sign * v) : Eigen::Vector2d(c + u * t);
  };

  // The pocket tapers into a slit at each end; the lids meet where it is still a fraction of its
  // full height (the slit's tail would put the corner a few pixels too far out).
  const int bins = static_cast<int>(std::ceil(width)) + 1;
  std::vector<double> lo(bins, std::numeric_limits<double>::infinity()), hi(bins, -std::numeric_limits<double>::infinity());
  for (const auto& [x, y] : region) {
    const Eigen::Vector2d q(x + 0.5, y + 0.5);
    const int bin = std::clamp(static_cast<int>((q - c).dot(u) - tmin), 0, bins - 1);
    lo[bin] = std::min(lo[bin], (q - c).dot(v));
    hi[bin] = std::max(hi[bin], (q - c).dot(v));
  }
  double tallest = 0;
  for (int i = 0; i < bins; ++i) tallest = std::max(tallest, hi[i] - lo[i]);
  int first = 0, last = bins - 1;
  while (first < last && hi[first] - lo[first] < params.corner_height_fraction * tallest) ++first;
  while (last > first && hi[last] - lo[last] < params.corner_height_fraction * tallest) --last;
  d.points.row(a) = end_point(tmin + first, -1).transpose();
  d.points.row(b) = end_point(tmin + last, +1).transpose();
  d.points.row(up1) = lid_point(1.0 / 3, -1).transpose();
  d.points.row(up2) = lid_point(2.0 / 3, -1).transpose();
  d.points.row(lo1) = lid_point(1.0 / 3, +1).transpose();
  d.points.row(lo2) = lid_point(2.0 / 3, +1).transpose();
}

std::unique_ptr<render::OffscreenRenderer> search_stand_in(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                                           int max_triangles) {
  if (F.rows() <= max_triangles) return nullptr;
  const ClusteredMesh coarse = cluster_vertices(V, F, {.target_triangles = max_triangles});
  return std::make_unique<render::OffscreenRenderer>(coarse.V, coarse.F);
}

}  // namespace fx::detect::internal
