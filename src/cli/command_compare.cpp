// facexfer CLI — `compare`: the same target fitted with automatic and with manual landmarks.
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "core/errors.h"
#include "core/io/file_bytes.h"
#include "core/io/mesh_io.h"
#include "detect/dlib_face_model.h"
#include "pipeline/batch.h"
#include "pipeline/compare.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace fx::cli {

namespace fs = std::filesystem;

namespace {

double mm_per_unit(const std::string& units) {
  if (units.empty()) return 0;
  if (units == "mm") return 1;
  if (units == "cm") return 10;
  if (units == "m") return 1000;
  throw InvalidInputError("--units " + units + ": use mm, cm or m");
}

pipeline::FitComparison compare_one(const pipeline::FaceTemplate& tmpl, const pipeline::BatchTarget& t,
                                    const detect::DlibFaceModel* model, const pipeline::FitTargetParams& params,
                                    const fs::path& dir, double mm) {
  if (t.landmarks.empty()) throw InvalidInputError(t.mesh + ": no manual landmark file given");
  const pipeline::FitTargetResult automatic = pipeline::fit_target(tmpl, {t.name, t.mesh, "", (dir / "auto").string()}, model, params);
  const pipeline::FitTargetResult manual =
      pipeline::fit_target(tmpl, {t.name, t.mesh, t.landmarks, (dir / "manual").string()}, nullptr, params);
  const pipeline::FitComparison c = pipeline::compare_fits(tmpl, automatic, manual);
  pipeline::write_comparison(c, (dir / "compare.json").string(), mm);
  if (params.output.preview)
    pipeline::write_comparison_png(tmpl, read_mesh(t.mesh), automatic, manual, c, (dir / "compare.png").string(), mm);
  return c;
}

}  // namespace

int run_compare(const CompareOptions& o) {
  const pipeline::FitTargetParams params = fit_params(o.fit);
  const double mm = mm_per_unit(o.units);
  if (o.targets.empty() == (o.target.empty()))
    throw InvalidInputError("compare: give either --target MESH --manual FILE or --targets LIST.csv");
  if (!o.target.empty() && o.manual.empty()) throw InvalidInputError("compare: --target needs --manual FILE");
  const auto model = load_model_if_needed(o.fit, true);
  const pipeline::FaceTemplate tmpl = prepare_template(o.fit, params.output.expressions, model.get(), true);
  const char* unit = mm > 0 ? "mm" : "units";
  const double scale = mm > 0 ? mm : 1;

  if (!o.target.empty()) {
    const pipeline::FitComparison c = compare_one(tmpl, {"target", o.target, o.manual}, model.get(), params, o.out, mm);
    if (!o.fit.quiet) {
      std::printf("%-20s %10s %8s %10s\n", "landmark", unit, "% IOD", "refined");
      for (const auto& d : c.landmarks)
        std::printf("%-20s %10.3f %8.2f %10.3f\n", d.name.c_str(), d.distance * scale, d.percent_iod,
                    d.fitted_distance >= 0 ? d.fitted_distance * scale : std::nan(""));
      std::printf("mean %.3f %s (%.2f %% IOD; refined by the fit %.3f); neutrals apart mean %.3f max %.3f; %d expressions apart mean %.3f max %.3f %s\n",
                  c.landmark_mean * scale, unit, c.interocular > 0 ? 100 * c.landmark_mean / c.interocular : 0.0,
                  c.fitted_landmark_mean * scale,
                  c.neutral_mean * scale, c.neutral_max * scale, c.expressions, c.expressions_mean * scale,
                  c.expressions_max * scale, unit);
    }
    return kOk;
  }

  // Batch form: CSV rows mesh,manual[,name].
  std::ostringstream csv;
  csv << "name,status,reason,landmark_mean,landmark_mean_percent_iod,neutral_mean,neutral_max,expressions_mean,"
         "expressions_max,units\n";
  int failed = 0;
  for (const pipeline::BatchTarget& t : pipeline::list_targets(o.targets)) {
    try {
      const pipeline::FitComparison c = compare_one(tmpl, t, model.get(), params, fs::path(o.out) / t.name, mm);
      csv << t.name << ",done,," << c.landmark_mean * scale << ','
          << (c.interocular > 0 ? 100 * c.landmark_mean / c.interocular : 0.0) << ',' << c.neutral_mean * scale << ','
          << c.neutral_max * scale << ',' << c.expressions_mean * scale << ',' << c.expressions_max * scale << ','
          << unit << '\n';
      if (!o.fit.quiet)
        std::printf("%s: landmarks apart %.3f %s (%.2f %% IOD), neutrals %.3f, expressions %.3f\n", t.name.c_str(),
                    c.landmark_mean * scale, unit, c.interocular > 0 ? 100 * c.landmark_mean / c.interocular : 0.0,
                    c.neutral_mean * scale, c.expressions_mean * scale);
    } catch (const std::exception& e) {
      ++failed;
      std::string reason = e.what();
      for (char& ch : reason)
        if (ch == ',' || ch == '\n') ch = ';';
      csv << t.name << ",failed," << reason << ",,,,,,," << unit << '\n';
      if (!o.fit.quiet) std::printf("%s: failed: %s\n", t.name.c_str(), e.what());
    }
  }
  fs::create_directories(o.out);
  write_file_atomic((fs::path(o.out) / "compare.csv").string(), csv.str());
  return failed > 0 ? kPartialFailure : kOk;
}

}  // namespace fx::cli
