#include "detect/preview_sheet.h"

#include "core/errors.h"
#include "core/geometry/measures.h"
#include "core/geometry/vertex_clustering.h"
#include "detect/drawing.h"
#include "render/offscreen_renderer.h"
#include "render/visible_inside_out.h"
#include "render/zbuffer.h"

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

namespace fx::detect {

namespace {

using internal::outlined_text;
using internal::to_bgr;

constexpr int kHeaderHeight = 28;      // px: the title line
constexpr int kThumbLabelHeight = 16;  // px below each expression thumbnail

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

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// The fitted triangles drawn, as ids into fitted_F: with materials the drawn ones, else only the
// skin, like the cleaned target (the template's inner shells would cover the eyes).
std::vector<int> drawn_triangles(const PreviewInput& in) {
  const Eigen::MatrixX3i& F = *in.fitted_F;
  const std::vector<char>& skin = *in.skin;
  std::vector<int> kept;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    if (in.triangle_colour ? (*in.triangle_drawn)[t] != 0 : skin[F(t, 0)] && skin[F(t, 1)] && skin[F(t, 2)])
      kept.push_back(static_cast<int>(t));
  return kept;
}

Eigen::MatrixX3i rows_of(const Eigen::MatrixX3i& F, const std::vector<int>& ids) {
  Eigen::MatrixX3i out(ids.size(), 3);
  for (std::size_t i = 0; i < ids.size(); ++i) out.row(i) = F.row(ids[i]);
  return out;
}

// Per fitted vertex, the colour of a drawn triangle using it (a template's material groups share
// no vertices but between groups of one colour, such as ICT's face and back of the head), for the
// renderer; the others (not drawn) the renderer's skin albedo. The values are shown as they are,
// as the batch viewer (three.js, linear output) shows them, so the skin material looks as the
// renderer's own skin does.
Eigen::MatrixX3f vertex_colours(const PreviewInput& in, const std::vector<int>& drawn) {
  Eigen::MatrixX3f out = render::RenderParams{}.albedo.transpose().replicate(in.fitted_V->rows(), 1);
  for (int t : drawn)
    for (int k = 0; k < 3; ++k) out.row((*in.fitted_F)(t, k)) = in.triangle_colour->row(t).cast<float>();
  return out;
}

// One camera for every panel: the face sphere when given, else the fitted skin.
render::Camera panel_camera(const PreviewInput& in, int size) {
  render::FramingParams framing;
  framing.width = framing.height = size;
  framing.fill = 0.95;
  if (in.view.radius > 0) return render::frame_view(in.view, {}, framing);
  const Eigen::MatrixX3d& X = *in.fitted_V;
  std::vector<int> skin_ids;
  for (Eigen::Index v = 0; v < X.rows(); ++v)
    if ((*in.skin)[v]) skin_ids.push_back(static_cast<int>(v));
  Eigen::MatrixX3d framed(skin_ids.size(), 3);
  for (std::size_t i = 0; i < skin_ids.size(); ++i) framed.row(i) = X.row(skin_ids[i]);
  return render::frame_view(in.view, framed.rows() ? framed : X, framing);
}

// The target and its landmarks (named ones labelled). A dense target is drawn from a clustered
// stand-in: the picture is for a person.
cv::Mat target_panel(const PreviewInput& in, const render::Camera& camera, const PreviewParams& p) {
  std::optional<ClusteredMesh> coarse;
  if (in.target_F->rows() > p.target_triangles)
    coarse = cluster_vertices(*in.target_V, *in.target_F, {.target_triangles = p.target_triangles});
  const render::OffscreenRenderer renderer(coarse ? coarse->V : *in.target_V, coarse ? coarse->F : *in.target_F);
  cv::Mat img = to_bgr(renderer.render(camera, {.ids = false}));
  if (in.target_landmarks)
    for (const Landmark& l : in.target_landmarks->points) {
      const cv::Point c = internal::pixel_of(camera.project(l.xyz).head<2>());
      const bool named = is_named_landmark(l.name);
      cv::circle(img, c, named ? 3 : 2, named ? cv::Scalar(0, 230, 255) : cv::Scalar(80, 220, 80), cv::FILLED, cv::LINE_AA);
      if (named) outlined_text(img, l.name, c + cv::Point(4, -3), 0.3, {0, 230, 255});
    }
  outlined_text(img, "target + landmarks", {6, p.panel - 8}, 0.45);
  return img;
}

// Per triangle of F on V: faces away from the camera, by render::faces_away (its centroid's
// direction to the eye: the panels' camera has perspective).
std::vector<char> facing_away(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const render::Camera& camera) {
  const Eigen::MatrixX3d normal = face_normals(V, F);
  const double tolerance = render::VisibleInsideOutParams{}.facing_tolerance_deg;
  std::vector<char> away(static_cast<std::size_t>(F.rows()), 0);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::Vector3d centre = (V.row(F(t, 0)) + V.row(F(t, 1)) + V.row(F(t, 2))).transpose() / 3;
    away[static_cast<std::size_t>(t)] =
        render::faces_away(normal.row(t).transpose(), (camera.eye - centre).normalized(), tolerance);
  }
  return away;
}

// The fitted neutral's render recoloured by each pixel's triangle's mean distance to the target
// (grey where no corner has one), shaded by the render's own brightness; skin seen inside-out
// (its back faces the camera) in magenta.
cv::Mat heat_map(const PreviewInput& in, const render::Render& r, const cv::Mat& shaded, const Eigen::MatrixX3i& F,
                 const HeatColours& heat_colour, double scale) {
  cv::Mat heat = shaded.clone();
  const std::vector<char> away = facing_away(*in.fitted_V, F, r.camera);
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      const int t = r.triangle_at(x, y);
      if (t < 0) continue;
      const bool skin = (*in.skin)[F(t, 0)] && (*in.skin)[F(t, 1)] && (*in.skin)[F(t, 2)];
      if (skin && away[static_cast<std::size_t>(t)]) {
        heat.at<cv::Vec3b>(y, x) = cv::Vec3b(255, 0, 255);
        continue;
      }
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
  return heat;
}

// The fitted neutral and, on the same render, its distance to the target with a colour scale.
void fitted_panels(const PreviewInput& in, const Eigen::MatrixX3i& F, const Eigen::MatrixX3f* colours,
                   const render::Camera& camera, const PreviewParams& p, cv::Mat& sheet) {
  const render::OffscreenRenderer renderer(*in.fitted_V, F);
  const render::Render r = renderer.render(camera, {.vertex_albedo = colours, .depth = false});  // ids: the heat map
  cv::Mat img = to_bgr(r);
  const cv::Mat& shaded = img;  // the heat map's shading
  const HeatColours heat_colour;
  const double scale = in.distance_scale > 0 ? in.distance_scale : 1;
  cv::Mat heat = heat_map(in, r, shaded, F, heat_colour, scale);
  outlined_text(img, "fitted neutral", {6, p.panel - 8}, 0.45);
  img.copyTo(sheet(cv::Rect(p.panel, kHeaderHeight, p.panel, p.panel)));
  const int bar_y = p.panel - 44, bar_x = 10, bar_w = p.panel - 20;
  for (int i = 0; i < bar_w; ++i)
    cv::line(heat, {bar_x + i, bar_y}, {bar_x + i, bar_y + 10},
             cv::Scalar(heat_colour(static_cast<double>(i) / (bar_w - 1))));
  outlined_text(heat, "0", {bar_x, bar_y - 4}, 0.4);
  outlined_text(heat, ">= " + number(scale), {bar_x + bar_w - 70, bar_y - 4}, 0.4);
  outlined_text(heat, "distance to target (grey: not fitted, magenta: inside-out)", {6, p.panel - 8}, 0.4);
  if (!in.visible_note.empty()) outlined_text(heat, in.visible_note, {6, 16}, 0.4, {255, 0, 255});
  heat.copyTo(sheet(cv::Rect(2 * p.panel, kHeaderHeight, p.panel, p.panel)));
}

// The triangles of F on V that a render from `camera` can show: those in front at a pixel centre
// of its id image (render/zbuffer, on the CPU), and every triangle sharing a corner with one, so
// that each shown corner's normal is the whole mesh's. A head drawn small hides most of its
// triangles (the back of the head, the mouth's inside), and OSMesa's cost is per triangle.
Eigen::MatrixX3i shown_triangles(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const render::Camera& camera) {
  const render::ZBuffer z = render::draw_zbuffer(render::project_vertices(V, camera), F, camera);
  std::vector<char> corner(static_cast<std::size_t>(V.rows()), 0);
  std::vector<char> in_front(static_cast<std::size_t>(F.rows()), 0);
  for (int t : z.ids)
    if (t >= 0) in_front[static_cast<std::size_t>(t)] = 1;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    if (in_front[static_cast<std::size_t>(t)])
      for (int k = 0; k < 3; ++k) corner[static_cast<std::size_t>(F(t, k))] = 1;
  std::vector<int> shown;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    if (corner[static_cast<std::size_t>(F(t, 0))] || corner[static_cast<std::size_t>(F(t, 1))] ||
        corner[static_cast<std::size_t>(F(t, 2))])
      shown.push_back(static_cast<int>(t));
  return rows_of(F, shown);
}

// A contact sheet of the expressions under the panels, with the panels' framing so they compare
// (fresh normals per expression), each drawn from the triangles it can show.
void expression_thumbnails(const PreviewInput& in, const Eigen::MatrixX3i& F, const Eigen::MatrixX3f* colours,
                           render::Camera small, const PreviewParams& p, cv::Mat& sheet) {
  small.width = small.height = p.thumb;
  for (std::size_t k = 0; k < in.expressions.size(); ++k) {
    const render::OffscreenRenderer renderer(*in.expressions[k], shown_triangles(*in.expressions[k], F, small));
    const cv::Mat img = to_bgr(renderer.render(small, {.vertex_albedo = colours, .ids = false}));
    const int col = static_cast<int>(k) % p.columns, row = static_cast<int>(k) / p.columns;
    const cv::Rect cell(col * p.thumb, kHeaderHeight + p.panel + row * (p.thumb + kThumbLabelHeight), p.thumb, p.thumb);
    img.copyTo(sheet(cell));
    const std::string name = k < in.expression_names.size() ? in.expression_names[k] : std::to_string(k);
    outlined_text(sheet, name, {cell.x + 3, cell.y + p.thumb + 12}, 0.33);
  }
}

}  // namespace

