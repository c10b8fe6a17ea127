// facexfer — many targets, one template: parallel, resumable, shardable, never dying on one target.
#pragma once

#include "pipeline/batch_report.h"
#include "pipeline/target_outputs.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace fx::pipeline {

struct BatchTarget {
  std::string name;  //!< output folder name (unique in the batch)
  //! Mesh file path.
  std::string mesh;
  //! Empty: the landmarks are detected.
  std::string landmarks;  //!< optional landmark file
  int index = 0;          //!< position in the whole target list (0-based), kept across shards
};

//! The targets of a batch: every mesh file (is_mesh_path: .obj, .ply, .glb, .gltf) in a folder (sorted; not recursive), or
//! the rows of a CSV list `mesh[,landmarks[,name]]` (header `mesh,landmarks,name` optional; relative paths are relative to
//! the CSV's folder). Names are the file stems (unless the CSV names them), made unique with the extension ("head_ply") when
//! two files share one, then with a number. Throws IoError naming the folder or file when it is missing or cannot be listed,
//! ParseError for a malformed row (more than 3 cells, empty mesh, a name that is not a plain
//! folder name), InvalidInputError for an empty list.
std::vector<BatchTarget> list_targets(const std::string& folder_or_csv);

//! One of `count` parts of a collection (1-based `index`), for running a batch on many machines.
struct Shard {
  //! 1..count.
  int index = 1;
  //! ≥ 1; 1 is the whole collection.
  int count = 1;
};

//! "K/N" (1 ≤ K ≤ N, nothing else) as a Shard; nullopt for anything else.
std::optional<Shard> parse_shard(const std::string& text);

//! Deterministic split of a collection: target `name` belongs to shard `index` when the FNV-1a
//! hash of its name is `index - 1` modulo `count`. Stable when targets are added or removed,
//! unlike a split by position. Always true when `count` ≤ 1.
bool in_shard(const std::string& name, const Shard& shard);

//! The targets of `targets` that belong to `shard` (all of them for a single shard).
std::vector<BatchTarget> shard_targets(std::vector<BatchTarget> targets, const Shard& shard);

//! "summary" for a whole batch, "summary-shard-K-of-N" for one shard (and "report…" likewise).
std::string summary_stem(const Shard& shard);
std::string report_stem(const Shard& shard);

//! Done: written and passed the gate; Flagged: written, for review; Skipped: complete from an
//! earlier run; Failed: threw.
enum class TargetStatus { Done, Flagged, Skipped, Failed };
//! "done", "flagged", "skipped" or "failed".
const char* to_string(TargetStatus s);

struct TargetOutcome {
  BatchTarget target;
  TargetStatus status = TargetStatus::Failed;
  std::string reason;  //!< the error for Failed, the review flags for Flagged (worst first)
  //! The worst flag's severity (how many times over its limit; 0: none and for Failed, which
  //! by_severity lists first anyway).
  double severity = 0;
  //! "auto" or the landmark file.
  std::string landmarks_source;
  double landmark_confidence = -1;  //!< mean over the detected named points (-1: given)
  //! Of the covered skin (ReviewFigures::coverage), in outer inter-ocular distances.
  double surface_distance_mean_iod = 0;
  //! Of the visible skin, the share the target covers.
  double coverage = 0;
  //! Inside-out skin a viewer sees, per 10k skin pixels: the worst shape drawn.
  double visible_inside_out_per_10k = 0;
  //! Median landmark residual after the fit, IOD.
  double landmark_residual_median_iod = 0;
  //! Folded triangles left after relaxation.
  int folded_triangles = 0;
  //! Fitted skin triangles left lying on the target inside-out.
  int inside_out_triangles = 0;
  //! Of the covered skin, the share on the target.
  double on_surface = 0;
  //! Wall time of this target.
  double seconds = 0;
};

