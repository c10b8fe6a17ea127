#include "pipeline/compare.h"

#include "core/clean/clean_mesh.h"
#include "core/io/file_bytes.h"
#include "detect/overlay.h"
#include "render/offscreen_renderer.h"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace fx::pipeline {

FitComparison compare_fits(const FaceTemplate& tmpl, const FitTargetResult& automatic, const FitTargetResult& manual) {
  FitComparison c;
  const Landmark* ro = manual.landmarks.find("right_eye_outer");
  const Landmark* lo = manual.landmarks.find("left_eye_outer");
  c.interocular = ro && lo ? (ro->xyz - lo->xyz).norm() : manual.interocular;
  const double iod = c.interocular > 0 ? c.interocular : 1;
  int fitted = 0;
  for (const Landmark& m : manual.landmarks.points)
    if (const Landmark* a = automatic.landmarks.find(m.name)) {
      const double d = (a->xyz - m.xyz).norm();
      LandmarkDifference diff{m.name, d, 100.0 * d / iod};
      if (const Landmark* f = automatic.fitted_landmarks.find(m.name)) {
        diff.fitted_distance = (f->xyz - m.xyz).norm();
        c.fitted_landmark_mean += diff.fitted_distance;
        ++fitted;
      }
      c.landmarks.push_back(diff);
      c.landmark_mean += d;
    }
  if (!c.landmarks.empty()) c.landmark_mean /= static_cast<double>(c.landmarks.size());
  if (fitted > 0) c.fitted_landmark_mean /= fitted;

  const Eigen::VectorXd neutral = (automatic.fit.V - manual.fit.V).rowwise().norm();
  c.neutral_mean = neutral.size() ? neutral.mean() : 0;
  c.neutral_max = neutral.size() ? neutral.maxCoeff() : 0;
  double sum = 0;
  Eigen::Index count = 0;
  for (std::size_t k = 0; k < tmpl.expressions.size(); ++k) {
    const Eigen::VectorXd d =
        (transferred_expression(tmpl, automatic, k) - transferred_expression(tmpl, manual, k)).rowwise().norm();
    sum += d.sum();
    count += d.size();
    c.expressions_max = std::max(c.expressions_max, d.size() ? d.maxCoeff() : 0.0);
  }
  c.expressions = static_cast<int>(tmpl.expressions.size());
  c.expressions_mean = count ? sum / static_cast<double>(count) : 0;
  return c;
}

void write_comparison_png(const FaceTemplate& tmpl, const Mesh& target, const FitTargetResult& automatic,
                          const FitTargetResult& manual, const FitComparison& c, const std::string& path,
                          double mm_per_unit) {
  const FaceView view = face_view(tmpl, manual);
  const CleanResult cleaned = clean_mesh(target, {}, path);
  render::FramingParams framing;
  framing.width = framing.height = 768;
  framing.fill = 0.95;
  const render::Camera camera = view.radius > 0
                                    ? render::frame_sphere(view.center, view.radius, view.direction, view.up, framing)
                                    : render::frame_points(cleaned.mesh.V, view.direction, view.up, framing);
  const render::OffscreenRenderer renderer(cleaned.mesh.V, cleaned.mesh.F);
  const render::Render image = renderer.render(camera);
  std::vector<detect::OverlayPoint> points;
  for (const LandmarkDifference& d : c.landmarks) {
    const Landmark* a = automatic.landmarks.find(d.name);
    const Landmark* m = manual.landmarks.find(d.name);
    if (!a || !m) continue;
    char text[96];
    if (mm_per_unit > 0) std::snprintf(text, sizeof text, "%s %.1f mm", d.name.c_str(), d.distance * mm_per_unit);
    else std::snprintf(text, sizeof text, "%s %.1f%%", d.name.c_str(), d.percent_iod);
    const bool named = d.name.rfind("ibug68_", 0) != 0;
    points.push_back({camera.project(m->xyz).head<2>(), "", {255, 60, 60}});
    points.push_back({camera.project(a->xyz).head<2>(), named ? text : "", {255, 220, 0}});
  }
  detect::write_overlay_png(image, points, path);
}

void write_comparison(const FitComparison& c, const std::string& path, double mm_per_unit) {
  using nlohmann::json;
  json points = json::object();
  for (const LandmarkDifference& d : c.landmarks) {
    json p = {{"distance", d.distance}, {"percent_iod", d.percent_iod}};
    if (mm_per_unit > 0) p["mm"] = d.distance * mm_per_unit;
    if (d.fitted_distance >= 0) {
      p["fitted_distance"] = d.fitted_distance;
      if (mm_per_unit > 0) p["fitted_mm"] = d.fitted_distance * mm_per_unit;
    }
    points[d.name] = p;
  }
  auto pair = [&](double mean, double max) {
    json j = {{"mean", mean}, {"max", max}};
    if (mm_per_unit > 0) j["mean_mm"] = mean * mm_per_unit, j["max_mm"] = max * mm_per_unit;
    return j;
  };
  json out = {{"interocular", c.interocular},
              {"landmarks", points},
              {"landmark_mean", c.landmark_mean},
              {"fitted_landmark_mean", c.fitted_landmark_mean},
              {"landmark_mean_percent_iod", c.interocular > 0 ? 100.0 * c.landmark_mean / c.interocular : 0.0},
              {"neutral_distance", pair(c.neutral_mean, c.neutral_max)},
              {"expression_distance", pair(c.expressions_mean, c.expressions_max)},
              {"expressions", c.expressions}};
  if (mm_per_unit > 0) out["mm_per_unit"] = mm_per_unit;
  write_file_atomic(path, out.dump(1) + "\n");
}

}  // namespace fx::pipeline
