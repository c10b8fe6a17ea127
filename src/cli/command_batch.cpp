// facexfer CLI — `batch`: a collection of targets, one template, in parallel and resumable; and
// `report`: the shards of a batch merged.
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "detect/dlib_face_model.h"
#include "pipeline/batch.h"

#include <algorithm>
#include <cstdio>

#include <unistd.h>

namespace fx::cli {

namespace {

pipeline::Shard shard_of(const std::string& s) {
  return s.empty() ? pipeline::Shard{} : pipeline::parse_shard(s).value();  // checked by main.cpp
}

void print_progress(const pipeline::BatchProgress& p, const pipeline::TargetOutcome& last) {
  const int finished = p.done + p.failed + p.skipped;
  const double rate = p.elapsed_seconds > 0 ? finished / p.elapsed_seconds : 0;
  const double eta = rate > 0 ? p.remaining / rate : 0;
  std::fprintf(stderr, "\r\033[K[%d done, %d failed, %d skipped, %d remaining] %.2f targets/s, ETA %.0f s  (%s: %s)", p.done,
               p.failed, p.skipped, p.remaining, rate, eta, last.target.name.c_str(), pipeline::to_string(last.status));
  if (p.remaining == 0) std::fputc('\n', stderr);
}

void print_summary(const pipeline::BatchResult& r, const pipeline::BatchFiles& files, const std::string& what) {
  std::printf("%zu targets%s: %d done, %d flagged for review, %d skipped (complete), %d failed, %.1f s -> %s\n",
              r.outcomes.size(), what.c_str(), r.count(pipeline::TargetStatus::Done),
              r.count(pipeline::TargetStatus::Flagged), r.count(pipeline::TargetStatus::Skipped),
              r.count(pipeline::TargetStatus::Failed), r.seconds, files.summary_json.c_str());
  for (const pipeline::TargetOutcome& t : r.outcomes)
    if (t.status == pipeline::TargetStatus::Failed || t.status == pipeline::TargetStatus::Flagged)
      std::printf("  %s %s: %s\n", pipeline::to_string(t.status), t.target.name.c_str(), t.reason.c_str());
  std::printf("report: %s%s%s\n", files.report_html.c_str(), files.report.viewer ? "" : " (",
              files.report.viewer ? "" : (files.report.note + ")").c_str());
}

}  // namespace

int run_batch(const BatchOptions& o) {
  pipeline::BatchParams params;
  params.target = target_params(o.fit);
  params.output = output_params(o.fit);
  params.target.threads = params.output.threads = o.target_threads;
  params.threads = o.threads;
  params.resume = !o.no_resume;
  params.shard = shard_of(o.shard);
  const std::vector<pipeline::BatchTarget> targets =
      pipeline::shard_targets(pipeline::list_targets(o.targets), params.shard);
  const bool any_auto = std::any_of(targets.begin(), targets.end(), [](const auto& t) { return t.landmarks.empty(); });
  const auto model = load_model_if_needed(o.fit.backend, any_auto);
  const pipeline::FaceTemplate tmpl = prepare_template(o.fit, params.output.expressions, model.get(), any_auto);
  if (!o.fit.quiet && ::isatty(STDERR_FILENO)) params.progress = print_progress;
  pipeline::BatchFiles files;
  const pipeline::BatchResult r = pipeline::run_batch(tmpl, targets, model.get(), o.out, params, &files);
  if (!o.fit.quiet) print_summary(r, files, params.shard.count > 1 ? " (shard " + o.shard + ")" : "");
  return r.count(pipeline::TargetStatus::Failed) > 0 ? kPartialFailure : kOk;
}

int run_report(const ReportOptions& o) {
  pipeline::BatchFiles files;
  const pipeline::BatchResult r = pipeline::merge_shards(o.out, {}, &files);
  if (!o.quiet) print_summary(r, files, " (merged shards)");
  return r.count(pipeline::TargetStatus::Failed) > 0 ? kPartialFailure : kOk;
}

}  // namespace fx::cli
