#include "detect/preview_sheet.h"

#include "core/errors.h"
#include "core/io/file_bytes.h"
#include "core/geometry/vertex_clustering.h"
#include "render/offscreen_renderer.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace fx::detect {

namespace {

cv::Mat to_bgr(const render::Render& r) {
  cv::Mat rgb(r.height, r.width, CV_8UC3, const_cast<std::uint8_t*>(r.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

// OpenCV's Turbo colour map (blue → green → yellow → red) as a 256-entry BGR table.
struct HeatColours {
  cv::Mat lut;
  HeatColours() {
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<unsigned char>(0, i) = static_cast<unsigned char>(i);
    cv::applyColorMap(ramp, lut, cv::COLORMAP_TURBO);
  }
  cv::Vec3b operator()(double t) const {
    return lut.at<cv::Vec3b>(0, static_cast<int>(std::lround(std::clamp(t, 0.0, 1.0) * 255)));
  }
};

void label(cv::Mat& img, const std::string& text, cv::Point at, double scale, cv::Scalar colour = {235, 235, 235}) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

void write_preview_png(const PreviewInput& in, const std::string& path, const PreviewParams& p) {
  if (!in.target_V || !in.target_F || !in.fitted_V || !in.fitted_F || !in.skin)
    throw InvalidInputError(path + ": preview needs the target and the fitted mesh");
  const Eigen::MatrixX3d& X = *in.fitted_V;
  // Only the skin is drawn, like the cleaned target: the template's inner shells (eye
  // occlusion, lacrimal fluid) would cover the eyes.
  std::vector<int> skin_faces;
  for (Eigen::Index t = 0; t < in.fitted_F->rows(); ++t)
    if ((*in.skin)[(*in.fitted_F)(t, 0)] && (*in.skin)[(*in.fitted_F)(t, 1)] && (*in.skin)[(*in.fitted_F)(t, 2)])
      skin_faces.push_back(static_cast<int>(t));
  Eigen::MatrixX3i F(skin_faces.size(), 3);
  for (std::size_t i = 0; i < skin_faces.size(); ++i) F.row(i) = in.fitted_F->row(skin_faces[i]);
  // One camera for every panel, framing the face sphere when given, else the fitted skin.
  render::FramingParams framing;
  framing.width = framing.height = p.panel;
  framing.fill = 0.95;
  render::Camera camera;
  if (in.face_radius > 0) {
    camera = render::frame_sphere(in.face_center, in.face_radius, in.view_direction, in.up, framing);
  } else {
    std::vector<int> skin_ids;
    for (Eigen::Index v = 0; v < X.rows(); ++v)
      if ((*in.skin)[v]) skin_ids.push_back(static_cast<int>(v));
    Eigen::MatrixX3d framed(skin_ids.size(), 3);
    for (std::size_t i = 0; i < skin_ids.size(); ++i) framed.row(i) = X.row(skin_ids[i]);
    camera = render::frame_points(framed.rows() ? framed : X, in.view_direction, in.up, framing);
  }
  render::Camera small = camera;
  small.width = small.height = p.thumb;

  const int header = 28;
  const int thumb_rows = in.expressions.empty() ? 0 : (static_cast<int>(in.expressions.size()) + p.columns - 1) / p.columns;
  const int thumb_cell = p.thumb + 16;
  const int width = std::max(3 * p.panel, p.columns * p.thumb);
  cv::Mat sheet(header + p.panel + thumb_rows * thumb_cell, width, CV_8UC3, cv::Scalar(40, 40, 40));
  label(sheet, in.title, {8, 19}, 0.5);

  // 1. The target and its landmarks.
  {
    // A picture for a person: a dense target is drawn from a clustered stand-in of it.
    std::optional<ClusteredMesh> coarse;
    if (in.target_F->rows() > p.target_triangles)
      coarse = cluster_vertices(*in.target_V, *in.target_F, {.target_triangles = p.target_triangles});
    const render::OffscreenRenderer renderer(coarse ? coarse->V : *in.target_V, coarse ? coarse->F : *in.target_F);
    cv::Mat img = to_bgr(renderer.render(camera, {.ids = false}));
    if (in.target_landmarks)
      for (const Landmark& l : in.target_landmarks->points) {
        const Eigen::Vector3d q = camera.project(l.xyz);
        const cv::Point c(static_cast<int>(std::lround(q.x() - 0.5)), static_cast<int>(std::lround(q.y() - 0.5)));
        const bool named = l.name.rfind("ibug68_", 0) != 0;
        cv::circle(img, c, named ? 3 : 2, named ? cv::Scalar(0, 230, 255) : cv::Scalar(80, 220, 80), cv::FILLED, cv::LINE_AA);
        if (named) label(img, l.name, c + cv::Point(4, -3), 0.3, {0, 230, 255});
      }
    label(img, "target + landmarks", {6, p.panel - 8}, 0.45);
    img.copyTo(sheet(cv::Rect(0, header, p.panel, p.panel)));
  }
  // 2. The fitted neutral, 3. its distance to the target on the same render.
  {
    const render::OffscreenRenderer renderer(X, F);
    const render::Render r = renderer.render(camera);
    cv::Mat img = to_bgr(r);
    cv::Mat heat = img.clone();
    const HeatColours heat_colour;
    const double scale = in.distance_scale > 0 ? in.distance_scale : 1;
    for (int y = 0; y < r.height; ++y)
      for (int x = 0; x < r.width; ++x) {
        const int t = r.triangle_at(x, y);
        if (t < 0) continue;
        double d = 0;
        int known = 0;
        for (int k = 0; k < 3; ++k) {
          const int v = F(t, k);
          if ((*in.skin)[v] && v < in.distance.size() && std::isfinite(in.distance(v))) d += in.distance(v), ++known;
        }
        cv::Vec3b& px = heat.at<cv::Vec3b>(y, x);
        const double shade = 0.35 + 0.65 * (0.114 * px[0] + 0.587 * px[1] + 0.299 * px[2]) / 200.0;
        if (known == 0) {
          const int g = static_cast<int>(std::clamp(110 * shade, 0.0, 255.0));
          px = cv::Vec3b(g, g, g);
          continue;
        }
        const cv::Vec3b c = heat_colour(d / known / scale);
        for (int k = 0; k < 3; ++k) px[k] = static_cast<unsigned char>(std::clamp(c[k] * shade, 0.0, 255.0));
      }
    label(img, "fitted neutral", {6, p.panel - 8}, 0.45);
    img.copyTo(sheet(cv::Rect(p.panel, header, p.panel, p.panel)));
    // Colour scale along the heat map's bottom.
    const int bar_y = p.panel - 44, bar_x = 10, bar_w = p.panel - 20;
    for (int i = 0; i < bar_w; ++i)
      cv::line(heat, {bar_x + i, bar_y}, {bar_x + i, bar_y + 10}, cv::Scalar(heat_colour(static_cast<double>(i) / (bar_w - 1))));
    label(heat, "0", {bar_x, bar_y - 4}, 0.4);
    label(heat, ">= " + number(scale), {bar_x + bar_w - 70, bar_y - 4}, 0.4);
    label(heat, "distance to target (target units; grey: not fitted)", {6, p.panel - 8}, 0.4);
    heat.copyTo(sheet(cv::Rect(2 * p.panel, header, p.panel, p.panel)));
  }
  // 4. The expressions.
  for (std::size_t k = 0; k < in.expressions.size(); ++k) {
    // Fresh normals per expression; the target/fitted framing is kept so expressions compare.
    const render::OffscreenRenderer renderer(*in.expressions[k], F);
    cv::Mat img = to_bgr(renderer.render(small, {.ids = false}));
    const int col = static_cast<int>(k) % p.columns, row = static_cast<int>(k) / p.columns;
    const cv::Rect cell(col * p.thumb, header + p.panel + row * thumb_cell, p.thumb, p.thumb);
    img.copyTo(sheet(cell));
    const std::string name = k < in.expression_names.size() ? in.expression_names[k] : std::to_string(k);
    label(sheet, name, {cell.x + 3, cell.y + p.thumb + 12}, 0.33);
  }
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", sheet, png)) throw IoError(path, "PNG encoding failed");
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace fx::detect
