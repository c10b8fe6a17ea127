#include "pipeline/compare.h"

#include "core/io/file_bytes.h"

#include <nlohmann/json.hpp>

namespace fx::pipeline {

FitComparison compare_fits(const FaceTemplate& tmpl, const FitTargetResult& automatic, const FitTargetResult& manual) {
  FitComparison c;
  const Landmark* ro = manual.landmarks.find("right_eye_outer");
  const Landmark* lo = manual.landmarks.find("left_eye_outer");
  c.interocular = ro && lo ? (ro->xyz - lo->xyz).norm() : manual.interocular;
  const double iod = c.interocular > 0 ? c.interocular : 1;
  for (const Landmark& m : manual.landmarks.points)
    if (const Landmark* a = automatic.landmarks.find(m.name)) {
      const double d = (a->xyz - m.xyz).norm();
      c.landmarks.push_back({m.name, d, 100.0 * d / iod});
      c.landmark_mean += d;
    }
  if (!c.landmarks.empty()) c.landmark_mean /= static_cast<double>(c.landmarks.size());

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

void write_comparison(const FitComparison& c, const std::string& path, double mm_per_unit) {
  using nlohmann::json;
  json points = json::object();
  for (const LandmarkDifference& d : c.landmarks) {
    json p = {{"distance", d.distance}, {"percent_iod", d.percent_iod}};
    if (mm_per_unit > 0) p["mm"] = d.distance * mm_per_unit;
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
              {"landmark_mean_percent_iod", c.interocular > 0 ? 100.0 * c.landmark_mean / c.interocular : 0.0},
              {"neutral_distance", pair(c.neutral_mean, c.neutral_max)},
              {"expression_distance", pair(c.expressions_mean, c.expressions_max)},
              {"expressions", c.expressions}};
  if (mm_per_unit > 0) out["mm_per_unit"] = mm_per_unit;
  write_file_atomic(path, out.dump(1) + "\n");
}

}  // namespace fx::pipeline
