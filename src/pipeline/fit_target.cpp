#include "pipeline/fit_target.h"

#include "core/clean/clean_mesh.h"
#include "core/errors.h"
#include "core/geometry/vertex_clustering.h"
#include "core/io/file_bytes.h"
#include "core/io/gltf_io.h"
#include "core/io/landmark_io.h"
#include "core/io/mesh_io.h"
#include "core/io/obj_io.h"
#include "core/io/weights_csv.h"
#include "detect/face_landmarks.h"
#include "detect/preview_sheet.h"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <tuple>

namespace fx::pipeline {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

double median_residual_iod(const fit::FitResult& f) {
  std::vector<double> residuals;
  for (const auto& [name, d] : f.landmark_residuals) residuals.push_back(d);
  if (residuals.empty()) return 0;
  std::nth_element(residuals.begin(), residuals.begin() + residuals.size() / 2, residuals.end());
  return residuals[residuals.size() / 2] / (f.interocular > 0 ? f.interocular : 1);
}

std::vector<std::string> quality_flags(const FitTargetResult& r, int skin_count, const QualityGate& q) {
  const fit::FitResult& f = r.fit;
  std::vector<std::string> flags;
  const double iod = f.interocular > 0 ? f.interocular : 1;
  if (r.landmark_residual_median_iod > q.max_landmark_median_residual_iod)
    flags.push_back("landmark residual median " + std::to_string(r.landmark_residual_median_iod) + " IOD > " +
                    std::to_string(q.max_landmark_median_residual_iod));
  if (f.mean_distance / iod > q.max_mean_surface_distance_iod)
    flags.push_back("mean surface distance " + std::to_string(f.mean_distance / iod) + " IOD > " +
                    std::to_string(q.max_mean_surface_distance_iod));
  const double snapped = skin_count > 0 ? static_cast<double>(f.snapped) / skin_count : 0;
  if (snapped < q.min_snapped_fraction)
    flags.push_back("only " + std::to_string(snapped) + " of the skin on the target < " + std::to_string(q.min_snapped_fraction));
  if (f.folded_after > q.max_folded_triangles)
    flags.push_back(std::to_string(f.folded_after) + " folded triangles left");
  return flags;
}


nlohmann::json report_json(const FaceTemplate& tmpl, const TargetJob& job, const FitTargetResult& r,
                           const CleanReport& cleaning, const FitTargetParams& params, int expressions,
                           const FaceView& view) {
  using nlohmann::json;
  const fit::FitResult& f = r.fit;
  json residuals = json::object();
  for (const auto& [name, d] : f.landmark_residuals) residuals[name] = d;
  json timings = json::object();
  for (const auto& [stage, s] : r.seconds) timings[stage] = s;
  return {
      {"target", job.target},
      {"template", tmpl.dir},
      {"status", r.review_flags.empty() ? "done" : "flagged"},
      {"review", r.review_flags},
      {"landmarks_source", r.landmarks_source},
      {"landmark_pairs", f.landmark_pairs},
      {"similarity",
       {{"scale", f.similarity.scale},
        {"rotation", {vec(f.similarity.R.row(0).transpose()), vec(f.similarity.R.row(1).transpose()), vec(f.similarity.R.row(2).transpose())}},
        {"translation", vec(f.similarity.t)},
        {"refinement", {{"initial_cost", f.similarity_fit.initial_cost}, {"final_cost", f.similarity_fit.final_cost},
                        {"iterations", f.similarity_fit.iterations}, {"converged", f.similarity_fit.converged}}},
        {"icp_rounds", f.similarity_icp_rounds}}},
      {"landmark_residuals", residuals},
      {"landmark_residual_median_iod", r.landmark_residual_median_iod},
      {"interocular", f.interocular},
      {"surface_distance", {{"mean", f.mean_distance}, {"max", f.max_distance}}},
      {"skin_vertices", {{"snapped", f.snapped}, {"followed_warp", f.unsnapped}}},
      {"slide_energy", {{"before", f.slide_energy_before}, {"after", f.slide_energy_after}}},
      {"slide_rounds", f.slide_rounds},
      {"folded_triangles", {{"before_relaxation", f.folded_before_relax}, {"after", f.folded_after}}},
      {"cleaning", {{"welded", cleaning.welded_vertices}, {"removed_pieces", cleaning.removed_piece_count},
                    {"removed_triangles", cleaning.removed_piece_triangles + cleaning.degenerate.dropped()}}},
      {"expressions", expressions},
      {"transfer", params.transfer.mode == TransferMode::Similarity ? "similarity" : "local-frames"},
      {"view", {{"direction", vec(view.direction)}, {"up", vec(view.up)}, {"center", vec(view.center)}, {"radius", view.radius}}},
      {"seconds", timings}};
}

// The fitted template as a mesh: template faces, UVs and groups; its normals no longer apply.
Mesh fitted_mesh(const FaceTemplate& tmpl, const Eigen::MatrixX3d& V) {
  Mesh out = tmpl.neutral;
  out.V = V;
  out.N.resize(0, 3);
  out.polygons.normals.clear();
  return out;
}

void write_preview(const FaceTemplate& tmpl, const TargetJob& job, const FitTargetResult& r, const Mesh& target,
                   const std::vector<Eigen::MatrixX3d>& motions, const FaceView& view, const std::string& path) {
  detect::PreviewInput in;
  in.distance = r.fit.distance;  // the fit's own skin-to-target distances
  in.distance_scale = 0.02 * r.interocular;  // 2 % of the eye distance: about 2 mm on a person
  char title[256];
  std::snprintf(title, sizeof title, "%s   landmarks: %s   surface distance mean %.3g max %.3g   folds %d   %s",
                job.name.c_str(), r.landmarks_source == "auto" ? "automatic" : "given", r.fit.mean_distance,
                r.fit.max_distance, r.fit.folded_after, r.review_flags.empty() ? "" : "FLAGGED FOR REVIEW");
  in.title = title;
  in.target_V = &target.V;
  in.target_F = &target.F;
  in.target_landmarks = &r.landmarks;
  in.fitted_V = &r.fit.V;
  in.fitted_F = &tmpl.neutral.F;
  in.skin = &tmpl.skin;
  std::vector<Eigen::MatrixX3d> shapes;
  shapes.reserve(motions.size());
  for (const Eigen::MatrixX3d& m : motions) shapes.push_back(r.fit.V + m);
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    in.expression_names.push_back(tmpl.expression_names[k]);
    in.expressions.push_back(&shapes[k]);
  }
  in.view_direction = view.direction;
  in.up = view.up;
  in.face_center = view.center;
  in.face_radius = view.radius;
  detect::write_preview_png(in, path);
}

