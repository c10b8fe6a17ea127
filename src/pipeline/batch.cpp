#include "pipeline/batch.h"

#include "core/errors.h"
#include "core/hash.h"
#include "core/io/csv_rows.h"
#include "core/io/file_bytes.h"
#include "core/io/mesh_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <new>
#include <numeric>
#include <regex>
#include <sstream>
#include <thread>

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace fx::pipeline {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Names from file stems; a stem shared by several files gets its extension appended.
void name_targets(std::vector<BatchTarget>& targets) {
  std::map<std::string, int> uses;
  for (BatchTarget& t : targets)
    if (t.name.empty()) ++uses[fs::path(t.mesh).stem().string()];
  std::map<std::string, int> taken;
  for (BatchTarget& t : targets) {
    if (!t.name.empty()) continue;
    const fs::path p(t.mesh);
    t.name = p.stem().string();
    if (uses[t.name] > 1) {
      std::string ext = p.extension().string();
      if (!ext.empty()) ext.erase(0, 1);
      t.name += "_" + ext;
    }
  }
  for (BatchTarget& t : targets)
    if (++taken[t.name] > 1) t.name += "_" + std::to_string(taken[t.name]);  // same stem and extension
}

std::vector<BatchTarget> read_target_csv(const std::string& path) {
  const fs::path base = fs::path(path).parent_path();
  std::vector<BatchTarget> out;
  for (const CsvRow& row : read_csv_rows(path)) {
    const std::vector<std::string>& cells = row.cells;
    const int number = row.line;
    if (cells.empty() || cells.size() > 3) throw ParseError(path, "expected 'mesh[,landmarks[,name]]'", number);
    if (out.empty() && (cells[0] == "mesh" || cells[0] == "target")) continue;  // header
    auto resolve = [&](const std::string& p) { return p.empty() || fs::path(p).is_absolute() ? p : (base / p).string(); };
    BatchTarget t;
    t.mesh = resolve(cells[0]);
    if (t.mesh.empty()) throw ParseError(path, "empty mesh path", number);
    if (cells.size() > 1) t.landmarks = resolve(cells[1]);
    if (cells.size() > 2) {
      t.name = cells[2];
      if (t.name.find('/') != std::string::npos || t.name == "." || t.name == "..")
        throw ParseError(path, "target name '" + t.name + "' is not a plain folder name", number);
    }
    out.push_back(std::move(t));
  }
  return out;
}

TargetOutcome outcome_of(const BatchTarget& t, const TargetResult& r) {
  TargetOutcome o;
  o.target = t;
  o.status = r.review_flags.empty() ? TargetStatus::Done : TargetStatus::Flagged;
  o.reason = flags_text(r.review_flags);
  o.severity = severity_of(r.review_flags);
  o.landmarks_source = landmarks_source_text(r.landmark_source, r.landmark_file);
  o.landmark_confidence = mean_named_confidence(r.landmarks);
  const double iod = r.interocular > 0 ? r.interocular : 1;
  o.surface_distance_mean_iod = r.review.coverage.mean_distance / iod;
  o.coverage = r.review.coverage.coverage;
  o.on_surface = r.review.coverage.on_surface;
  for (const ShapeVisibility& s : r.review.visibility)
    o.visible_inside_out_per_10k = std::max(o.visible_inside_out_per_10k, s.per_10k);
  o.landmark_residual_median_iod = r.landmark_residual_median_iod;
  o.folded_triangles = r.fit.folded_after;
  o.inside_out_triangles = r.fit.inside_out;
  return o;
}

// A complete earlier output: its metrics from report.json.
TargetOutcome outcome_from_report(const BatchTarget& t, const fs::path& dir) {
  TargetOutcome o;
  o.target = t;
  o.status = TargetStatus::Skipped;
  try {
    const nlohmann::json r = nlohmann::json::parse(read_file_bytes((dir / "report.json").string()));
    o.reason = "complete output from an earlier run";
    o.landmarks_source = r.value("landmarks_source", "");
    o.folded_triangles = r.at("folded_triangles").value("after", 0);
    o.inside_out_triangles = r.contains("inside_out_triangles") ? r["inside_out_triangles"].value("after", 0) : 0;
    o.landmark_residual_median_iod = r.value("landmark_residual_median_iod", 0.0);
    const nlohmann::json& review = r.at("review");
    if (review.is_array()) {  // a report written before the review gate (2026-12-25): its flags only
      o.severity = review.empty() ? 0.0 : 1.0;
      if (!review.empty()) o.reason = "complete output from an earlier run, flagged: ";
      for (const auto& f : review) o.reason += f.get<std::string>() + "; ";
      return o;
    }
    o.severity = review.value("severity", 0.0);
    o.coverage = review.at("coverage").value("visible_skin", 0.0);
    o.surface_distance_mean_iod = review.at("covered_skin").value("mean_distance_iod", 0.0);
    o.on_surface = review.at("covered_skin").value("on_surface", 0.0);
    for (const auto& s : review.at("visible_inside_out"))
      o.visible_inside_out_per_10k = std::max(o.visible_inside_out_per_10k, s.value("per_10k", 0.0));
    if (r.value("status", "done") == "flagged") {
      o.reason = "complete output from an earlier run, flagged: ";
      for (const auto& f : review.at("flags")) o.reason += f.value("text", "") + "; ";
    }
  } catch (const std::exception&) {
    o.reason = "complete output from an earlier run (report.json unreadable)";
  }
  return o;
}

TargetOutcome process_target(const FaceTemplate& tmpl, const BatchTarget& t, const detect::DlibFaceModel* model,
                             const fs::path& dir, const BatchParams& params) {
  if (params.resume && is_target_output(dir.string())) return outcome_from_report(t, dir);
  const auto start = Clock::now();
  TargetOutcome o;
  try {
    check_output_folder(dir.string());  // a foreign folder is refused before the work
    TargetResult r = compute_target(tmpl, {t.name, t.mesh, t.landmarks}, model, params.target);
    write_target(tmpl, r, dir.string(), params.output);
    o = outcome_of(t, r);
  } catch (const std::bad_alloc&) {
    o.target = t, o.status = TargetStatus::Failed, o.reason = "out of memory";
  } catch (const std::exception& e) {
    o.target = t, o.status = TargetStatus::Failed, o.reason = e.what();
  }
  o.seconds = since(start);
  return o;
}

TargetStatus status_named(const std::string& s, const std::string& path) {
  for (TargetStatus t : {TargetStatus::Done, TargetStatus::Flagged, TargetStatus::Skipped, TargetStatus::Failed})
    if (s == to_string(t)) return t;
  throw ParseError(path, "unknown target status '" + s + "'", std::nullopt, std::nullopt);
}

std::string summary_csv(const BatchResult& result) {
  std::ostringstream csv;
  csv << "name,status,severity,reason,mesh,landmarks_source,landmark_confidence,coverage,surface_distance_mean_iod,"
         "on_surface,visible_inside_out_per_10k,landmark_residual_median_iod,folded_triangles,inside_out_triangles,"
         "seconds\n";
  for (const TargetOutcome* p : by_severity(result.outcomes)) {
    const TargetOutcome& o = *p;
    csv << csv_quoted(o.target.name) << ',' << to_string(o.status) << ',' << o.severity << ',' << csv_quoted(o.reason) << ','
        << csv_quoted(o.target.mesh) << ',' << o.landmarks_source << ',' << o.landmark_confidence << ',' << o.coverage << ','
        << o.surface_distance_mean_iod << ',' << o.on_surface << ',' << o.visible_inside_out_per_10k << ','
        << o.landmark_residual_median_iod << ',' << o.folded_triangles << ',' << o.inside_out_triangles << ',' << o.seconds
        << '\n';
  }
  return csv.str();
}

nlohmann::json summary_json(const BatchResult& result) {
  using nlohmann::json;
  json rows = json::array();
  for (const TargetOutcome* p : by_severity(result.outcomes)) {
    const TargetOutcome& o = *p;
    rows.push_back({{"name", o.target.name},
                    {"index", o.target.index},
                    {"mesh", o.target.mesh},
                    {"status", to_string(o.status)},
                    {"severity", o.severity},
                    {"reason", o.reason},
                    {"landmarks_source", o.landmarks_source},
                    {"landmark_confidence", o.landmark_confidence},
                    {"coverage", o.coverage},
                    {"surface_distance_mean_iod", o.surface_distance_mean_iod},
                    {"on_surface", o.on_surface},
                    {"visible_inside_out_per_10k", o.visible_inside_out_per_10k},
                    {"landmark_residual_median_iod", o.landmark_residual_median_iod},
                    {"folded_triangles", o.folded_triangles},
                    {"inside_out_triangles", o.inside_out_triangles},
                    {"seconds", o.seconds}});
  }
  return {{"targets", result.outcomes.size()},
          {"done", result.count(TargetStatus::Done)},
          {"flagged", result.count(TargetStatus::Flagged)},
          {"skipped", result.count(TargetStatus::Skipped)},
          {"failed", result.count(TargetStatus::Failed)},
          {"seconds", result.seconds},
          {"shard", {{"index", result.shard.index}, {"count", result.shard.count}}},
          {"rows", rows}};
}

}  // namespace

