// facexfer CLI — one function per subcommand; main.cpp only parses arguments into these options
// (CLI11 checks every choice and range there). Each command resolves paths and the environment,
// calls one library function and prints.
#pragma once

#include "core/deform/expression_transfer.h"
#include "core/deform/project_to_surface.h"
#include "core/deform/rbf_warp.h"
#include "detect/landmark_backend.h"
#include "pipeline/template_materials.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fx::detect {
class DlibFaceModel;
}
namespace fx::pipeline {
struct FaceTemplate;
struct OutputParams;
struct TargetParams;
}  // namespace fx::pipeline

namespace fx::cli {

struct InfoOptions {
  std::string mesh;
  bool json = false;
  bool allow_non_finite = false;
};

struct CleanOptions {
  std::string mesh;
  std::string out;
  std::string report;
  bool no_weld = false;
  bool keep_pieces = false;
  bool allow_non_finite = false;
  bool quiet = false;
};

enum class Refine { Default, Fit, None };  //!< Default: Fit when a template is given or found

struct LandmarksOptions {
  std::string mesh;
  std::string out;
  std::string overlay;
  std::string depth_png;
  std::string reference;
  detect::LandmarkBackend backend = detect::LandmarkBackend::Dlib;
  std::string shape_predictor;
  Refine refine = Refine::Default;
  std::string template_dir;
  std::string cache_dir;
  bool no_cache = false;
  bool no_clean = false;
  bool no_paint = false;
  bool quiet = false;
};

//! What fit and batch write per target (see pipeline::OutputParams).
struct OutputOptions {
  //! --outputs: of obj, ply, glb, preview; empty: the library's defaults (obj, glb, preview).
  std::vector<std::string> formats;
  bool no_expressions = false;
  bool ply = false;
  bool no_glb = false;
  std::string animation;
  int sweep_frames = 0;
  double fps = 30;
  bool frames = false;
  bool no_preview = false;
  TransferMode transfer = TransferMode::Similarity;
};

//! Fit and output options shared by fit, batch and compare. Unset optionals keep the library's
//! defaults (which differ between given and detected landmarks).
struct FitOptions {
  std::string template_dir;
  std::string target;
  std::string out;
  std::string target_landmarks;
  std::string template_landmarks;
  std::string template_mtl;   //!< --mtl: the template's material library
  std::string template_look;  //!< --materials: the template's look file
  pipeline::ShellMode shells = pipeline::ShellMode::Transparent;
  ProjectionMode projection = ProjectionMode::ClosestPoint;
  std::optional<std::vector<int>> rbf_levels;
  std::optional<int> icp_rounds;
  std::optional<double> landmark_regularization;
  std::optional<RbfKernel> landmark_kernel;
  bool no_brows = false;
  bool no_slide = false;
  bool no_relax = false;
  bool no_smooth = false;
  bool no_tuck = false;
  bool no_seat_lids = false;
  bool no_lid_contacts = false;
  bool snap_hidden_parts = false;
  bool no_paint = false;
  bool no_outline = false;
  bool no_repair = false;
  bool quiet = false;
  OutputOptions output;
  std::string cache_dir;  //!< empty: cache_dir_or_default
  bool no_cache = false;
  detect::LandmarkBackend backend = detect::LandmarkBackend::Dlib;
};

struct BatchOptions {
  FitOptions fit;  //!< template, fit and output options (target/out/landmarks unused)
  std::string targets;
  std::string out;
  int threads = 1;
  //! Threads within each target (TargetParams::threads, OutputParams::threads): jobs × this many
  //! threads run at once, so the default keeps one per job.
  int target_threads = 1;
  std::string shard;  //!< "K/N", checked by main.cpp
  bool no_resume = false;
};

struct CompareOptions {
  FitOptions fit;
  std::string target, manual;  //!< one target
  std::string targets;         //!< or a CSV list mesh,manual[,name]
  std::string out;
  double mm_per_unit = 0;  //!< from --units mm|cm|m: also report mm
};

struct ReportOptions {
  std::string out;
  bool quiet = false;
};

int run_info(const InfoOptions& o);
int run_clean(const CleanOptions& o);
int run_landmarks(const LandmarksOptions& o);
int run_fit(const FitOptions& o);
int run_batch(const BatchOptions& o);
int run_compare(const CompareOptions& o);
int run_report(const ReportOptions& o);

// Shared by the commands that fit.

//! The pipeline's parameters from the fit options.
pipeline::TargetParams target_params(const FitOptions& o);
pipeline::OutputParams output_params(const FitOptions& o);
//! The dlib model when `backend` needs it and `needed` (some target has no landmark file).
std::unique_ptr<detect::DlibFaceModel> load_model_if_needed(detect::LandmarkBackend backend, bool needed,
                                                            const std::string& shape_predictor = "");
//! Loads the template (--template or the default) and, when `detect_landmarks`, its automatic
//! landmarks (cached on disk unless `o.no_cache`).
pipeline::FaceTemplate prepare_template(const FitOptions& o, bool expressions, const detect::DlibFaceModel* model,
                                        bool detect_landmarks);

}  // namespace fx::cli