void write_outputs(const FaceTemplate& tmpl, const TargetJob& job, FitTargetResult& r, const CleanResult& cleaned,
                   const FitTargetParams& params, Clock::time_point job_start) {
  const CleanReport& cleaning = cleaned.report;
  const FaceView view = face_view(tmpl, r);
  const OutputParams& o = params.output;
  const auto start = Clock::now();
  StagedFolder folder(job.out_dir);
  const fs::path dir = folder.path();
  // Nine significant digits: 1e-9 of each coordinate, finer than any scan, half the bytes.
  const WriteParams obj_params{.significant_digits = 9};
  Mesh out = fitted_mesh(tmpl, r.fit.V);
  const ObjFormatter obj(out, obj_params);  // faces, UVs and groups formatted once for every shape
  obj.write(r.fit.V, (dir / "neutral.obj").string());
  if (o.ply) write_mesh(out, (dir / "neutral.ply").string());

  const std::size_t count = o.expressions ? tmpl.expressions.size() : 0;
  std::vector<Eigen::MatrixX3d> motions;
  if (count > 0) fs::create_directory(dir / "expressions");
  for (std::size_t k = 0; k < count; ++k) {
    motions.push_back(transfer_motion(r.transfer, tmpl.expressions[k].V - tmpl.neutral.V));
    out.V = r.fit.V + motions.back();
    const fs::path stem = dir / "expressions" / tmpl.expression_names[k];
    obj.write(out.V, stem.string() + ".obj");
    if (o.ply) write_mesh(out, stem.string() + ".ply");
  }
  r.seconds.emplace_back("write_expressions", since(start));

  const auto t_glb = Clock::now();
  MorphAnimation animation;
  if (count > 0 && !o.animation_csv.empty()) animation = read_weights_csv(o.animation_csv, tmpl.expression_names, o.fps);
  else if (count > 0 && o.sweep_frames > 0) animation = expression_sweep(tmpl.expression_names, o.sweep_frames, o.fps);
  const std::vector<std::string> names(tmpl.expression_names.begin(), tmpl.expression_names.begin() + count);
  if (o.glb) {
    out.V = r.fit.V;
    write_glb((dir / (job.name + ".glb")).string(), out, names, motions, animation.times.empty() ? nullptr : &animation);
    // The cleaned target beside it, for the viewer's translucent overlay: a dense scan as a
    // clustered stand-in (a browser draws it at once; the overlay is for looking, not measuring).
    if (cleaned.mesh.F.rows() > o.overlay_triangles) {
      const ClusteredMesh coarse = cluster_vertices(cleaned.mesh.V, cleaned.mesh.F, {.target_triangles = o.overlay_triangles});
      write_glb((dir / "target.glb").string(), make_mesh(coarse.V, coarse.F), {}, {});
    } else {
      write_glb((dir / "target.glb").string(), make_mesh(cleaned.mesh.V, cleaned.mesh.F), {}, {});
    }
  }
  if (o.frames && !animation.times.empty()) {
    fs::create_directory(dir / "frames");
    for (Eigen::Index f = 0; f < animation.weights.rows(); ++f) {
      const Eigen::RowVectorXd w = animation.weights.row(f);
      out.V = blend_motions(r.fit.V, motions, std::vector<double>(w.data(), w.data() + w.size()));
      char file[32];
      std::snprintf(file, sizeof file, "frame_%05d.obj", static_cast<int>(f));
      obj.write(out.V, (dir / "frames" / file).string());
    }
  }
  write_landmarks_json(r.fitted_landmarks, (dir / "landmarks.json").string());
  write_landmarks_json(r.landmarks, (dir / "target_landmarks.json").string());
  r.seconds.emplace_back("write_glb_landmarks", since(t_glb));
  if (o.preview) {
    const auto t_preview = Clock::now();
    write_preview(tmpl, job, r, cleaned.mesh, motions, view, (dir / "preview.png").string());
    r.seconds.emplace_back("preview", since(t_preview));
  }
  r.seconds.emplace_back("total", since(job_start));  // all but the report itself
  // report.json last: its presence marks a complete folder (see is_target_output).
  write_file_atomic((dir / "report.json").string(),
                    report_json(tmpl, job, r, cleaning, params, static_cast<int>(count), view).dump(1) + "\n");
  folder.publish(&replaceable_output);
}

}  // namespace