void write_preview_png(const PreviewInput& in, const std::string& path, const PreviewParams& p) {
  if (!in.target_V || !in.target_F || !in.fitted_V || !in.fitted_F || !in.skin)
    throw InvalidInputError(path + ": preview needs the target and the fitted mesh");
  if (in.triangle_colour && (!in.triangle_drawn || in.triangle_colour->rows() != in.fitted_F->rows() ||
                             static_cast<Eigen::Index>(in.triangle_drawn->size()) != in.fitted_F->rows()))
    throw InvalidInputError(path + ": preview needs one material colour and drawn flag per fitted triangle");
  const std::vector<int> drawn = drawn_triangles(in);
  const Eigen::MatrixX3i F = rows_of(*in.fitted_F, drawn);
  const Eigen::MatrixX3f colours = in.triangle_colour ? vertex_colours(in, drawn) : Eigen::MatrixX3f();
  const render::Camera camera = panel_camera(in, p.panel);
  const int count = static_cast<int>(in.expressions.size());
  const int thumb_rows = (count + p.columns - 1) / p.columns;
  const int width = std::max(3 * p.panel, p.columns * p.thumb);
  cv::Mat sheet(kHeaderHeight + p.panel + thumb_rows * (p.thumb + kThumbLabelHeight), width, CV_8UC3,
                cv::Scalar(40, 40, 40));
  outlined_text(sheet, in.title, {8, 19}, 0.5);
  target_panel(in, camera, p).copyTo(sheet(cv::Rect(0, kHeaderHeight, p.panel, p.panel)));
  const Eigen::MatrixX3f* per_vertex = in.triangle_colour ? &colours : nullptr;
  fitted_panels(in, F, per_vertex, camera, p, sheet);
  expression_thumbnails(in, F, per_vertex, camera, p, sheet);
  internal::write_png(sheet, path);
}

}  // namespace fx::detect
