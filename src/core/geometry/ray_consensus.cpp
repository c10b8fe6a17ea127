#include "core/geometry/ray_consensus.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <cassert>
#include <cmath>
#include <numbers>

namespace fx {

double distance_to_line(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, const Eigen::Vector3d& p) {
  const Eigen::Vector3d v = p - origin;
  return (v - direction * direction.dot(v)).norm();
}

namespace {

double distance_to_ray(const Ray& r, const Eigen::Vector3d& p) { return distance_to_line(r.origin, r.direction, p); }

Eigen::Vector3d least_squares_point(const std::vector<Ray>& rays, const std::vector<char>& use,
                                    const Eigen::Vector3d& prior) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  int n = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (!use[i]) continue;
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - rays[i].direction * rays[i].direction.transpose();
    A += P, b += P * rays[i].origin, ++n;
  }
  // A tiny pull to the prior fixes what the rays leave free (their common direction when they
  // are parallel) without moving what they fix.
  const double lambda = 1e-6 * n;
  A += lambda * Eigen::Matrix3d::Identity();
  b += lambda * prior;
  return A.ldlt().solve(b);
}

}  // namespace

RayConsensus nearest_to_rays(const std::vector<Ray>& rays, const Eigen::Vector3d& prior, const RayConsensusParams& params) {
  assert(params.outlier_distance > 0 && params.min_rays >= 1);
  RayConsensus out;
  out.inlier.assign(rays.size(), 1);
  out.inliers = static_cast<int>(rays.size());
  const double min_sin = std::sin(params.min_angle_deg * std::numbers::pi / 180.0);
  while (out.inliers >= params.min_rays) {
    // Rays that all run nearly parallel fix only a line: its point nearest the prior.
    bool spread = false;
    const Ray* first = nullptr;
    for (std::size_t i = 0; i < rays.size() && !spread; ++i) {
      if (!out.inlier[i]) continue;
      if (!first)
        first = &rays[i];
      else
        spread = first->direction.cross(rays[i].direction).norm() > min_sin;
    }
    out.point = spread ? least_squares_point(rays, out.inlier, prior)
                       : first->origin + first->direction * first->direction.dot(prior - first->origin);
    int worst = -1;
    double worst_distance = params.outlier_distance, sum = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      if (!out.inlier[i]) continue;
      const double d = distance_to_ray(rays[i], out.point);
      sum += d * d;
      if (d > worst_distance) worst_distance = d, worst = static_cast<int>(i);
    }
    if (worst < 0) {
      out.found = true;
      out.rms = std::sqrt(sum / out.inliers);
      return out;
    }
    out.inlier[worst] = 0, --out.inliers;
  }
  return out;
}

}  // namespace fx