std::vector<BatchTarget> list_targets(const std::string& folder_or_csv) {
  std::vector<BatchTarget> out;
  std::error_code ec;
  if (fs::is_directory(folder_or_csv, ec)) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(folder_or_csv, ec))
      if (e.is_regular_file(ec) && is_mesh_path(e.path().string())) files.push_back(e.path());
    if (ec) throw IoError(folder_or_csv, "cannot list the folder: " + ec.message());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) out.push_back({"", f.string(), ""});
    if (out.empty()) throw InvalidInputError(folder_or_csv + ": no mesh files (.obj, .ply, .glb, .gltf) in the folder");
  } else {
    if (!fs::exists(folder_or_csv, ec)) throw IoError(folder_or_csv, "no such folder or target list");
    out = read_target_csv(folder_or_csv);
    if (out.empty()) throw InvalidInputError(folder_or_csv + ": the target list is empty");
  }
  name_targets(out);
  for (std::size_t i = 0; i < out.size(); ++i) out[i].index = static_cast<int>(i);
  return out;
}

std::optional<Shard> parse_shard(const std::string& text) {
  int k = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &k, &slash, &n, &extra) != 3 || slash != '/' || n < 1 || k < 1 || k > n)
    return std::nullopt;
  return Shard{k, n};
}

bool in_shard(const std::string& name, const Shard& shard) {
  if (shard.count <= 1) return true;
  const std::uint64_t h = Fnv1a().add(name).value();
  return static_cast<int>(h % static_cast<std::uint64_t>(shard.count)) == shard.index - 1;
}

