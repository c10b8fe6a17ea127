#include "detect/overlay.h"

#include "core/errors.h"
#include "core/io/file_bytes.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace fx::detect {

void write_overlay_png(const render::Render& r, const std::vector<OverlayPoint>& points, const std::string& path) {
  if (r.rgb.empty()) throw InvalidInputError(path + ": the render has no colour image to draw on");
  cv::Mat rgb(r.height, r.width, CV_8UC3, const_cast<std::uint8_t*>(r.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  const double scale = r.width / 512.0;
  for (const auto& p : points) {
    const cv::Point c(static_cast<int>(std::lround(p.pixel.x() - 0.5)), static_cast<int>(std::lround(p.pixel.y() - 0.5)));
    const cv::Scalar colour(p.colour.z(), p.colour.y(), p.colour.x());
    cv::circle(bgr, c, std::max(2, static_cast<int>(3 * scale)), colour, cv::FILLED, cv::LINE_AA);
    if (!p.label.empty())
      cv::putText(bgr, p.label, c + cv::Point(5, -4), cv::FONT_HERSHEY_SIMPLEX, 0.35 * scale, colour, 1, cv::LINE_AA);
  }
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", bgr, png)) throw IoError(path, "PNG encoding failed");
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace fx::detect
