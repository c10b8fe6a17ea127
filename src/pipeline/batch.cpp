#include "pipeline/batch.h"

#include "core/errors.h"
#include "core/io/csv_rows.h"
#include "core/io/file_bytes.h"
#include "core/io/mesh_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <new>
#include <sstream>
#include <thread>

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace fx::pipeline {

namespace fs = std::filesystem;

namespace {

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

double mean_named_confidence(const LandmarkSet& set) {
  double sum = 0;
  int n = 0;
  for (const Landmark& l : set.points)
    if (l.confidence >= 0 && !ibug_index(l.name).has_value()) sum += l.confidence, ++n;
  if (n == 0)
    for (const Landmark& l : set.points)
      if (l.confidence >= 0) sum += l.confidence, ++n;
  return n ? sum / n : -1;
}

TargetOutcome outcome_of(const BatchTarget& t, const FitTargetResult& r, int skin_count) {
  TargetOutcome o;
  o.target = t;
  o.status = r.review_flags.empty() ? TargetStatus::Done : TargetStatus::Flagged;
  for (const std::string& f : r.review_flags) o.reason += (o.reason.empty() ? "" : "; ") + f;
  o.landmarks_source = r.landmarks_source;
  o.landmark_confidence = mean_named_confidence(r.landmarks);
  const double iod = r.interocular > 0 ? r.interocular : 1;
  o.surface_distance_mean_iod = r.fit.mean_distance / iod;
  o.landmark_residual_median_iod = r.landmark_residual_median_iod;
  o.folded_triangles = r.fit.folded_after;
  o.snapped_fraction = skin_count ? static_cast<double>(r.fit.snapped) / skin_count : 0;
  o.seconds = r.seconds.empty() ? 0 : r.seconds.back().second;
  return o;
}

// A complete earlier output: its metrics from report.json.
TargetOutcome outcome_from_report(const BatchTarget& t, const fs::path& dir, int skin_count) {
  TargetOutcome o;
  o.target = t;
  o.status = TargetStatus::Skipped;
  try {
    const nlohmann::json r = nlohmann::json::parse(read_file_bytes((dir / "report.json").string()));
    o.reason = "complete output from an earlier run";
    o.landmarks_source = r.value("landmarks_source", "");
    const double iod = r.value("interocular", 1.0);
    o.surface_distance_mean_iod = r.at("surface_distance").value("mean", 0.0) / (iod > 0 ? iod : 1);
    o.folded_triangles = r.at("folded_triangles").value("after", 0);
    o.snapped_fraction = skin_count ? r.at("skin_vertices").value("snapped", 0) / static_cast<double>(skin_count) : 0;
    o.landmark_residual_median_iod = r.value("landmark_residual_median_iod", 0.0);
    if (r.value("status", "done") == "flagged") {
      o.reason = "complete output from an earlier run, flagged: ";
      for (const auto& f : r.value("review", nlohmann::json::array())) o.reason += f.get<std::string>() + "; ";
    }
  } catch (const std::exception&) {
    o.reason = "complete output from an earlier run (report.json unreadable)";
  }
  return o;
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
    if (out.empty()) throw InvalidInputError(folder_or_csv + ": no .obj or .ply files in the folder");
  } else {
    if (!fs::exists(folder_or_csv, ec)) throw IoError(folder_or_csv, "no such folder or target list");
    out = read_target_csv(folder_or_csv);
    if (out.empty()) throw InvalidInputError(folder_or_csv + ": the target list is empty");
  }
  name_targets(out);
  return out;
}

bool in_shard(const std::string& name, int index, int count) {
  if (count <= 1) return true;
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a, 64 bit
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  return static_cast<int>(h % static_cast<std::uint64_t>(count)) == index - 1;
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
  return static_cast<int>(std::count_if(outcomes.begin(), outcomes.end(), [&](const TargetOutcome& o) { return o.status == s; }));
}

BatchResult run_batch(const FaceTemplate& tmpl, const std::vector<BatchTarget>& targets,
                      const detect::DlibFaceModel* model, const std::string& out_dir, const BatchParams& params) {
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw IoError(out_dir, "cannot create the output folder: " + ec.message());
  remove_stale_staging(out_dir);
  const int skin_count = static_cast<int>(std::count(tmpl.skin.begin(), tmpl.skin.end(), 1));

  BatchResult result;
  result.outcomes.resize(targets.size());
  std::atomic<std::size_t> next{0};
  std::mutex report_mutex;
  BatchProgress progress;
  progress.remaining = static_cast<int>(targets.size());

  auto work = [&] {
    for (std::size_t i = next++; i < targets.size(); i = next++) {
      const BatchTarget& t = targets[i];
      const fs::path dir = fs::path(out_dir) / t.name;
      TargetOutcome o;
      const auto t0 = std::chrono::steady_clock::now();
      if (params.resume && is_target_output(dir.string())) {
        o = outcome_from_report(t, dir, skin_count);
      } else {
        try {
          const TargetJob job{t.name, t.mesh, t.landmarks, dir.string()};
          o = outcome_of(t, fit_target(tmpl, job, model, params.fit), skin_count);
        } catch (const std::bad_alloc&) {
          o.target = t, o.status = TargetStatus::Failed, o.reason = "out of memory";
        } catch (const std::exception& e) {
          o.target = t, o.status = TargetStatus::Failed, o.reason = e.what();
        }
        o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
#ifdef __GLIBC__
      // Hand the target's freed memory back: without this glibc keeps the per-thread arenas'
      // high-water marks and a long batch creeps upwards.
      malloc_trim(0);
#endif
      std::lock_guard lock(report_mutex);
      result.outcomes[i] = o;
      --progress.remaining;
      if (o.status == TargetStatus::Failed) ++progress.failed;
      else if (o.status == TargetStatus::Skipped) ++progress.skipped;
      else ++progress.done;
      progress.elapsed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (params.progress) params.progress(progress, o);
    }
  };
  const int threads = std::clamp(params.threads, 1, std::max(1, static_cast<int>(targets.size())));
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (std::thread& th : pool) th.join();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void write_batch_summary(const BatchResult& result, const std::string& out_dir, const std::string& stem) {
  using nlohmann::json;
  json rows = json::array();
  std::ostringstream csv;
  csv << "name,status,reason,mesh,landmarks_source,landmark_confidence,surface_distance_mean_iod,"
         "landmark_residual_median_iod,folded_triangles,snapped_fraction,seconds\n";
  auto quoted = [](std::string s) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return q + "\"";
  };
  for (const TargetOutcome& o : result.outcomes) {
    rows.push_back({{"name", o.target.name},
                    {"mesh", o.target.mesh},
                    {"status", to_string(o.status)},
                    {"reason", o.reason},
                    {"landmarks_source", o.landmarks_source},
                    {"landmark_confidence", o.landmark_confidence},
                    {"surface_distance_mean_iod", o.surface_distance_mean_iod},
                    {"landmark_residual_median_iod", o.landmark_residual_median_iod},
                    {"folded_triangles", o.folded_triangles},
                    {"snapped_fraction", o.snapped_fraction},
                    {"seconds", o.seconds}});
    csv << quoted(o.target.name) << ',' << to_string(o.status) << ',' << quoted(o.reason) << ',' << quoted(o.target.mesh)
        << ',' << o.landmarks_source << ',' << o.landmark_confidence << ',' << o.surface_distance_mean_iod << ','
        << o.landmark_residual_median_iod << ',' << o.folded_triangles << ',' << o.snapped_fraction << ',' << o.seconds
        << '\n';
  }
  const json summary = {{"targets", result.outcomes.size()},
                        {"done", result.count(TargetStatus::Done)},
                        {"flagged", result.count(TargetStatus::Flagged)},
                        {"skipped", result.count(TargetStatus::Skipped)},
                        {"failed", result.count(TargetStatus::Failed)},
                        {"seconds", result.seconds},
                        {"rows", rows}};
  write_file_atomic((fs::path(out_dir) / (stem + ".json")).string(), summary.dump(1) + "\n");
  write_file_atomic((fs::path(out_dir) / (stem + ".csv")).string(), csv.str());
}

}  // namespace fx::pipeline
