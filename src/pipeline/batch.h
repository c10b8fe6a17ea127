// facexfer — many targets, one template: parallel, resumable, shardable, never dying on one target.
#pragma once

#include "pipeline/batch_report.h"
#include "pipeline/target_outputs.h"

#include <functional>
#include <string>
#include <vector>

namespace fx::pipeline {

struct BatchTarget {
  std::string name;       //!< output folder name (unique in the batch)
  std::string mesh;
  std::string landmarks;  //!< optional landmark file
  int index = 0;          //!< position in the whole target list (0-based), kept across shards
};

//! The targets of a batch: every OBJ/PLY/glTF file in a folder (sorted; not recursive), or the
//! rows of a CSV list `mesh[,landmarks[,name]]` (header `mesh,landmarks,name` optional; relative
//! paths are relative to the CSV's folder). Names are the file stems, made unique with the
//! extension ("head_ply") when two files share one. Throws IoError/ParseError naming the folder
//! or file, InvalidInputError for an empty list.
std::vector<BatchTarget> list_targets(const std::string& folder_or_csv);

//! One of `count` parts of a collection (1-based `index`), for running a batch on many machines.
struct Shard {
  int index = 1;
  int count = 1;
};

//! Deterministic split of a collection: target `name` belongs to shard `index` when the FNV-1a
//! hash of its name is `index - 1` modulo `count`. Stable when targets are added or removed,
//! unlike a split by position.
bool in_shard(const std::string& name, const Shard& shard);

//! The targets of `targets` that belong to `shard` (all of them for a single shard).
std::vector<BatchTarget> shard_targets(std::vector<BatchTarget> targets, const Shard& shard);

//! "summary" for a whole batch, "summary-shard-K-of-N" for one shard (and "report…" likewise).
std::string summary_stem(const Shard& shard);
std::string report_stem(const Shard& shard);

enum class TargetStatus { Done, Flagged, Skipped, Failed };
const char* to_string(TargetStatus s);

struct TargetOutcome {
  BatchTarget target;
  TargetStatus status = TargetStatus::Failed;
  std::string reason;                     //!< the error for Failed, the review flags for Flagged
  std::string landmarks_source;
  double landmark_confidence = -1;        //!< mean over the detected named points (-1: given)
  double surface_distance_mean_iod = 0;   //!< of the skin, in outer inter-ocular distances
  double landmark_residual_median_iod = 0;
  int folded_triangles = 0;
  double snapped_fraction = 0;
  double seconds = 0;
};

struct BatchProgress {
  int done = 0, failed = 0, skipped = 0, remaining = 0;
  double elapsed_seconds = 0;
};

struct BatchParams {
  int threads = 1;     //!< targets processed at once
  bool resume = true;  //!< skip targets whose output folder is complete
  Shard shard;         //!< which part of the collection this run is (names the summary files)
  TargetParams target;
  OutputParams output;
  ReportParams report;
  //! Called after each target (from the worker that finished it, one call at a time).
  std::function<void(const BatchProgress&, const TargetOutcome&)> progress;
};

struct BatchResult {
  std::vector<TargetOutcome> outcomes;  //!< in the order of the targets given
  double seconds = 0;
  Shard shard;
  int count(TargetStatus s) const;
};

//! What a batch run leaves besides the target folders.
struct BatchFiles {
  std::string summary_json, summary_csv, report_html;
  ReportResult report;
};

//! Runs every target into `out_dir/<name>/` (compute_target, then write_target). A target that
//! throws is recorded as Failed with its message and the batch goes on; output folders appear
//! complete or not at all, so a killed batch rerun with `resume` finishes the rest. `model` is
//! needed for targets without landmarks (they fail with a clear reason otherwise). Then writes
//! the summary and the report page (write_batch_files). Throws IoError when `out_dir` cannot be
//! made.
BatchResult run_batch(const FaceTemplate& tmpl, const std::vector<BatchTarget>& targets,
                      const detect::DlibFaceModel* model, const std::string& out_dir, const BatchParams& params,
                      BatchFiles* files = nullptr);

//! Writes `out_dir/<stem>.json` and `<stem>.csv` (one row per target: status, reason, metrics,
//! seconds; and totals; docs/formats.md) and the report page, stems from `result.shard`. Atomic.
BatchFiles write_batch_files(const BatchResult& result, const std::string& out_dir, const ReportParams& report = {});

//! Reads a summary JSON written by write_batch_files. Throws ParseError naming the file.
BatchResult read_batch_summary(const std::string& path);

//! Merges every shard's summary in `out_dir` (`summary-shard-K-of-N.json`, one N, every K present)
//! into `summary.json`, `summary.csv` and `report.html`, as if one batch had run: rows in the
//! order of the whole target list, `seconds` the sum of the shards' (machine time). Throws
//! InvalidInputError naming what is missing or inconsistent, IoError.
BatchResult merge_shards(const std::string& out_dir, const ReportParams& report = {}, BatchFiles* files = nullptr);

}  // namespace fx::pipeline
