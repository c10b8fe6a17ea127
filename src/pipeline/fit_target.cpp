#include "pipeline/fit_target.h"

#include "core/clean/clean_mesh.h"
#include "core/errors.h"
#include "core/io/file_bytes.h"
#include "core/io/landmark_io.h"
#include "core/io/mesh_io.h"
#include "detect/face_landmarks.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>

namespace fx::pipeline {

namespace {
nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

FitTargetResult fit_target(const FaceTemplate& tmpl, const TargetJob& job, const detect::DlibFaceModel* model,
                           const FitTargetParams& params) {
  const auto start = std::chrono::steady_clock::now();
  FitTargetResult result;
  const Mesh target = read_mesh(job.target);
  const CleanResult cleaned = clean_mesh(target, {}, job.target);
  const auto t_clean = std::chrono::steady_clock::now();

  LandmarkSet landmarks;
  if (!job.landmarks.empty()) {
    landmarks = read_landmarks(job.landmarks, &target);
    result.landmarks_source = job.landmarks;
  } else {
    if (!model) throw InvalidInputError(job.target + ": no target landmarks given and no detector loaded");
    detect::LandmarkResult lr = detect::detect_landmarks(cleaned.mesh.V, cleaned.mesh.F, *model, {}, job.target);
    for (Landmark& l : lr.landmarks.points)
      if (l.triangle >= 0) l.triangle = cleaned.triangle_origin[l.triangle];
    landmarks = std::move(lr.landmarks);
    result.landmarks_source = "auto";
  }
  const auto t_landmarks = std::chrono::steady_clock::now();

  fit::FitInput in;
  in.template_V = &tmpl.neutral.V;
  in.template_F = &tmpl.neutral.F;
  in.skin = &tmpl.skin;
  // Pair like with like: detected target landmarks with the template's detected ones.
  const bool automatic = result.landmarks_source == "auto" && !tmpl.auto_landmarks.points.empty();
  in.template_landmarks = automatic ? &tmpl.auto_landmarks : &tmpl.landmarks;
  in.target_V = &cleaned.mesh.V;
  in.target_F = &cleaned.mesh.F;
  in.target_landmarks = &landmarks;
  fit::FitParams fp = params.fit;
  if (automatic) {
    fp.ignore_jaw_contour = true;
    fp.landmark_regularization_iod = params.auto_landmark_regularization_iod;
    fp.landmark_kernel = params.auto_landmark_kernel;
    fp.landmark_rbf = params.auto_landmark_rbf;
    fp.ignore_brows = params.auto_ignore_brows;
  }
  result.fit = fit::fit_template(in, fp);

  std::filesystem::create_directories(job.out_dir);
  Mesh out = tmpl.neutral;
  out.V = result.fit.V;
  out.N.resize(0, 3);  // normals of the template no longer apply
  out.polygons.normals.clear();
  write_mesh(out, (std::filesystem::path(job.out_dir) / "neutral.obj").string());
  write_landmarks_json(landmarks, (std::filesystem::path(job.out_dir) / "landmarks.json").string());
  const auto end = std::chrono::steady_clock::now();
  result.seconds = std::chrono::duration<double>(end - start).count();

  if (params.write_report) {
    using nlohmann::json;
    const fit::FitResult& f = result.fit;
    json residuals = json::object();
    for (const auto& [name, d] : f.landmark_residuals) residuals[name] = d;
    json timings = {{"read_clean", std::chrono::duration<double>(t_clean - start).count()},
                    {"landmarks", std::chrono::duration<double>(t_landmarks - t_clean).count()}};
    for (const auto& s : f.timings) timings[s.stage] = s.seconds;
    timings["total"] = result.seconds;
    const json report = {
        {"target", job.target},
        {"template", tmpl.dir},
        {"landmarks_source", result.landmarks_source},
        {"landmark_pairs", f.landmark_pairs},
        {"similarity",
         {{"scale", f.similarity.scale},
          {"rotation", {vec(f.similarity.R.row(0).transpose()), vec(f.similarity.R.row(1).transpose()), vec(f.similarity.R.row(2).transpose())}},
          {"translation", vec(f.similarity.t)},
          {"refinement", {{"initial_cost", f.similarity_fit.initial_cost}, {"final_cost", f.similarity_fit.final_cost},
                          {"iterations", f.similarity_fit.iterations}, {"converged", f.similarity_fit.converged}}}}},
        {"landmark_residuals", residuals},
        {"interocular", f.interocular},
        {"surface_distance", {{"mean", f.mean_distance}, {"max", f.max_distance}}},
        {"skin_vertices", {{"snapped", f.snapped}, {"followed_warp", f.unsnapped}}},
        {"folded_triangles", {{"before_relaxation", f.folded_before_relax}, {"after", f.folded_after}}},
        {"cleaning", {{"welded", cleaned.report.welded_vertices}, {"removed_pieces", cleaned.report.removed_piece_count},
                      {"removed_triangles", cleaned.report.removed_piece_triangles + cleaned.report.degenerate.dropped()}}},
        {"seconds", timings}};
    write_file_atomic((std::filesystem::path(job.out_dir) / "report.json").string(), report.dump(1) + "\n");
  }
  return result;
}

}  // namespace fx::pipeline
