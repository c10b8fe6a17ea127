// facexfer CLI — `landmarks`: automatic 3D landmarks on a mesh, with an overlay for review.
#include "cli/commands.h"
#include "cli/environment.h"
#include "cli/exit_codes.h"
#include "core/io/landmark_io.h"
#include "core/io/ljson_io.h"
#include "detect/dlib_face_model.h"
#include "detect/overlay.h"
#include "pipeline/target_landmarks.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

namespace fx::cli {

int run_landmarks(const LandmarksOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const std::string path = mesh_or_default(o.mesh);
  const auto model = load_model_if_needed(o.backend, true, o.shape_predictor);
  const bool refine =
      o.refine == Refine::Fit || (o.refine == Refine::Default && (!o.template_dir.empty() || find_default_template()));
  std::optional<pipeline::FaceTemplate> tmpl;
  if (refine) {
    FitOptions fo;
    fo.template_dir = o.template_dir;
    fo.backend = o.backend;
    fo.cache_dir = o.cache_dir;
    fo.no_cache = o.no_cache;
    tmpl = prepare_template(fo, false, model.get(), true);
  }
  pipeline::TargetLandmarksParams params;
  params.clean = !o.no_clean;
  params.fit.backend = o.backend;
  params.reference_file = o.reference;
  params.fit.paint_detection = !o.no_paint;
  const pipeline::TargetLandmarks r = pipeline::detect_target_landmarks(path, tmpl ? &*tmpl : nullptr, model.get(), params);
  if (std::filesystem::path(o.out).extension() == ".ljson")
    write_ljson(r.landmarks, o.out);  // menpo's format, for the researchers' tools
  else
    write_landmarks_json(r.landmarks, o.out);
  if (!o.overlay.empty()) pipeline::write_landmark_overlay(r, o.overlay);
  if (!o.depth_png.empty()) detect::write_depth_png(r.detection.frontal, o.depth_png);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.quiet) {
    int fused = 0;
    for (const auto& v : r.detection.views) fused += v.fused;
    std::printf("%s: %zu landmarks (%s; %d rejected), %zu views tried, %d fused (%s), inter-ocular %.4g, %.2f s\n",
                path.c_str(), r.landmarks.points.size(), r.refined ? "the template's, fitted" : "detected",
                r.detection.rejected, r.detection.views.size(), fused, r.detection_look.c_str(), r.detection.interocular,
                seconds);
    for (const std::string& p : r.colour_problems) std::printf("  colour: %s\n", p.c_str());
  }
  return kOk;
}

}  // namespace fx::cli
