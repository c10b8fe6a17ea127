// back_project: a pixel of a rendered id image back to the surface point it shows.
#include "render/offscreen_renderer.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace fx::render {

namespace {
// Ray/plane intersection with triangle f; barycentrics may fall outside the triangle.
bool ray_plane(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int f, const Eigen::Vector3d& o,
               const Eigen::Vector3d& d, double& t, Eigen::Vector3d& bary) {
  const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return false;
  const Eigen::Vector3d s = o - a, q = s.cross(e1);
  const double u = s.dot(p) / det, v = d.dot(q) / det;
  t = e2.dot(q) / det;
  bary = Eigen::Vector3d(1 - u - v, u, v);
  return true;
}

// Closest point of triangle f's plane point `bary` inside the triangle (clamped barycentrics).
Eigen::Vector3d clamp_barycentric(Eigen::Vector3d b) {
  b = b.cwiseMax(0.0);
  const double s = b.sum();
  return s > 0 ? Eigen::Vector3d(b / s) : Eigen::Vector3d(1.0 / 3, 1.0 / 3, 1.0 / 3);
}
}  // namespace

std::optional<SurfacePoint> back_project(const Render& r, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, double x,
                                         double y) {
  const int px = static_cast<int>(std::floor(x)), py = static_cast<int>(std::floor(y));
  if (px < 0 || py < 0 || px >= r.width || py >= r.height) return std::nullopt;
  const int centre = r.triangle_at(px, py);
  if (centre < 0) return std::nullopt;
  Eigen::Vector3d o, d;
  r.camera.pixel_ray(x, y, o, d);
  // The pixel's own triangle first, then its neighbours' (the exact ray may cross an edge).
  std::array<int, 9> candidates{};
  int count = 0;
  candidates[count++] = centre;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int qx = px + dx, qy = py + dy;
      if ((dx || dy) && qx >= 0 && qy >= 0 && qx < r.width && qy < r.height) {
        const int t = r.triangle_at(qx, qy);
        if (t >= 0 && std::find(candidates.begin(), candidates.begin() + count, t) == candidates.begin() + count)
          candidates[count++] = t;
      }
    }
  SurfacePoint best;
  double best_outside = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count; ++i) {
    double t;
    Eigen::Vector3d b;
    if (!ray_plane(V, F, candidates[i], o, d, t, b)) continue;
    const double outside = -std::min(0.0, b.minCoeff());  // 0 when the hit is inside
    if (outside < best_outside) {
      best_outside = outside;
      best.triangle = candidates[i];
      best.barycentric = clamp_barycentric(b);
      if (outside == 0) break;
    }
  }
  if (best.triangle < 0) return std::nullopt;
  const int f = best.triangle;
  best.position = best.barycentric(0) * V.row(F(f, 0)).transpose() + best.barycentric(1) * V.row(F(f, 1)).transpose() +
                  best.barycentric(2) * V.row(F(f, 2)).transpose();
  return best;
}

}  // namespace fx::render
