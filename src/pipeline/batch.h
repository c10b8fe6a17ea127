// facexfer — many targets, one template: parallel, resumable, shardable, never dying on one target.
#pragma once

#include "pipeline/fit_target.h"

#include <functional>
#include <string>
#include <vector>

namespace fx::pipeline {

struct BatchTarget {
  std::string name;       //!< output folder name (unique in the batch)
  std::string mesh;
  std::string landmarks;  //!< optional landmark file
};

//! The targets of a batch: every OBJ/PLY file in a folder (sorted; not recursive), or the rows of
//! a CSV list `mesh[,landmarks[,name]]` (header `mesh,landmarks,name` optional; relative paths are
//! relative to the CSV's folder). Names are the file stems, made unique with the extension
//! ("head_ply") when two files share one. Throws IoError/ParseError naming the folder or file.
std::vector<BatchTarget> list_targets(const std::string& folder_or_csv);

//! Deterministic split of a collection across `count` machines: target `name` belongs to shard
//! `index` (1-based) when the FNV-1a hash of its name is `index - 1` modulo `count`. Stable when
//! targets are added or removed, unlike a split by position.
bool in_shard(const std::string& name, int index, int count);

enum class TargetStatus { Done, Flagged, Skipped, Failed };
const char* to_string(TargetStatus s);

struct TargetOutcome {
  BatchTarget target;
  TargetStatus status = TargetStatus::Failed;
  std::string reason;                   //!< the error for Failed, the review flags for Flagged
  std::string landmarks_source;
  double landmark_confidence = -1;      //!< mean over the detected named points (-1: given)
  double surface_distance_mean_iod = 0; //!< of the skin, in outer inter-ocular distances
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
  int threads = 1;        //!< targets processed at once
  bool resume = true;     //!< skip targets whose output folder is complete
  FitTargetParams fit;
  //! Called after each target (from the worker that finished it, one call at a time).
  std::function<void(const BatchProgress&, const TargetOutcome&)> progress;
};

struct BatchResult {
  std::vector<TargetOutcome> outcomes;  //!< in the order of the targets given
  double seconds = 0;
  int count(TargetStatus s) const;
};

//! Runs every target into `out_dir/<name>/` (see fit_target). A target that throws is recorded
//! as Failed with its message and the batch goes on; output folders appear complete or not at
//! all, so a killed batch rerun with `resume` finishes the rest. `model` is needed for targets
//! without landmarks (they fail with a clear reason otherwise).
BatchResult run_batch(const FaceTemplate& tmpl, const std::vector<BatchTarget>& targets,
                      const detect::DlibFaceModel* model, const std::string& out_dir, const BatchParams& params);

//! Writes `out_dir/<stem>.json` and `<stem>.csv`: one row per target (status, reason, metrics,
//! seconds) and totals. Atomic.
void write_batch_summary(const BatchResult& result, const std::string& out_dir, const std::string& stem = "summary");

}  // namespace fx::pipeline
