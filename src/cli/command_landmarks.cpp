// facexfer CLI — `landmarks`: automatic 3D landmarks on a mesh, with an overlay for review.
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "core/clean/clean_mesh.h"
#include "core/errors.h"
#include "core/io/data_paths.h"
#include "core/io/landmark_io.h"
#include "core/io/mesh_io.h"
#include "detect/face_landmarks.h"
#include "detect/dlib_face_model.h"
#include "detect/landmark_backend.h"
#include "detect/overlay.h"
#include "pipeline/fit_target.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace fx::cli {

int run_landmarks(const LandmarksOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const std::string path = mesh_or_default(o.mesh);
  const auto backend = detect::parse_landmark_backend(o.backend);
  if (!backend) throw InvalidInputError("--backend " + o.backend + ": unknown backend (available: dlib, geometric)");
  const Mesh mesh = read_mesh(path);
  CleanResult cleaned;
  if (o.no_clean) cleaned.mesh = mesh;
  else cleaned = clean_mesh(mesh, {}, path);
  std::unique_ptr<detect::DlibFaceModel> model;
  if (*backend == detect::LandmarkBackend::Dlib)
    model = std::make_unique<detect::DlibFaceModel>(o.shape_predictor.empty() ? detect::kDefaultShapePredictor : o.shape_predictor);
  const bool refine = o.refine == "fit" || (o.refine.empty() && (!o.template_dir.empty() || find_default_template()));
  detect::LandmarkResult r = detect::detect_landmarks_with(*backend, cleaned.mesh.V, cleaned.mesh.F, model.get(), path);
  // Triangle ids refer to the input file's triangles.
  if (!o.no_clean)
    for (Landmark& l : r.landmarks.points)
      if (l.triangle >= 0) l.triangle = cleaned.triangle_origin[l.triangle];
  if (refine) {
    // The template, fitted with the detected points, carries its own landmarks onto the mesh.
    FitOptions fo;
    fo.template_dir = o.template_dir;
    fo.backend = o.backend;
    fo.cache_dir = o.cache_dir;
    fo.no_cache = o.no_cache;
    const pipeline::FaceTemplate tmpl = prepare_template(fo, false, model.get(), true);
    pipeline::FitTargetParams params;
    params.backend = *backend;
    params.output.expressions = false;
    pipeline::TargetJob job;
    job.name = std::filesystem::path(path).stem().string();
    job.target = path;
    job.detected = &r.landmarks;  // out_dir empty: compute only
    LandmarkSet fitted = pipeline::fit_target(tmpl, job, model.get(), params).fitted_landmarks;
    for (Landmark& l : fitted.points) l.triangle = -1, l.barycentric.setZero();  // they referred to the template
    r.landmarks = std::move(fitted);
  }
  write_landmarks_json(r.landmarks, o.out);
  if (!o.overlay.empty()) {
    std::vector<detect::OverlayPoint> pts;
    const Eigen::MatrixX2d px = detect::project_landmarks(r.landmarks, r.frontal.camera);
    for (std::size_t i = 0; i < r.landmarks.points.size(); ++i) {
      const std::string& name = r.landmarks.points[i].name;
      const bool semantic = name.rfind("ibug68_", 0) != 0;
      pts.push_back({px.row(i).transpose(), semantic ? name : "", semantic ? Eigen::Vector3i(255, 255, 0) : Eigen::Vector3i(0, 255, 0)});
    }
    if (!o.reference.empty()) {
      const LandmarkSet ref = read_landmarks(o.reference, &mesh);
      const Eigen::MatrixX2d rpx = detect::project_landmarks(ref, r.frontal.camera);
      for (std::size_t i = 0; i < ref.points.size(); ++i) pts.push_back({rpx.row(i).transpose(), "", Eigen::Vector3i(255, 40, 40)});
    }
    detect::write_overlay_png(r.frontal, pts, o.overlay);
  }
  if (!o.depth_png.empty()) detect::write_depth_png(r.frontal, o.depth_png);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.quiet) {
    int fused = 0;
    for (const auto& v : r.views) fused += v.fused;
    std::printf("%s: %zu landmarks (%s; %d rejected), %zu views tried, %d fused, inter-ocular %.4g, %.2f s\n",
                path.c_str(), r.landmarks.points.size(), refine ? "the template's, fitted" : "detected", r.rejected,
                r.views.size(), fused, r.interocular, seconds);
  }
  return kOk;
}

}  // namespace fx::cli
