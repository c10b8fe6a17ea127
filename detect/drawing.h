// facexfer — drawing and PNG encoding shared by the review pictures (internal to detect/: it
// exposes OpenCV types, so it is not installed).
#pragma once

#include "render/offscreen_renderer.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <string>

namespace fx::detect::internal {

//! The render's colour image as an OpenCV BGR image (a copy).
cv::Mat to_bgr(const render::Render& r);

//! The pixel a projected point (x right, y down, pixel centres at .5) falls in.
cv::Point pixel_of(const Eigen::Vector2d& p);

//! Text with a dark outline, readable on any background (BGR colour).
void outlined_text(cv::Mat& img, const std::string& text, cv::Point at, double scale,
                   const cv::Scalar& colour = {235, 235, 235});

//! Encodes `img` (BGR or grey) as PNG and writes it atomically. Throws IoError naming `path`.
void write_png(const cv::Mat& img, const std::string& path);

}  // namespace fx::detect::internal