//! The outcomes as the summaries and the report list them, worst first: failed ones, then by the
//! severity of their worst review flag (flagged ones, and skipped ones flagged earlier), then the
//! rest; ties in the targets' order.
std::vector<const TargetOutcome*> by_severity(const std::vector<TargetOutcome>& outcomes);

struct BatchProgress {
  //! Targets so far (done counts flagged ones).
  int done = 0, failed = 0, skipped = 0, remaining = 0;
  //! Seconds since the batch started.
  double elapsed_seconds = 0;
};

struct BatchParams {
  int threads = 1;     //!< targets processed at once
  bool resume = true;  //!< skip targets whose output folder is complete
  Shard shard;         //!< which part of the collection this run is (names the summary files)
  //! How each target is computed.
  TargetParams target;
  //! What each target's folder holds.
  OutputParams output;
  //! Where the report page finds three.js.
  ReportParams report;
  //! Called after each target (from the worker that finished it, one call at a time).
  std::function<void(const BatchProgress&, const TargetOutcome&)> progress;
};

struct BatchResult {
  std::vector<TargetOutcome> outcomes;  //!< in the order of the targets given
  //! Wall time of the batch (merged: sum of the shards').
  double seconds = 0;
  //! The part this result covers.
  Shard shard;
  //! Outcomes with status `s`.
  int count(TargetStatus s) const;
};

//! What a batch run leaves besides the target folders.
struct BatchFiles {
  //! Paths written.
  std::string summary_json, summary_csv, report_html;
  //! Whether the 3D viewer was written.
  ReportResult report;
};

//! The order a batch's workers take `targets` in: as listed with one worker; with several, the
//! largest files first (longest processing time first, Graham 1969), so that the batch ends on
//! small targets rather than with one worker left on a dense scan. A file that cannot be read
//! counts as empty (its error is reported when it is processed). Outcomes keep the list's order.
std::vector<std::size_t> processing_order(const std::vector<BatchTarget>& targets, int threads);

//! Runs every target into `out_dir/<name>/` (compute_target, then write_target). A target that
//! throws is recorded as Failed with its message and the batch goes on; output folders appear
//! complete or not at all, so a killed batch rerun with `resume` finishes the rest. `model` is
//! needed for targets without landmarks with the dlib backend (they fail with a clear reason
//! otherwise). Stale staging folders in `out_dir` are removed first. Then writes the summary and
//! the report page (write_batch_files); returns the outcomes and, when `files` is given, what was
//! written. Throws IoError when `out_dir` cannot be made or the summary cannot be written.
BatchResult run_batch(const FaceTemplate& tmpl, const std::vector<BatchTarget>& targets, const detect::DlibFaceModel* model,
                      const std::string& out_dir, const BatchParams& params, BatchFiles* files = nullptr);

//! Writes `out_dir/<stem>.json` and `<stem>.csv` (one row per target: status, reason, metrics,
//! seconds; and totals; docs/formats.md) and the report page, stems from `result.shard`. Atomic
//! per file. Returns the paths written. Throws IoError.
BatchFiles write_batch_files(const BatchResult& result, const std::string& out_dir, const ReportParams& report = {});

//! Reads a summary JSON written by write_batch_files. Throws IoError when unreadable, ParseError
//! naming the file when it is not such a summary (or names an unknown status).
BatchResult read_batch_summary(const std::string& path);

//! Merges every shard's summary in `out_dir` (`summary-shard-K-of-N.json`, one N, every K present)
//! into `summary.json`, `summary.csv` and `report.html`, as if one batch had run: rows in the
//! order of the whole target list, `seconds` the sum of the shards' (machine time). Throws
//! InvalidInputError naming what is missing or inconsistent (no summaries, summaries of
//! different splits, a shard missing), IoError, ParseError for an unreadable summary.
BatchResult merge_shards(const std::string& out_dir, const ReportParams& report = {}, BatchFiles* files = nullptr);

}  // namespace fx::pipeline
