// facexfer CLI — `fit`: one target, template topology out.
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "core/errors.h"
#include "core/io/data_paths.h"
#include "detect/dlib_face_model.h"
#include "pipeline/fit_target.h"

#include <cstdio>
#include <filesystem>
#include <memory>

namespace fx::cli {

std::string template_or_default(const std::string& dir) {
  if (!dir.empty()) return dir;
  if (auto t = find_default_template()) return t->string();
  throw IoError("../shared/data/ict-facekit/template",
                "no --template given and the default ICT-FaceKit template was not found (set FACEXFER_DATA)");
}

pipeline::FitTargetParams fit_params(const FitOptions& o) {
  if (o.projection != "closest" && o.projection != "vertex")
    throw InvalidInputError("--projection " + o.projection + ": use 'closest' or 'vertex'");
  const OutputOptions& out = o.output;
  if (out.transfer != "similarity" && out.transfer != "local")
    throw InvalidInputError("--transfer " + out.transfer + ": use 'similarity' or 'local'");
  if (out.sweep_frames < 0 || out.sweep_frames == 1) throw InvalidInputError("--sweep needs at least 2 frames per expression");
  if (!(out.fps > 0)) throw InvalidInputError("--fps must be positive");
  pipeline::FitTargetParams params;
  params.fit.slide = !o.no_slide;
  params.fit.relax = !o.no_relax;
  params.fit.smooth = !o.no_smooth;
  if (o.rbf_levels != std::vector<int>{-1}) {
    params.fit.rbf_levels.clear();
    for (int n : o.rbf_levels)
      if (n > 0) params.fit.rbf_levels.push_back(n);
    params.auto_rbf_levels = params.fit.rbf_levels;  // as given, for detected landmarks too
  }
  if (o.icp_rounds >= 0) params.fit.similarity_icp_rounds = o.icp_rounds;
  if (o.landmark_regularization >= 0)
    params.fit.landmark_regularization_iod = params.auto_landmark_regularization_iod = o.landmark_regularization;
  if (o.landmark_regularization >= 0 || !o.landmark_kernel.empty()) params.auto_landmark_rbf = true;
  if (o.no_brows) params.fit.ignore_brows = params.auto_ignore_brows = true;
  if (o.landmark_kernel == "gaussian") params.fit.landmark_kernel = params.auto_landmark_kernel = RbfKernel::Gaussian;
  else if (o.landmark_kernel == "linear") params.fit.landmark_kernel = params.auto_landmark_kernel = RbfKernel::Linear;
  else if (!o.landmark_kernel.empty()) throw InvalidInputError("--landmark-kernel " + o.landmark_kernel + ": use linear or gaussian");
  if (o.projection == "vertex") params.fit.projection.mode = ProjectionMode::NearestVertex;
  params.output = {.expressions = !out.no_expressions,
                   .ply = out.ply,
                   .glb = !out.no_glb,
                   .animation_csv = out.animation,
                   .sweep_frames = out.sweep_frames,
                   .fps = out.fps,
                   .frames = out.frames,
                   .preview = !out.no_preview};
  params.transfer.mode = out.transfer == "local" ? TransferMode::LocalFrames : TransferMode::Similarity;
  const auto backend = detect::parse_landmark_backend(o.backend);
  if (!backend) throw InvalidInputError("--backend " + o.backend + ": use dlib or geometric");
  params.backend = *backend;
  return params;
}

std::unique_ptr<detect::DlibFaceModel> load_model_if_needed(const FitOptions& o, bool needed) {
  if (!needed || o.backend != "dlib") return nullptr;
  return std::make_unique<detect::DlibFaceModel>();
}

pipeline::FaceTemplate prepare_template(const FitOptions& o, bool expressions, const detect::DlibFaceModel* model,
                                        bool detect_landmarks) {
  pipeline::FaceTemplate tmpl = pipeline::load_template(template_or_default(o.template_dir),
                                                        {.load_expressions = expressions, .landmarks_file = o.template_landmarks});
  if (detect_landmarks) {
    const auto backend = detect::parse_landmark_backend(o.backend);
    if (!backend) throw InvalidInputError("--backend " + o.backend + ": use dlib or geometric");
    pipeline::detect_template_landmarks(tmpl, *backend, model,
                                        o.no_cache ? std::string() : (o.cache_dir.empty() ? pipeline::default_cache_dir() : o.cache_dir));
  }
  return tmpl;
}

int run_fit(const FitOptions& o) {
  const pipeline::FitTargetParams params = fit_params(o);
  const bool automatic = o.target_landmarks.empty();
  const auto model = load_model_if_needed(o, automatic);
  const pipeline::FaceTemplate tmpl = prepare_template(o, params.output.expressions, model.get(), automatic);
  pipeline::TargetJob job;
  // OUT/<name>/<name>.glb: the folder names the target.
  job.name = std::filesystem::path(o.out).lexically_normal().filename().string();
  if (job.name.empty() || job.name == ".") job.name = std::filesystem::path(o.target).stem().string();
  job.target = o.target;
  job.landmarks = o.target_landmarks;
  job.out_dir = o.out;
  const pipeline::FitTargetResult r = pipeline::fit_target(tmpl, job, model.get(), params);
  if (!o.quiet) {
    std::printf("%s: %d landmark pairs (%s), surface distance mean %.4g max %.4g, folds %d -> %d, %d skin vertices "
                "followed the warp, %zu expressions, %.2f s -> %s\n",
                o.target.c_str(), r.fit.landmark_pairs, r.landmarks_source.c_str(), r.fit.mean_distance,
                r.fit.max_distance, r.fit.folded_before_relax, r.fit.folded_after, r.fit.unsnapped,
                params.output.expressions ? tmpl.expressions.size() : std::size_t{0}, r.seconds.back().second,
                o.out.c_str());
    for (const std::string& flag : r.review_flags) std::printf("  review: %s\n", flag.c_str());
  }
  return kOk;
}

}  // namespace fx::cli
