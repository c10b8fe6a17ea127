// facexfer CLI — `batch`: a collection of targets, one template, in parallel and resumable.
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "core/errors.h"
#include "detect/dlib_face_model.h"
#include "pipeline/batch.h"
#include "pipeline/batch_report.h"

#include <algorithm>
#include <cstdio>
#include <memory>

#include <unistd.h>

namespace fx::cli {

namespace {

std::pair<int, int> parse_shard(const std::string& s) {
  int k = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &k, &slash, &n, &extra) != 3 || slash != '/' || n < 1 || k < 1 || k > n)
    throw InvalidInputError("--shard " + s + ": use K/N with 1 <= K <= N, e.g. 2/8");
  return {k, n};
}

}  // namespace

int run_batch(const BatchOptions& o) {
  const pipeline::FitTargetParams fit = fit_params(o.fit);
  const auto [shard, shards] = o.shard.empty() ? std::pair{1, 1} : parse_shard(o.shard);
  if (o.threads < 1) throw InvalidInputError("-j " + std::to_string(o.threads) + ": need at least 1 thread");
  std::vector<pipeline::BatchTarget> targets;
  for (pipeline::BatchTarget& t : pipeline::list_targets(o.targets))
    if (pipeline::in_shard(t.name, shard, shards)) targets.push_back(std::move(t));

  const bool any_auto = std::any_of(targets.begin(), targets.end(), [](const auto& t) { return t.landmarks.empty(); });
  const auto model = load_model_if_needed(o.fit, any_auto);
  const pipeline::FaceTemplate tmpl = prepare_template(o.fit, fit.output.expressions, model.get(), any_auto);

  pipeline::BatchParams params;
  params.threads = o.threads;
  params.resume = !o.no_resume;
  params.fit = fit;
  const bool live = !o.fit.quiet && ::isatty(STDERR_FILENO);
  if (live)
    params.progress = [](const pipeline::BatchProgress& p, const pipeline::TargetOutcome& last) {
      const int finished = p.done + p.failed + p.skipped;
      const double rate = p.elapsed_seconds > 0 ? finished / p.elapsed_seconds : 0;
      const double eta = rate > 0 ? p.remaining / rate : 0;
      std::fprintf(stderr, "\r\033[K[%d done, %d failed, %d skipped, %d remaining] %.2f targets/s, ETA %.0f s  (%s: %s)",
                   p.done, p.failed, p.skipped, p.remaining, rate, eta, last.target.name.c_str(),
                   pipeline::to_string(last.status));
      if (p.remaining == 0) std::fputc('\n', stderr);
    };
  const pipeline::BatchResult r = pipeline::run_batch(tmpl, targets, model.get(), o.out, params);
  const std::string stem =
      shards > 1 ? "summary-shard-" + std::to_string(shard) + "-of-" + std::to_string(shards) : std::string("summary");
  pipeline::write_batch_summary(r, o.out, stem);
  const pipeline::ReportResult report = pipeline::write_batch_report(r, o.out, {}, shards > 1 ? "report-" + stem.substr(8) : "report");

  const int failed = r.count(pipeline::TargetStatus::Failed);
  if (!o.fit.quiet) {
    std::printf("%zu targets%s: %d done, %d flagged for review, %d skipped (complete), %d failed, %.1f s -> %s/%s.json\n",
                targets.size(), shards > 1 ? (" (shard " + o.shard + ")").c_str() : "", r.count(pipeline::TargetStatus::Done),
                r.count(pipeline::TargetStatus::Flagged), r.count(pipeline::TargetStatus::Skipped), failed, r.seconds,
                o.out.c_str(), stem.c_str());
    for (const pipeline::TargetOutcome& t : r.outcomes)
      if (t.status == pipeline::TargetStatus::Failed || t.status == pipeline::TargetStatus::Flagged)
        std::printf("  %s %s: %s\n", pipeline::to_string(t.status), t.target.name.c_str(), t.reason.c_str());
    std::printf("report: %s/%s.html%s%s\n", o.out.c_str(), shards > 1 ? ("report-" + stem.substr(8)).c_str() : "report",
                report.viewer ? "" : " (", report.viewer ? "" : (report.note + ")").c_str());
  }
  return failed > 0 ? kPartialFailure : kOk;
}

}  // namespace fx::cli
