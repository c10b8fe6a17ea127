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

render::SurfaceLook subdivided_look(const render::SurfaceLook& look, const Eigen::MatrixX3i& F, const Subdivision& s) {
  render::SurfaceLook out;
  out.textures = look.textures;
  if (look.vertex_colour.rows() > 0) {
    out.vertex_colour.resize(static_cast<Eigen::Index>(s.origin.size()), 3);
    for (std::size_t v = 0; v < s.origin.size(); ++v)
      out.vertex_colour.row(static_cast<Eigen::Index>(v)) =
          0.5f * (look.vertex_colour.row(s.origin[v][0]) + look.vertex_colour.row(s.origin[v][1]));
  }
  if (look.textures.empty()) return out;
  const Eigen::Index nf = F.rows();
  out.triangle_texture.resize(4 * nf);
  out.corner_uv.resize(12 * nf, 2);
  for (Eigen::Index t = 0; t < nf; ++t) {
    const Eigen::RowVector2f a = look.corner_uv.row(3 * t), b = look.corner_uv.row(3 * t + 1),
                             c = look.corner_uv.row(3 * t + 2);
    const Eigen::RowVector2f ab = 0.5f * (a + b), bc = 0.5f * (b + c), ca = 0.5f * (c + a);
    // The children's corners in loop_subdivide's order: (a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca).
    const Eigen::RowVector2f corners[4][3] = {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}};
    for (int k = 0; k < 4; ++k) {
      out.triangle_texture[4 * t + k] = look.triangle_texture[t];
      for (int j = 0; j < 3; ++j) out.corner_uv.row(3 * (4 * t + k) + j) = corners[k][j];
    }
  }
  return out;
}

}  // namespace fx::detect
