// facexfer — one review picture per target: what was found, what was fitted, how well, and
// every transferred expression.
#pragma once

#include "core/landmarks.h"
#include "render/camera.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace fx::detect {

struct PreviewInput {
  std::string title;                           //!< first line of the sheet (target name, key metrics)
  const Eigen::MatrixX3d* target_V = nullptr;  //!< cleaned target, its frame
  //! Its triangles.
  const Eigen::MatrixX3i* target_F = nullptr;
  //! Drawn on the target panel (may be null).
  const LandmarkSet* target_landmarks = nullptr;
  const Eigen::MatrixX3d* fitted_V = nullptr;  //!< fitted neutral (template topology)
  //! The template's triangles.
  const Eigen::MatrixX3i* fitted_F = nullptr;
  const std::vector<char>* skin = nullptr;  //!< per fitted vertex: framed and heat-mapped
  //! Per fitted triangle: the linear RGB of its material (sclera, iris, teeth, …). Null: only the
  //! skin is drawn, in the renderer's skin tone.
  const Eigen::MatrixX3d* triangle_colour = nullptr;
  //! With triangle_colour, per fitted triangle: drawn or not (see-through shells, dropped groups).
  const std::vector<char>* triangle_drawn = nullptr;
  Eigen::VectorXd distance;   //!< per fitted vertex: distance to the target (target units); NaN: none
  double distance_scale = 1;  //!< distance shown as the top of the colour scale (target units)
  //! Thumbnail labels.
  std::vector<std::string> expression_names;
  std::vector<const Eigen::MatrixX3d*> expressions;  //!< fitted topology, one per name
  //! A line over the distance panel: what a viewer sees inside-out (e.g. the review's figure).
  std::string visible_note;
  //! The face to frame (target frame); without a radius the whole fitted skin is framed.
  render::FaceView view;
};

struct PreviewParams {
  int panel = 384;  //!< px: target, fitted and heat-map panels
  int thumb = 128;  //!< px: expression thumbnails
  int columns = 9;  //!< thumbnails per row
  //! Targets with more triangles are drawn from a vertex-clustered stand-in of about this many.
  int target_triangles = 200000;
};

//! Renders the sheet (OSMesa) and writes it as PNG atomically: top row the target with its
//! landmarks and names, the fitted neutral, and a heat map of the fitted skin's distance to the
//! target with a colour scale in the target's units; then a contact sheet of the expressions.
//! Throws InvalidInputError when target_V, target_F, fitted_V, fitted_F or skin is null, or
//! triangle_colour / triangle_drawn do not have one row per fitted triangle,
//! RenderError when rendering fails, IoError when writing fails.
void write_preview_png(const PreviewInput& in, const std::string& path, const PreviewParams& params = {});

}  // namespace fx::detect