std::vector<BatchTarget> shard_targets(std::vector<BatchTarget> targets, const Shard& shard) {
  std::erase_if(targets, [&](const BatchTarget& t) { return !in_shard(t.name, shard); });
  return targets;
}

std::string summary_stem(const Shard& s) {
  return s.count > 1 ? "summary-shard-" + std::to_string(s.index) + "-of-" + std::to_string(s.count) : "summary";
}

std::string report_stem(const Shard& s) {
  return s.count > 1 ? "report-shard-" + std::to_string(s.index) + "-of-" + std::to_string(s.count) : "report";
}

const char* to_string(TargetStatus s) {
  switch (s) {
    case TargetStatus::Done: return "done";
    case TargetStatus::Flagged: return "flagged";
    case TargetStatus::Skipped: return "skipped";
    case TargetStatus::Failed: return "failed";
  }
  return "failed";
}

int BatchResult::count(TargetStatus s) const {
  return static_cast<int>(
      std::count_if(outcomes.begin(), outcomes.end(), [&](const TargetOutcome& o) { return o.status == s; }));
}

std::vector<std::size_t> processing_order(const std::vector<BatchTarget>& targets, int threads) {
  std::vector<std::size_t> order(targets.size());
  std::iota(order.begin(), order.end(), 0);
  if (threads <= 1) return order;
  std::vector<std::uintmax_t> size(targets.size(), 0);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    std::error_code ec;
    const std::uintmax_t bytes = fs::file_size(targets[i].mesh, ec);
    size[i] = ec ? 0 : bytes;
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return size[a] > size[b]; });
  return order;
}