FaceView face_view(const FaceTemplate& tmpl, const FitTargetResult& r) {
  FaceView view;
  const Landmark* ro = tmpl.landmarks.find("right_eye_outer");
  const Landmark* lo = tmpl.landmarks.find("left_eye_outer");
  const Landmark* rm = tmpl.landmarks.find("right_mouth_corner");
  const Landmark* lm = tmpl.landmarks.find("left_mouth_corner");
  Eigen::Vector3d up = Eigen::Vector3d::UnitY(), out = Eigen::Vector3d::UnitZ();
  if (ro && lo && rm && lm) {
    const Eigen::Vector3d left = (lo->xyz - ro->xyz).normalized();
    up = (0.5 * (ro->xyz + lo->xyz) - 0.5 * (rm->xyz + lm->xyz));
    up = (up - left * left.dot(up)).normalized();
    out = left.cross(up);
  }
  view.direction = -(r.fit.similarity.R * out);
  view.up = r.fit.similarity.R * up;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  const LandmarkSet carried = carry_landmarks(tmpl.landmarks, tmpl.neutral.F, r.fit.V);
  for (const Landmark& l : carried.points) centre += l.xyz;
  const auto count = static_cast<double>(carried.points.size());
  if (count > 0 && r.interocular > 0) view.center = centre / count, view.radius = 1.05 * r.interocular;
  return view;
}

bool is_target_output(const std::string& dir) { return fs::is_regular_file(fs::path(dir) / "report.json"); }

bool replaceable_output(const std::string& dir) {
  std::error_code ec;
  return is_target_output(dir) || (fs::is_directory(dir, ec) && fs::is_empty(dir, ec));
}

