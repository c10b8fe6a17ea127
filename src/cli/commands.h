// facexfer CLI — one function per subcommand; main.cpp only parses arguments into these options.
#pragma once

#include <memory>
#include <string>
#include <vector>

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

struct LandmarksOptions {
  std::string mesh;
  std::string out;
  std::string overlay;
  std::string depth_png;
  std::string reference;
  std::string backend = "dlib";
  std::string shape_predictor;
  //! "fit": fit the template and write its landmarks where the fit put them; "none": the
  //! detector's points; empty: "fit" when a template is given or found, else "none".
  std::string refine;
  std::string template_dir;
  std::string cache_dir;
  bool no_cache = false;
  bool no_clean = false;
  bool quiet = false;
};

int run_info(const InfoOptions& o);
int run_clean(const CleanOptions& o);
int run_landmarks(const LandmarksOptions& o);

//! MESH, or the default template's neutral when MESH is empty (IoError when not found).
std::string mesh_or_default(const std::string& mesh);

}  // namespace fx::cli

namespace fx::cli {

//! What fit and batch write per target (see pipeline::OutputParams).
struct OutputOptions {
  bool no_expressions = false;
  bool ply = false;
  bool no_glb = false;
  std::string animation;
  int sweep_frames = 0;
  double fps = 30;
  bool frames = false;
  bool no_preview = false;
  std::string transfer = "similarity";
};

struct FitOptions {
  std::string template_dir;
  std::string target;
  std::string out;
  std::string target_landmarks;
  std::string template_landmarks;
  std::string projection = "closest";
  std::vector<int> rbf_levels{-1};  //!< -1: the library default
  int icp_rounds = -1;
  double landmark_regularization = -1;
  std::string landmark_kernel;
  bool no_brows = false;
  bool no_slide = false;
  bool no_relax = false;
  bool no_smooth = false;
  bool quiet = false;
  OutputOptions output;
  std::string cache_dir;  //!< empty: pipeline::default_cache_dir()
  bool no_cache = false;
  std::string backend = "dlib";  //!< automatic landmarks: dlib or geometric
};

int run_fit(const FitOptions& o);

struct BatchOptions {
  FitOptions fit;  //!< template, fit and output options (target/out/landmarks unused)
  std::string targets;
  std::string out;
  int threads = 1;
  std::string shard;
  bool no_resume = false;
};

int run_batch(const BatchOptions& o);

struct CompareOptions {
  FitOptions fit;
  std::string target, manual;  //!< one target
  std::string targets;         //!< or a CSV list mesh,manual[,name]
  std::string out;
  std::string units;           //!< mm, cm or m: also report mm
};

int run_compare(const CompareOptions& o);

}  // namespace fx::cli

namespace fx::pipeline {
struct FitTargetParams;
struct FaceTemplate;
}  // namespace fx::pipeline
namespace fx::detect {
class DlibFaceModel;
}

namespace fx::cli {

//! Pipeline parameters from fit's options (InvalidInputError on a bad value).
pipeline::FitTargetParams fit_params(const FitOptions& o);
//! Loads the template (or the default) and, with a model, detects its landmarks once.
//! `o.template_dir`/`o.template_landmarks`; the detected template landmarks are cached on disk
//! unless `o.no_cache`.
pipeline::FaceTemplate prepare_template(const FitOptions& o, bool expressions, const detect::DlibFaceModel* model,
                                        bool detect_landmarks);
//! The dlib model when `o.backend` needs it and `needed` (some target has no landmark file).
std::unique_ptr<detect::DlibFaceModel> load_model_if_needed(const FitOptions& o, bool needed);

//! --template DIR, or the default ICT-FaceKit template (IoError when not found).
std::string template_or_default(const std::string& dir);

}  // namespace fx::cli
