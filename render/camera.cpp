#include "render/camera.h"

#include "core/geometry/bounding_box.h"

#include <Eigen/Geometry>

#include <cassert>
#include <cmath>
#include <numbers>

namespace fx::render {

Eigen::Matrix3d Camera::axes() const {
  const Eigen::Vector3d forward = (target - eye).normalized();
  Eigen::Vector3d right = forward.cross(up);
  if (right.squaredNorm() < 1e-24) right = forward.unitOrthogonal();  // up parallel to forward
  right.normalize();
  const Eigen::Vector3d true_up = right.cross(forward);
  Eigen::Matrix3d a;
  a.col(0) = right;
  a.col(1) = true_up;
  a.col(2) = forward;
  return a;
}

Eigen::Matrix4d Camera::view_matrix() const {
  const Eigen::Matrix3d a = axes();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = a.col(0).transpose();
  m.block<1, 3>(1, 0) = a.col(1).transpose();
  m.block<1, 3>(2, 0) = -a.col(2).transpose();
  m.block<3, 1>(0, 3) = -m.block<3, 3>(0, 0) * eye;
  return m;
}

Eigen::Matrix4d Camera::projection_matrix() const {
  const double aspect = static_cast<double>(width) / height;
  const double n = near_plane, f = far_plane;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  if (orthographic) {
    const double top = ortho_height / 2, right = top * aspect;
    p(0, 0) = 1 / right;
    p(1, 1) = 1 / top;
    p(2, 2) = -2 / (f - n);
    p(2, 3) = -(f + n) / (f - n);
    p(3, 3) = 1;
  } else {
    const double t = 1 / std::tan(vertical_fov_deg * std::numbers::pi / 360.0);
    p(0, 0) = t / aspect;
    p(1, 1) = t;
    p(2, 2) = -(f + n) / (f - n);
    p(2, 3) = -2 * f * n / (f - n);
    p(3, 2) = -1;
  }
  return p;
}

Eigen::Vector3d Camera::project(const Eigen::Vector3d& world) const {
  const Eigen::Matrix3d a = axes();
  const Eigen::Vector3d c = a.transpose() * (world - eye);  // right, up, forward coordinates
  double nx, ny;
  if (orthographic) {
    const double top = ortho_height / 2, right = top * width / height;
    nx = c.x() / right;
    ny = c.y() / top;
  } else {
    const double t = 1 / std::tan(vertical_fov_deg * std::numbers::pi / 360.0);
    nx = t * height / width * c.x() / c.z();
    ny = t * c.y() / c.z();
  }
  return {(nx + 1) * 0.5 * width, (1 - ny) * 0.5 * height, c.z()};
}

void Camera::pixel_ray(double x, double y, Eigen::Vector3d& origin, Eigen::Vector3d& direction) const {
  const Eigen::Matrix3d a = axes();
  const double nx = 2 * x / width - 1, ny = 1 - 2 * y / height;
  if (orthographic) {
    const double top = ortho_height / 2, right = top * width / height;
    origin = eye + a.col(0) * (nx * right) + a.col(1) * (ny * top);
    direction = a.col(2);
  } else {
    const double t = std::tan(vertical_fov_deg * std::numbers::pi / 360.0);
    origin = eye;
    direction = (a.col(2) + a.col(0) * (nx * t * width / height) + a.col(1) * (ny * t)).normalized();
  }
}

Camera frame_sphere(const Eigen::Vector3d& center, double radius, const Eigen::Vector3d& view_direction,
                    const Eigen::Vector3d& up, const FramingParams& params) {
  assert(radius > 0 && params.fill > 0);
  Camera c;
  c.width = params.width;
  c.height = params.height;
  c.up = up;
  c.orthographic = params.orthographic;
  c.vertical_fov_deg = params.vertical_fov_deg;
  c.target = center;
  const Eigen::Vector3d d = view_direction.normalized();
  double distance;
  if (params.orthographic) {
    c.ortho_height = 2 * radius / params.fill;
    distance = 3 * radius;
  } else {
    // The sphere's silhouette spans `fill` of the vertical field of view.
    const double half = std::atan(params.fill * std::tan(params.vertical_fov_deg * std::numbers::pi / 360.0));
    distance = radius / std::sin(half);
  }
  c.eye = center - d * distance;
  c.near_plane = std::max(distance - radius * 1.05, distance * 1e-3);
  c.far_plane = distance + radius * 1.05;
  return c;
}

Camera frame_points(const Eigen::MatrixX3d& V, const Eigen::Vector3d& view_direction, const Eigen::Vector3d& up,
                    const FramingParams& params) {
  const BoundingBox b = bounding_box(V);
  const double r = std::max(b.diagonal() / 2, 1e-12);
  return frame_sphere(b.center(), r, view_direction, up, params);
}

Camera frame_view(const FaceView& view, const Eigen::MatrixX3d& fallback, const FramingParams& params) {
  if (view.radius > 0) return frame_sphere(view.center, view.radius, view.direction, view.up, params);
  return frame_points(fallback, view.direction, view.up, params);
}

}  // namespace fx::render
