// facexfer — pinhole / orthographic camera shared by the renderer and back-projection.
#pragma once

#include <Eigen/Core>

namespace fx::render {

//! A camera looking from `eye` at `target`. Image coordinates: x to the right, y down, in
//! pixels; pixel (i, j) covers [i, i+1) × [j, j+1), so its centre is (i + 0.5, j + 0.5).
struct Camera {
  //! World position of the camera.
  Eigen::Vector3d eye = Eigen::Vector3d(0, 0, 1);
  //! World point at the image centre (≠ eye).
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  //! Image-up hint (made orthogonal in axes()).
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  bool orthographic = false;
  //! In degrees.
  double vertical_fov_deg = 20.0;  //!< perspective only
  double ortho_height = 1.0;       //!< orthographic only: world units spanned vertically
  double near_plane = 0.01;        //!< world units, > 0
  double far_plane = 100.0;        //!< world units
  //! Image size in pixels.
  int width = 512;
  int height = 512;

  //! Orthonormal camera frame: right, true up, forward (from eye towards target); when
  //! `up` is parallel to the view, right is an arbitrary perpendicular.
  Eigen::Matrix3d axes() const;
  //! World → camera (OpenGL convention: camera looks down −Z).
  Eigen::Matrix4d view_matrix() const;
  //! Camera → clip (OpenGL convention).
  Eigen::Matrix4d projection_matrix() const;
  //! Pixel coordinates of a world point (x right, y down); z of the result is its depth along
  //! the forward axis (world units). Perspective: meaningful only for points in front (z > 0).
  Eigen::Vector3d project(const Eigen::Vector3d& world) const;
  //! Ray through image point (x, y) in pixels (subpixel allowed): origin and unit direction in
  //! world space (parallel rays from the image plane through `eye` when orthographic).
  void pixel_ray(double x, double y, Eigen::Vector3d& origin, Eigen::Vector3d& direction) const;
};

struct FramingParams {
  //! In degrees.
  double vertical_fov_deg = 20.0;  //!< a long lens, as in photos that face detectors know
  //! Fraction of the image height the framed sphere spans (1 = touches top and bottom), > 0.
  double fill = 0.9;
  //! An orthographic camera instead of a perspective one.
  bool orthographic = false;
  //! Image size in pixels.
  int width = 512;
  int height = 512;
};

//! Camera looking along `view_direction` (from the camera towards the object; any length) with
//! image-up `up`, framing the sphere (center, radius in world units); near/far planes enclose the
//! sphere. Precondition: radius > 0 and params.fill > 0 (asserted).
Camera frame_sphere(const Eigen::Vector3d& center, double radius, const Eigen::Vector3d& view_direction,
                    const Eigen::Vector3d& up, const FramingParams& params = {});

//! frame_sphere around the bounding sphere of the finite rows of V (box centre, half diagonal;
//! a tiny radius for a single point or none).
Camera frame_points(const Eigen::MatrixX3d& V, const Eigen::Vector3d& view_direction, const Eigen::Vector3d& up,
                    const FramingParams& params = {});

//! How to look at a face: from where, which way up, and the sphere around it (radius 0 when
//! unknown: then whatever points are given are framed instead).
struct FaceView {
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();  //!< camera → face
  //! Image up.
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  //! Centre of the face sphere, world units.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  //! Radius of the face sphere, world units; 0: unknown.
  double radius = 0;
};

//! frame_sphere around the view's sphere when its radius is known, else frame_points(fallback).
Camera frame_view(const FaceView& view, const Eigen::MatrixX3d& fallback, const FramingParams& params = {});

}  // namespace fx::render
