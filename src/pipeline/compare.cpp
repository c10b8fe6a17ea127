#include "pipeline/compare.h"

#include "core/errors.h"
#include "core/io/csv_rows.h"
#include "core/io/file_bytes.h"
#include "detect/comparison.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <sstream>

namespace fx::pipeline {

FitComparison compare_fits(const FaceTemplate& tmpl, const TargetResult& automatic, const TargetResult& manual) {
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

void write_comparison_png(const FaceTemplate& tmpl, const TargetResult& automatic, const TargetResult& manual,
                          const FitComparison& c, const std::string& path, double mm_per_unit) {
  std::vector<detect::LandmarkPair> pairs;
  for (const LandmarkDifference& d : c.landmarks) {
    const Landmark* a = automatic.landmarks.find(d.name);
    const Landmark* m = manual.landmarks.find(d.name);
    if (!a || !m) continue;
    char text[96];
    if (mm_per_unit > 0)
      std::snprintf(text, sizeof text, "%s %.1f mm", d.name.c_str(), d.distance * mm_per_unit);
    else
      std::snprintf(text, sizeof text, "%s %.1f%%", d.name.c_str(), d.percent_iod);
    detect::LandmarkPair pair{is_named_landmark(d.name) ? text : "", a->xyz, m->xyz, std::nullopt};
    if (const Landmark* f = automatic.fitted_landmarks.find(d.name)) pair.refined = f->xyz;
    pairs.push_back(std::move(pair));
  }
  detect::write_landmark_pairs_png(
      manual.cleaned.mesh.V, manual.cleaned.mesh.F, face_view(tmpl, manual), pairs, path, 768,
      mm_per_unit > 0 ? "labels: automatic to manual, mm" : "labels: automatic to manual, % IOD");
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

FitComparison compare_target(const FaceTemplate& tmpl, const BatchTarget& t, const detect::DlibFaceModel* model,
                             const std::string& out_dir, const CompareParams& params) {
  if (t.landmarks.empty()) throw InvalidInputError(t.mesh + ": no manual landmark file given");
  const std::filesystem::path dir(out_dir);
  TargetResult automatic = compute_target(tmpl, {t.name, t.mesh, ""}, model, params.target);
  write_target(tmpl, automatic, (dir / "auto").string(), params.output);
  TargetResult manual = compute_target(tmpl, {t.name, t.mesh, t.landmarks}, nullptr, params.target);
  write_target(tmpl, manual, (dir / "manual").string(), params.output);
  FitComparison c = compare_fits(tmpl, automatic, manual);
  write_comparison(c, (dir / "compare.json").string(), params.mm_per_unit);
  if (params.output.preview)
    write_comparison_png(tmpl, automatic, manual, c, (dir / "compare.png").string(), params.mm_per_unit);
  return c;
}

std::vector<CompareRow> compare_batch(const FaceTemplate& tmpl, const std::vector<BatchTarget>& targets,
                                      const detect::DlibFaceModel* model, const std::string& out_dir,
                                      const CompareParams& params) {
  const double mm = params.mm_per_unit;
  const double scale = mm > 0 ? mm : 1;
  std::ostringstream csv;
  csv << "name,status,reason,landmark_mean,landmark_mean_percent_iod,neutral_mean,neutral_max,expressions_mean,"
         "expressions_max,units\n";
  std::vector<CompareRow> rows;
  for (const BatchTarget& t : targets) {
    CompareRow row{t};
    try {
      row.comparison = compare_target(tmpl, t, model, (std::filesystem::path(out_dir) / t.name).string(), params);
    } catch (const std::exception& e) {
      row.failed = true;
      row.reason = e.what();
    }
    const FitComparison& c = row.comparison;
    csv << csv_quoted(t.name) << ',' << (row.failed ? "failed" : "done") << ',' << csv_quoted(row.reason) << ',';
    if (!row.failed)
      csv << c.landmark_mean * scale << ',' << (c.interocular > 0 ? 100 * c.landmark_mean / c.interocular : 0.0) << ','
          << c.neutral_mean * scale << ',' << c.neutral_max * scale << ',' << c.expressions_mean * scale << ','
          << c.expressions_max * scale;
    else
      csv << ",,,,,";
    csv << ',' << (mm > 0 ? "mm" : "units") << '\n';
    rows.push_back(std::move(row));
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw IoError(out_dir, "cannot create the output folder: " + ec.message());
  write_file_atomic((std::filesystem::path(out_dir) / "compare.csv").string(), csv.str());
  return rows;
}

}  // namespace fx::pipeline
