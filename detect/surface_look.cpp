#include "detect/surface_look.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>

namespace fx::detect {

DecodedLook decode_surface_look(const SurfaceColour& colour, const SurfaceLookParams& params) {
  DecodedLook out;
  render::SurfaceLook& look = out.look;
  if (colour.vertex_colour.rows() > 0) look.vertex_colour = colour.vertex_colour.cast<float>();
  std::vector<int> decoded(colour.images.size(), -1);  // image → texture
  for (std::size_t i = 0; i < colour.images.size(); ++i) {
    const std::string& bytes = colour.images[i].bytes;
    cv::Mat bgr;
    try {
      bgr =
          cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())), cv::IMREAD_COLOR);
    } catch (const cv::Exception&) {
      bgr.release();
    }
    if (bgr.empty()) {
      out.problems.push_back(colour.images[i].source + ": not an image OpenCV can decode");
      continue;
    }
    const int longest = std::max(bgr.cols, bgr.rows);
    if (longest > params.max_texture_size) {
      const double f = static_cast<double>(params.max_texture_size) / longest;
      cv::resize(bgr, bgr, cv::Size(), f, f, cv::INTER_AREA);
    }
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    render::TextureImage t;
    t.width = rgb.cols, t.height = rgb.rows;
    t.rgb.resize(static_cast<std::size_t>(rgb.cols) * rgb.rows * 3);
    for (int y = 0; y < rgb.rows; ++y)
      std::copy_n(rgb.ptr<std::uint8_t>(y), rgb.cols * 3, &t.rgb[static_cast<std::size_t>(y) * rgb.cols * 3]);
    decoded[i] = static_cast<int>(look.textures.size());
    look.textures.push_back(std::move(t));
  }
  if (look.textures.empty()) return out;
  look.triangle_texture.resize(colour.triangle_image.size());
  for (std::size_t t = 0; t < colour.triangle_image.size(); ++t)
    look.triangle_texture[t] = colour.triangle_image[t] >= 0 ? decoded[colour.triangle_image[t]] : -1;
  look.corner_uv = colour.corner_uv.cast<float>();
  return out;
}

}  // namespace fx::detect
