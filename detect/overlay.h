// facexfer — review images of landmarks: a render with points drawn and named, and its depth.
#pragma once

#include "render/offscreen_renderer.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace fx::detect {

struct OverlayPoint {
  Eigen::Vector2d pixel;              //!< x right, y down, pixel centres at .5
  std::string label;                  //!< drawn next to the point when non-empty
  Eigen::Vector3i colour{0, 255, 0};  //!< RGB
};

//! A line of the picture's legend: a dot of `colour` and what it marks.
struct LegendEntry {
  std::string text;
  Eigen::Vector3i colour{235, 235, 235};  //!< RGB
};

//! Encodes the render's colour image with the points (marks and labels scaled to the image
//! width) and the `legend`, one line each at the top left, as PNG and writes it atomically.
//! Throws IoError when writing fails, InvalidInputError when the render has no colour image.
void write_overlay_png(const render::Render& render, const std::vector<OverlayPoint>& points, const std::string& path,
                       const std::vector<LegendEntry>& legend = {});

//! Writes the render's depth as an 8-bit PNG (near = bright, background black), normalised to
//! the depth range of the central half of the image: a quick look at sockets, holes and creases.
//! Throws InvalidInputError when the render has no depth image, IoError when writing fails.
void write_depth_png(const render::Render& render, const std::string& path);

}  // namespace fx::detect
