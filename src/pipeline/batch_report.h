// facexfer — one page for the person who runs a batch: report.html and a 3D viewer.
#pragma once

#include "core/config.h"

#include <string>

namespace fx::pipeline {

struct BatchResult;

struct ReportParams {
  //! Debian's libjs-three by default (FACEXFER_THREE_JS_DIR): three.min.js and the classic-script GLTFLoader/OrbitControls
  //! are copied from here next to the report, so the pages need no network.
  std::string three_js_dir = config::kThreeJsDir;
};

struct ReportResult {
  bool viewer = false;  //!< three.js was found and copied: viewer.html works
  std::string note;     //!< why not, when not
};

//! Writes `out_dir/<stem>.html` (sortable table of the batch, failures and flagged targets
//! first, thumbnails of each target's preview.png linking to its files and viewer, histograms of
//! surface distance and landmark confidence), `out_dir/viewer.html` (loads `<name>/<name>.glb`
//! given as `viewer.html?target=<name>`: orbit camera, a slider per expression, the animation,
//! the target as an overlay) and `out_dir/three/` — those two only when three.js is found in
//! `params.three_js_dir` (ReportResult::viewer; else a note on the page). Atomic per file.
//! Throws IoError. `stem` names the report (shards write "report-shard-K-of-N").
ReportResult write_batch_report(const BatchResult& result, const std::string& out_dir, const ReportParams& params = {},
                                const std::string& stem = "report");

}  // namespace fx::pipeline