BatchResult run_batch(const FaceTemplate& tmpl, const std::vector<BatchTarget>& targets, const detect::DlibFaceModel* model,
                      const std::string& out_dir, const BatchParams& params, BatchFiles* files) {
  const auto start = Clock::now();
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw IoError(out_dir, "cannot create the output folder: " + ec.message());
  remove_stale_staging(out_dir);

  BatchResult result;
  result.shard = params.shard;
  result.outcomes.resize(targets.size());
  std::atomic<std::size_t> next{0};
  std::mutex report_mutex;
  BatchProgress progress;
  progress.remaining = static_cast<int>(targets.size());
  const std::vector<std::size_t> order = processing_order(targets, params.threads);
  auto work = [&] {
    for (std::size_t n = next++; n < order.size(); n = next++) {
      const std::size_t i = order[n];
      const TargetOutcome o = process_target(tmpl, targets[i], model, fs::path(out_dir) / targets[i].name, params);
#ifdef __GLIBC__
      // Hand the target's freed memory back: without this glibc keeps the per-thread arenas'
      // high-water marks and a long batch creeps upwards.
      malloc_trim(0);
#endif
      std::lock_guard lock(report_mutex);
      result.outcomes[i] = o;
      --progress.remaining;
      if (o.status == TargetStatus::Failed)
        ++progress.failed;
      else if (o.status == TargetStatus::Skipped)
        ++progress.skipped;
      else
        ++progress.done;
      progress.elapsed_seconds = since(start);
      if (params.progress) params.progress(progress, o);
    }
  };
  const int threads = std::clamp(params.threads, 1, std::max(1, static_cast<int>(targets.size())));
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (std::thread& th : pool) th.join();
  result.seconds = since(start);
  const BatchFiles written = write_batch_files(result, out_dir, params.report);
  if (files) *files = written;
  return result;
}

BatchFiles write_batch_files(const BatchResult& result, const std::string& out_dir, const ReportParams& report) {
  BatchFiles f;
  const std::string stem = summary_stem(result.shard);
  f.summary_json = (fs::path(out_dir) / (stem + ".json")).string();
  f.summary_csv = (fs::path(out_dir) / (stem + ".csv")).string();
  write_file_atomic(f.summary_json, summary_json(result).dump(1) + "\n");
  write_file_atomic(f.summary_csv, summary_csv(result));
  const std::string report_name = report_stem(result.shard);
  f.report = write_batch_report(result, out_dir, report, report_name);
  f.report_html = (fs::path(out_dir) / (report_name + ".html")).string();
  return f;
}

std::vector<const TargetOutcome*> by_severity(const std::vector<TargetOutcome>& outcomes) {
  std::vector<const TargetOutcome*> rows;
  rows.reserve(outcomes.size());
  for (const TargetOutcome& o : outcomes) rows.push_back(&o);
  const auto key = [](const TargetOutcome* o) {
    return o->status == TargetStatus::Failed ? std::numeric_limits<double>::infinity() : o->severity;
  };
  std::stable_sort(rows.begin(), rows.end(), [&](const TargetOutcome* a, const TargetOutcome* b) {
    if (key(a) != key(b)) return key(a) > key(b);
    return a->target.index < b->target.index;
  });
  return rows;
}

