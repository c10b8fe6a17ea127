// facexfer CLI — `fit`: one target, template topology out; and what fit, batch and compare share.
#include "cli/commands.h"
#include "cli/environment.h"
#include "cli/exit_codes.h"
#include "detect/dlib_face_model.h"
#include "pipeline/target_outputs.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <thread>

namespace fx::cli {

namespace {

// The command line's fit options on one of the two fits (given or detected landmarks).
void apply_fit_options(const FitOptions& o, fit::FitParams& p, bool detected) {
  p.slide = !o.no_slide;
  p.relax = !o.no_relax;
  p.smooth = !o.no_smooth;
  p.tuck.enabled = !o.no_tuck;
  p.lids.enabled = !o.no_seat_lids;
  p.similarity.outline = !o.no_outline;
  if (o.snap_hidden_parts) p.absent_parts.presence = 0;
  p.projection.mode = o.projection;
  if (o.rbf_levels) {
    p.warps.rbf_levels.clear();
    for (int n : *o.rbf_levels)
      if (n > 0) p.warps.rbf_levels.push_back(n);
  }
  if (o.icp_rounds) p.similarity.icp_rounds = *o.icp_rounds;
  if (o.landmark_regularization) p.warps.landmark_regularization_iod = *o.landmark_regularization;
  if (o.landmark_kernel) p.warps.landmark_kernel = *o.landmark_kernel;
  // Asking for a landmark RBF setting asks for the landmark RBF, also with detected landmarks.
  if (detected && (o.landmark_regularization || o.landmark_kernel)) p.warps.landmark_rbf = true;
  if (o.no_brows) p.landmark_pairs.ignore_brows = true;
}

}  // namespace

pipeline::TargetParams target_params(const FitOptions& o) {
  pipeline::TargetParams params;
  apply_fit_options(o, params.fit_given, false);
  apply_fit_options(o, params.fit_detected, true);
  params.backend = o.backend;
  params.transfer.mode = o.output.transfer;
  params.keep_contacts = !o.no_lid_contacts;
  params.paint_detection = !o.no_paint;
  params.repair_visible = !o.no_repair;
  return params;
}

pipeline::OutputParams output_params(const FitOptions& o) {
  const OutputOptions& out = o.output;
  pipeline::OutputParams params;
  params.expressions = !out.no_expressions;
  if (!out.formats.empty()) {
    auto chosen = [&](const char* format) { return std::ranges::find(out.formats, format) != out.formats.end(); };
    params.obj = chosen("obj");
    params.ply = chosen("ply");
    params.glb = chosen("glb");
    params.preview = chosen("preview");
  }
  params.ply = params.ply || out.ply;
  params.glb = params.glb && !out.no_glb;
  params.animation_csv = out.animation;
  params.sweep_frames = out.sweep_frames;
  params.fps = out.fps;
  params.frames = out.frames;
  params.preview = params.preview && !out.no_preview;
  return params;
}

std::unique_ptr<detect::DlibFaceModel> load_model_if_needed(detect::LandmarkBackend backend, bool needed,
                                                            const std::string& shape_predictor) {
  if (!needed || backend != detect::LandmarkBackend::Dlib) return nullptr;
  return std::make_unique<detect::DlibFaceModel>(shape_predictor.empty() ? detect::kDefaultShapePredictor : shape_predictor);
}

pipeline::FaceTemplate prepare_template(const FitOptions& o, bool expressions, const detect::DlibFaceModel* model,
                                        bool detect_landmarks) {
  // The template's detected landmarks and its hidden parts are kept between runs.
  const std::string cache = o.no_cache ? std::string() : cache_dir_or_default(o.cache_dir);
  pipeline::FaceTemplate tmpl =
      pipeline::load_template(template_or_default(o.template_dir),
                              {.load_expressions = expressions,
                               .landmarks_file = o.template_landmarks,
                               .cache_dir = cache,
                               .materials = {.mtl_file = o.template_mtl, .look_file = o.template_look, .shells = o.shells}});
  if (!o.quiet)
    for (const std::string& w : tmpl.materials.warnings) std::fprintf(stderr, "warning: template: %s\n", w.c_str());
  if (detect_landmarks) pipeline::detect_template_landmarks(tmpl, o.backend, model, cache);
  return tmpl;
}

int run_fit(const FitOptions& o) {
  pipeline::TargetParams params = target_params(o);
  params.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));  // one target: all cores
  pipeline::OutputParams output = output_params(o);
  output.threads = params.threads;
  pipeline::check_output_folder(o.out);  // refuse a foreign folder before the work
  const bool automatic = o.target_landmarks.empty();
  const auto model = load_model_if_needed(o.backend, automatic);
  const pipeline::FaceTemplate tmpl = prepare_template(o, output.expressions, model.get(), automatic);
  // OUT/<name>/<name>.glb: the folder names the target.
  std::string name = std::filesystem::path(o.out).lexically_normal().filename().string();
  if (name.empty() || name == ".") name = std::filesystem::path(o.target).stem().string();
  pipeline::TargetResult r = pipeline::compute_target(tmpl, {name, o.target, o.target_landmarks}, model.get(), params);
  const pipeline::StageSeconds written = pipeline::write_target(tmpl, r, o.out, output);
  if (!o.quiet) {
    std::printf(
        "%s: %d landmark pairs (%s%s%s), surface distance mean %.4g max %.4g, folds %d -> %d, %d skin vertices "
        "followed the warp, %zu expressions, %.2f s -> %s\n",
        o.target.c_str(), r.fit.landmark_pairs, pipeline::landmarks_source_text(r.landmark_source, r.landmark_file).c_str(),
        r.detection_look.empty() ? "" : ", ", r.detection_look.c_str(), r.fit.mean_distance, r.fit.max_distance,
        r.fit.folded_before_relax, r.fit.folded_after, r.fit.unsnapped,
        output.expressions ? tmpl.expressions.size() : std::size_t{0}, written.back().second, o.out.c_str());
    for (const pipeline::ReviewFlag& flag : r.review_flags) std::printf("  review: %s\n", flag.text.c_str());
    for (const std::string& p : r.colour_problems) std::printf("  colour: %s\n", p.c_str());
  }
  return kOk;
}

}  // namespace fx::cli
