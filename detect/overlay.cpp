#include "detect/overlay.h"

#include "core/errors.h"
#include "detect/drawing.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fx::detect {

void write_overlay_png(const render::Render& r, const std::vector<OverlayPoint>& points, const std::string& path,
                       const std::vector<LegendEntry>& legend) {
  if (r.rgb.empty()) throw InvalidInputError(path + ": the render has no colour image to draw on");
  cv::Mat bgr = internal::to_bgr(r);
  const double scale = r.width / 512.0;  // marks and labels grow with the image
  for (const auto& p : points) {
    const cv::Point c = internal::pixel_of(p.pixel);
    const cv::Scalar colour(p.colour.z(), p.colour.y(), p.colour.x());
    cv::circle(bgr, c, std::max(2, static_cast<int>(3 * scale)), colour, cv::FILLED, cv::LINE_AA);
    if (!p.label.empty())
      cv::putText(bgr, p.label, c + cv::Point(5, -4), cv::FONT_HERSHEY_SIMPLEX, 0.35 * scale, colour, 1, cv::LINE_AA);
  }
  const int line = std::max(12, static_cast<int>(18 * scale)), dot = std::max(3, static_cast<int>(5 * scale));
  for (std::size_t k = 0; k < legend.size(); ++k) {
    const cv::Point at(line / 2 + dot, line * static_cast<int>(k + 1));
    const cv::Scalar colour(legend[k].colour.z(), legend[k].colour.y(), legend[k].colour.x());
    cv::circle(bgr, at - cv::Point(0, line / 3), dot, colour, cv::FILLED, cv::LINE_AA);
    internal::outlined_text(bgr, legend[k].text, at + cv::Point(2 * dot, 0), 0.45 * scale, colour);
  }
  internal::write_png(bgr, path);
}

void write_depth_png(const render::Render& r, const std::string& path) {
  if (r.depth.empty()) throw InvalidInputError(path + ": the render has no depth image");
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (int y = r.height / 4; y < 3 * r.height / 4; ++y)
    for (int x = r.width / 4; x < 3 * r.width / 4; ++x)
      if (std::isfinite(r.depth_at(x, y))) lo = std::min(lo, r.depth_at(x, y)), hi = std::max(hi, r.depth_at(x, y));
  cv::Mat img(r.height, r.width, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      const float d = r.depth_at(x, y);
      if (!std::isfinite(d)) continue;
      const float t = hi > lo ? (d - lo) / (hi - lo) : 0.f;
      img.at<unsigned char>(y, x) = static_cast<unsigned char>(255 - std::clamp(t, 0.f, 1.f) * 230);
    }
  internal::write_png(img, path);
}

}  // namespace fx::detect