BatchResult read_batch_summary(const std::string& path) {
  BatchResult r;
  try {
    const nlohmann::json j = nlohmann::json::parse(read_file_bytes(path));
    r.seconds = j.at("seconds").get<double>();
    if (j.contains("shard")) r.shard = {j["shard"].at("index").get<int>(), j["shard"].at("count").get<int>()};
    for (const auto& row : j.at("rows")) {
      TargetOutcome o;
      o.target.name = row.at("name").get<std::string>();
      o.target.index = row.value("index", static_cast<int>(r.outcomes.size()));
      o.target.mesh = row.at("mesh").get<std::string>();
      o.status = status_named(row.at("status").get<std::string>(), path);
      o.reason = row.at("reason").get<std::string>();
      o.landmarks_source = row.at("landmarks_source").get<std::string>();
      o.landmark_confidence = row.at("landmark_confidence").get<double>();
      o.severity = row.at("severity").get<double>();
      o.coverage = row.at("coverage").get<double>();
      o.surface_distance_mean_iod = row.at("surface_distance_mean_iod").get<double>();
      o.on_surface = row.at("on_surface").get<double>();
      o.visible_inside_out_per_10k = row.at("visible_inside_out_per_10k").get<double>();
      o.landmark_residual_median_iod = row.at("landmark_residual_median_iod").get<double>();
      o.folded_triangles = row.at("folded_triangles").get<int>();
      o.inside_out_triangles = row.value("inside_out_triangles", 0);
      o.seconds = row.at("seconds").get<double>();
      r.outcomes.push_back(std::move(o));
    }
  } catch (const nlohmann::json::exception& e) {
    throw ParseError(path, std::string("not a facexfer batch summary: ") + e.what(), std::nullopt, std::nullopt);
  }
  // The rows are listed worst first: back into the targets' order.
  std::stable_sort(r.outcomes.begin(), r.outcomes.end(),
                   [](const TargetOutcome& a, const TargetOutcome& b) { return a.target.index < b.target.index; });
  return r;
}

BatchResult merge_shards(const std::string& out_dir, const ReportParams& report, BatchFiles* files) {
  static const std::regex shard_file(R"(summary-shard-(\d+)-of-(\d+)\.json)");
  std::map<int, std::string> parts;  // shard index → its summary
  int count = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out_dir, ec)) {
    std::smatch m;
    const std::string file = e.path().filename().string();
    if (!std::regex_match(file, m, shard_file)) continue;
    const int k = std::stoi(m[1]), n = std::stoi(m[2]);
    if (count != 0 && n != count)
      throw InvalidInputError(out_dir + ": shard summaries of different splits (of " + std::to_string(count) + " and of " +
                              std::to_string(n) + "); remove the stale ones");
    count = n;
    parts[k] = e.path().string();
  }
  if (ec) throw IoError(out_dir, "cannot list the folder: " + ec.message());
  if (parts.empty()) throw InvalidInputError(out_dir + ": no shard summaries (summary-shard-K-of-N.json) to merge");
  for (int k = 1; k <= count; ++k)
    if (!parts.count(k))
      throw InvalidInputError(out_dir + ": shard " + std::to_string(k) + " of " + std::to_string(count) +
                              " has no summary (not run, or not finished)");
  BatchResult merged;
  for (const auto& [k, path] : parts) {
    BatchResult part = read_batch_summary(path);
    merged.seconds += part.seconds;
    for (TargetOutcome& o : part.outcomes) merged.outcomes.push_back(std::move(o));
  }
  std::stable_sort(merged.outcomes.begin(), merged.outcomes.end(),
                   [](const TargetOutcome& a, const TargetOutcome& b) { return a.target.index < b.target.index; });
  const BatchFiles written = write_batch_files(merged, out_dir, report);
  if (files) *files = written;
  return merged;
}

}  // namespace fx::pipeline