FitTargetResult fit_target(const FaceTemplate& tmpl, const TargetJob& job, const detect::DlibFaceModel* model,
                           const FitTargetParams& params) {
  const auto start = Clock::now();
  FitTargetResult result;
  // Refuse a foreign output folder before the work, not after it.
  if (!job.out_dir.empty() && fs::exists(job.out_dir) && !replaceable_output(job.out_dir))
    throw IoError(job.out_dir, "exists and is not an earlier output of this tool; not replacing it");
  const Mesh target = read_mesh(job.target);
  const CleanResult cleaned = clean_mesh(target, {}, job.target);
  result.seconds.emplace_back("read_clean", since(start));

  const auto t_landmarks = Clock::now();
  if (!job.landmarks.empty()) {
    result.landmarks = read_landmarks(job.landmarks, &target);
    result.landmarks_source = job.landmarks;
  } else if (job.detected) {
    result.landmarks = *job.detected;
    result.landmarks_source = "auto";
  } else {
    if (!model && params.backend == detect::LandmarkBackend::Dlib)
      throw InvalidInputError(job.target + ": no target landmarks given and no detector loaded");
    detect::LandmarkResult lr = detect::detect_landmarks_with(params.backend, cleaned.mesh.V, cleaned.mesh.F, model, job.target);
    for (Landmark& l : lr.landmarks.points)
      if (l.triangle >= 0) l.triangle = cleaned.triangle_origin[l.triangle];
    result.landmarks = std::move(lr.landmarks);
    result.landmarks_source = "auto";
  }
  result.seconds.emplace_back("landmarks", since(t_landmarks));

  fit::FitInput in;
  in.template_V = &tmpl.neutral.V;
  in.template_F = &tmpl.neutral.F;
  in.skin = &tmpl.skin;
  // Pair like with like: detected target landmarks with the template's detected ones.
  const bool automatic = result.landmarks_source == "auto" && !tmpl.auto_landmarks.points.empty();
  in.template_landmarks = automatic ? &tmpl.auto_landmarks : &tmpl.landmarks;
  in.target_V = &cleaned.mesh.V;
  in.target_F = &cleaned.mesh.F;
  in.target_landmarks = &result.landmarks;
  fit::FitParams fp = params.fit;
  if (automatic) {
    fp.ignore_jaw_contour = true;
    fp.landmark_regularization_iod = params.auto_landmark_regularization_iod;
    fp.landmark_kernel = params.auto_landmark_kernel;
    fp.landmark_rbf = params.auto_landmark_rbf;
    fp.ignore_brows = params.auto_ignore_brows;
    fp.rbf_levels = params.auto_rbf_levels;
    fp.rest_before_dense_warp = params.auto_rest_before_dense_warp;
  }
  result.fit = fit::fit_template(in, fp);
  // The template's landmarks where the fit put them — only those on the target: a landmark whose
  // triangle the warp carried off it (beyond a crop, over a large hole) would be a guess, not a
  // point found. Beside an eye or mouth opening the skin follows the warp but stays on the surface.
  const double landmark_gate = params.fitted_landmark_gate_iod * result.fit.interocular;
  for (Landmark& l : carry_landmarks(tmpl.landmarks, tmpl.neutral.F, result.fit.V).points) {
    bool on_surface = true;
    for (int k = 0; k < 3; ++k) {
      const double d = result.fit.distance(tmpl.neutral.F(l.triangle, k));
      on_surface = on_surface && d <= landmark_gate;  // NaN (not skin) fails
    }
    if (on_surface) result.fitted_landmarks.points.push_back(std::move(l));
  }
  for (const auto& s : result.fit.timings) result.seconds.emplace_back(s.stage, s.seconds);

  const auto t_transfer = Clock::now();
  result.transfer =
      prepare_expression_transfer(tmpl.neutral.V, tmpl.neutral.F, result.fit.V, result.fit.similarity, params.transfer);
  result.seconds.emplace_back("transfer", since(t_transfer));
  result.interocular = result.fit.interocular;
  const int skin_count = static_cast<int>(std::count(tmpl.skin.begin(), tmpl.skin.end(), 1));
  result.landmark_residual_median_iod = median_residual_iod(result.fit);
  result.review_flags = quality_flags(result, skin_count, params.quality);

  if (!job.out_dir.empty()) write_outputs(tmpl, job, result, cleaned, params, start);
  else result.seconds.emplace_back("total", since(start));
  return result;
}

Eigen::MatrixX3d transferred_expression(const FaceTemplate& tmpl, const FitTargetResult& r, std::size_t k) {
  return r.fit.V + transfer_motion(r.transfer, tmpl.expressions.at(k).V - tmpl.neutral.V);
}

}  // namespace fx::pipeline
