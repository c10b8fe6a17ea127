// facexfer CLI — `compare`: the same target fitted with automatic and with manual landmarks.
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "core/errors.h"
#include "detect/dlib_face_model.h"
#include "pipeline/compare.h"

#include <cmath>
#include <cstdio>

namespace fx::cli {

namespace {

void print_comparison(const pipeline::FitComparison& c, double mm) {
  const char* unit = mm > 0 ? "mm" : "units";
  const double scale = mm > 0 ? mm : 1;
  std::printf("%-20s %10s %8s %10s\n", "landmark", unit, "% IOD", "refined");
  for (const auto& d : c.landmarks)
    std::printf("%-20s %10.3f %8.2f %10.3f\n", d.name.c_str(), d.distance * scale, d.percent_iod,
                d.fitted_distance >= 0 ? d.fitted_distance * scale : std::nan(""));
  std::printf(
      "mean %.3f %s (%.2f %% IOD; refined by the fit %.3f); neutrals apart mean %.3f max %.3f; %d expressions "
      "apart mean %.3f max %.3f %s\n",
      c.landmark_mean * scale, unit, c.interocular > 0 ? 100 * c.landmark_mean / c.interocular : 0.0,
      c.fitted_landmark_mean * scale, c.neutral_mean * scale, c.neutral_max * scale, c.expressions,
      c.expressions_mean * scale, c.expressions_max * scale, unit);
}

}  // namespace

int run_compare(const CompareOptions& o) {
  if (o.targets.empty() == o.target.empty())
    throw InvalidInputError("compare: give either --target MESH --manual FILE or --targets LIST.csv");
  if (!o.target.empty() && o.manual.empty()) throw InvalidInputError("compare: --target needs --manual FILE");
  pipeline::CompareParams params;
  params.target = target_params(o.fit);
  params.output = output_params(o.fit);
  params.mm_per_unit = o.mm_per_unit;
  const auto model = load_model_if_needed(o.fit.backend, true);
  const pipeline::FaceTemplate tmpl = prepare_template(o.fit, params.output.expressions, model.get(), true);
  if (!o.target.empty()) {
    const pipeline::FitComparison c =
        pipeline::compare_target(tmpl, {"target", o.target, o.manual}, model.get(), o.out, params);
    if (!o.fit.quiet) print_comparison(c, o.mm_per_unit);
    return kOk;
  }
  const auto rows = pipeline::compare_batch(tmpl, pipeline::list_targets(o.targets), model.get(), o.out, params);
  int failed = 0;
  const double scale = o.mm_per_unit > 0 ? o.mm_per_unit : 1;
  const char* unit = o.mm_per_unit > 0 ? "mm" : "units";
  for (const pipeline::CompareRow& row : rows) {
    failed += row.failed;
    if (o.fit.quiet) continue;
    const pipeline::FitComparison& c = row.comparison;
    if (row.failed)
      std::printf("%s: failed: %s\n", row.target.name.c_str(), row.reason.c_str());
    else
      std::printf("%s: landmarks apart %.3f %s (%.2f %% IOD), neutrals %.3f, expressions %.3f\n", row.target.name.c_str(),
                  c.landmark_mean * scale, unit, c.interocular > 0 ? 100 * c.landmark_mean / c.interocular : 0.0,
                  c.neutral_mean * scale, c.expressions_mean * scale);
  }
  return failed > 0 ? kPartialFailure : kOk;
}

}  // namespace fx::cli
