#include "pipeline/target.h"

#include "core/errors.h"
#include "core/geometry/median.h"
#include "core/io/landmark_io.h"
#include "core/io/mesh_io.h"
#include "core/io/surface_colour.h"
#include "detect/face_landmarks.h"
#include "detect/surface_look.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <iterator>
#include <limits>
#include <string>
#include <thread>
#include <tuple>

namespace fx::pipeline {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double median_residual_iod(const fit::FitResult& f) {
  std::vector<double> residuals;
  for (const auto& [name, d] : f.landmark_residuals) residuals.push_back(d);
  if (residuals.empty()) return 0;
  return median(std::move(residuals)) / (f.interocular > 0 ? f.interocular : 1);
}

}  // namespace

ReviewFigures review_figures(const FaceTemplate& tmpl, const TargetResult& r, const TargetParams& params,
                             const std::vector<ShapeVisibility>* drawn) {
  ReviewFigures f;
  f.interocular = r.fit.interocular;
  f.landmark_residual_median_iod = r.landmark_residual_median_iod;
  f.folded_triangles = r.fit.folded_after;
  f.inside_out_triangles = r.fit.inside_out;
  std::shared_ptr<const SurfaceIndex> own;
  const SurfaceIndex& target =
      r.surface ? *r.surface : *(own = std::make_shared<SurfaceIndex>(r.cleaned.mesh.V, r.cleaned.mesh.F));
  f.coverage = measure_coverage(tmpl, r.fit.V, target, r.fit.interocular);
  f.stretch = stretch_by_region(tmpl, r.fit.V, r.fit.similarity.scale);
  f.roughness = roughness(tmpl, r.fit.V);
  if (drawn) {
    f.visibility = *drawn;
    return f;
  }
  std::vector<Eigen::MatrixX3d> expressions;
  std::vector<std::string> names;
  const std::vector<std::string>& wanted = params.visibility.expressions;
  const bool all = wanted.size() == 1 && wanted[0] == "*";
  for (std::size_t k = 0; k < tmpl.expressions.size(); ++k)
    if (all || std::find(wanted.begin(), wanted.end(), tmpl.expression_names[k]) != wanted.end()) {
      expressions.push_back(transferred_expression(tmpl, r, k));
      names.push_back(tmpl.expression_names[k]);
    }
  std::vector<std::pair<std::string, const Eigen::MatrixX3d*>> shapes = {{"neutral", &r.fit.V}};
  for (std::size_t k = 0; k < expressions.size(); ++k) shapes.emplace_back(names[k], &expressions[k]);
  const render::FaceView view = face_view(tmpl, r);
  if (view.radius > 0) f.visibility = measure_visibility(tmpl, shapes, view, params.visibility);
  return f;
}

namespace {

// The template's landmarks where the fit put them — only those on the target: a landmark whose
// triangle the warp carried off it (beyond a crop, over a large hole) would be a guess, not a
// point found. Beside an eye or mouth opening the skin follows the warp but stays on the surface.
LandmarkSet landmarks_on_target(const FaceTemplate& tmpl, const fit::FitResult& fit, double gate_iod) {
  const double gate = gate_iod * fit.interocular;
  LandmarkSet out;
  for (Landmark& l : carry_landmarks(tmpl.landmarks, tmpl.neutral.F, fit.V).points) {
    bool on_surface = true;
    for (int k = 0; k < 3; ++k) on_surface = on_surface && fit.distance(tmpl.neutral.F(l.triangle, k)) <= gate;  // NaN fails
    if (on_surface) out.points.push_back(std::move(l));
  }
  return out;
}

LandmarkSet detected_landmarks(const CleanResult& cleaned, const SurfaceIndex& surface, const detect::DlibFaceModel* model,
                               const TargetParams& params, const std::string& what, const render::SurfaceLook* look,
                               std::string& detection_look, std::vector<OutlinePoint>& outline) {
  if (!model && params.backend == detect::LandmarkBackend::Dlib)
    throw InvalidInputError(what + ": no target landmarks given and no detector loaded");
  detect::LandmarkResult lr =
      detect::detect_landmarks_with(params.backend, cleaned.mesh.V, cleaned.mesh.F, model, what, {}, look, &surface.bvh());
  detection_look = detection_look_name(lr, look);
  outline = std::move(lr.outline);
  for (Landmark& l : lr.landmarks.points)  // triangle ids of the file, not of the cleaned surface
    if (l.triangle >= 0) l.triangle = cleaned.triangle_origin[l.triangle];
  return std::move(lr.landmarks);
}

}  // namespace

detect::DecodedLook surface_look_of(const Mesh& mesh, const std::string& path, const CleanResult& cleaned,
                                    std::vector<std::string>& problems) {
  detect::DecodedLook look;
  try {
    const SurfaceColour colour = cleaned_surface_colour(read_surface_colour(mesh, path), mesh, cleaned);
    look = detect::decode_surface_look(colour);
    problems.insert(problems.end(), colour.problems.begin(), colour.problems.end());
  } catch (const IoError& e) {
    problems.push_back(e.what());
  }
  problems.insert(problems.end(), look.problems.begin(), look.problems.end());
  return look;
}

std::string detection_look_name(const detect::LandmarkResult& detection, const render::SurfaceLook* look) {
  if (!detection.painted || !look) return "shaded";
  if (look->textures.empty()) return "vertex colours";
  return detection.texture_v_flipped ? "texture (v turned: the file writes it down the image)" : "texture";
}

fit::FitParams detected_landmark_fit_params(fit::FitParams given) {
  given.landmark_pairs.ignore_jaw_contour = true;
  given.warps.landmark_rbf = false;
  given.warps.landmark_regularization_iod = 0.5;  // if switched back on: guide, do not interpolate
  given.warps.landmark_kernel = RbfKernel::Gaussian;
  given.warps.rbf_levels = {100, 300};
  given.warps.rest_from_landmark_warp = true;
  return given;
}

double TargetResult::total_seconds() const {
  double total = 0;
  for (const auto& [stage, s] : seconds) total += s;
  return total;
}

PreparedTarget prepare_target(const TargetInput& input, const detect::DlibFaceModel* model, const TargetParams& params) {
  PreparedTarget t;
  t.name = input.name;
  t.mesh_path = input.mesh;
  const auto start = Clock::now();
  const Mesh mesh = read_mesh(input.mesh);
  CleanParams cleaning;
  cleaning.orient_params.threads = params.threads;
  t.cleaned = clean_mesh(mesh, cleaning, input.mesh);
  t.surface = std::make_shared<const SurfaceIndex>(t.cleaned.mesh.V, t.cleaned.mesh.F, params.threads);
  t.seconds_read_clean = since(start);
  const auto t_landmarks = Clock::now();
  if (!input.landmarks.empty()) {
    t.landmarks = read_landmarks(input.landmarks, &mesh);
    t.landmark_source = LandmarkSource::File;
    t.landmark_file = input.landmarks;
  } else {
    const detect::DecodedLook look =
        params.paint_detection ? surface_look_of(mesh, input.mesh, t.cleaned, t.colour_problems) : detect::DecodedLook{};
    t.landmarks = detected_landmarks(t.cleaned, *t.surface, model, params, input.mesh,
                                     look.look.empty() ? nullptr : &look.look, t.detection_look, t.outline);
    t.landmark_source = LandmarkSource::Detected;
  }
  t.seconds_landmarks = since(t_landmarks);
  return t;
}

namespace {

// The prepared target's parts, moved into the result, with their stages' seconds.
TargetResult result_of(PreparedTarget& target) {
  TargetResult r;
  r.name = std::move(target.name);
  r.mesh_path = std::move(target.mesh_path);
  r.cleaned = std::move(target.cleaned);
  r.surface = std::move(target.surface);
  r.landmarks = std::move(target.landmarks);
  r.landmark_source = target.landmark_source;
  r.landmark_file = std::move(target.landmark_file);
  r.detection_look = std::move(target.detection_look);
  r.colour_problems = std::move(target.colour_problems);
  r.seconds = {{"read_clean", target.seconds_read_clean}, {"landmarks", target.seconds_landmarks}};
  return r;
}

// What the fit reads: the template's parts and the cleaned target's. `automatic`: detected
// target landmarks, paired like with like with the template's detected ones, so that the
// detector's systematic offsets on untextured renders cancel out, and the detected outline.
fit::FitInput fit_input(const FaceTemplate& tmpl, const TargetResult& r, const std::vector<OutlinePoint>& outline,
                        bool automatic) {
  fit::FitInput in;
  in.template_V = &tmpl.neutral.V;
  in.template_F = &tmpl.neutral.F;
  in.skin = &tmpl.skin;
  in.template_landmarks = automatic ? &tmpl.auto_landmarks : &tmpl.landmarks;
  in.target_V = &r.cleaned.mesh.V;
  in.target_F = &r.cleaned.mesh.F;
  in.target_index = r.surface.get();
  in.target_landmarks = &r.landmarks;
  in.hidden = &tmpl.hidden;
  in.hidden_skin_exposure = &tmpl.hidden_skin_exposure;
  if (!tmpl.hidden_fringe.empty()) in.hidden_fringe = &tmpl.hidden_fringe;
  if (tmpl.inner_lip.size() == 8) in.inner_lip = &tmpl.inner_lip;
  in.lid_margins = &tmpl.lid_margins;
  if (!tmpl.mirror.empty()) in.mirror = &tmpl.mirror;
  if (automatic && !outline.empty()) in.target_outline = &outline;
  return in;
}

// Runs work(k) for every k < count on up to `threads` threads, each once.
void for_each_index(std::size_t count, int threads, const std::function<void(std::size_t)>& work) {
  const std::size_t pool_size = std::min<std::size_t>(std::max(1, threads), count);
  if (pool_size <= 1) {
    for (std::size_t k = 0; k < count; ++k) work(k);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < pool_size; ++t)
    pool.emplace_back([&] {
      for (std::size_t k = next++; k < count; k = next++) work(k);
    });
  for (std::thread& t : pool) t.join();
}

// How the visible repair draws: as the review does (its views and resolution), so that its last
// drawings are the review's visibility figures, over every expression.
struct RepairSetting {
  render::FaceView view;
  VisibleRepairParams params;
  Eigen::MatrixX3d neutral_reference;  //!< the template's neutral placed by the fit's similarity
};

// The fitted neutral's repair: r.fit.V rebuilt where a viewer sees it inside-out (no distance to
// the target there: the preview greys them); returns its drawing, to draw the expressions against.
render::VisibleInsideOut repair_neutral(const FaceTemplate& tmpl, const RepairSetting& setting, TargetResult& r,
                                        std::vector<ShapeVisibility>& drawn) {
  VisibleRepairParams keep = setting.params;
  keep.views.keep_ids = true;  // the expressions are drawn against it
  VisibleRepair neutral =
      repair_visible_inside_out(tmpl, r.fit.V, setting.neutral_reference, setting.view, r.interocular, keep);
  drawn.push_back(shape_visibility("neutral", neutral.seen));
  r.repair.neutral_before = neutral.pixels_before;
  r.repair.neutral_after = neutral.pixels_after;
  r.repair.neutral_vertices = static_cast<int>(neutral.rebuilt.size());
  for (int v : neutral.rebuilt) r.fit.distance[v] = std::numeric_limits<double>::quiet_NaN();
  r.fit.V = std::move(neutral.V);
  return std::move(neutral.seen);
}

// One expression's repair: in its own template shape, then, where that still shows some (ICT's
// mouthClose presses the lips' corners through each other), in the neutral's, which shows none.
// Returns the repair and the rebuilt vertices' offsets from the transferred shape.
std::pair<VisibleRepair, std::vector<std::pair<int, Eigen::Vector3d>>> repair_expression(
    const FaceTemplate& tmpl, const TargetResult& r, std::size_t k, const RepairSetting& setting,
    const VisibleBaseline& against_neutral) {
  const Eigen::MatrixX3d shape = transferred_expression(tmpl, r, k);
  VisibleRepair e = repair_visible_inside_out(tmpl, shape, r.fit.similarity.apply(tmpl.expressions[k].V), setting.view,
                                              r.interocular, setting.params, against_neutral);
  if (e.pixels_after > 0) {
    VisibleRepair again = repair_visible_inside_out(tmpl, e.V, setting.neutral_reference, setting.view, r.interocular,
                                                    setting.params, against_neutral);
    if (again.pixels_after < e.pixels_after) {
      std::vector<int> both;
      std::set_union(e.rebuilt.begin(), e.rebuilt.end(), again.rebuilt.begin(), again.rebuilt.end(),
                     std::back_inserter(both));
      again.rebuilt = std::move(both);
      again.pixels_before = e.pixels_before;
      e = std::move(again);
    }
  }
  std::vector<std::pair<int, Eigen::Vector3d>> offsets;
  for (int v : e.rebuilt) offsets.emplace_back(v, (e.V.row(v) - shape.row(v)).transpose());
  return {std::move(e), std::move(offsets)};
}

// Every expression's repair against the repaired neutral's drawing, independent of each other (each
// reads the fit, none the others): on `threads` threads, merged in order into r.
void repair_expressions(const FaceTemplate& tmpl, const RepairSetting& setting,
                        const render::VisibleInsideOut& neutral_drawing, int threads, TargetResult& r,
                        std::vector<ShapeVisibility>& drawn) {
  const VisibleBaseline against_neutral{&r.fit.V, &neutral_drawing};
  struct Repaired {
    VisibleRepair repair;
    std::vector<std::pair<int, Eigen::Vector3d>> offsets;
    std::exception_ptr error;
  };
  std::vector<Repaired> repaired(tmpl.expressions.size());
  for_each_index(repaired.size(), threads, [&](std::size_t k) {
    try {
      std::tie(repaired[k].repair, repaired[k].offsets) = repair_expression(tmpl, r, k, setting, against_neutral);
    } catch (...) {
      repaired[k].error = std::current_exception();
    }
  });
  r.expression_repairs.assign(tmpl.expressions.size(), {});
  for (std::size_t k = 0; k < repaired.size(); ++k) {
    if (repaired[k].error) std::rethrow_exception(repaired[k].error);
    const VisibleRepair& e = repaired[k].repair;
    drawn.push_back(shape_visibility(tmpl.expression_names[k], e.seen));
    r.repair.expressions_before += e.pixels_before;
    r.repair.expressions_after += e.pixels_after;
    if (!e.rebuilt.empty()) ++r.repair.expressions_repaired;
    r.expression_repairs[k] = std::move(repaired[k].offsets);
  }
}

}  // namespace

TargetResult fit_prepared_target(const FaceTemplate& tmpl, PreparedTarget target, const TargetParams& params) {
  TargetResult r = result_of(target);
  const bool automatic = r.landmark_source == LandmarkSource::Detected && !tmpl.auto_landmarks.points.empty();
  r.fit =
      fit::fit_template(fit_input(tmpl, r, target.outline, automatic), automatic ? params.fit_detected : params.fit_given);
  r.fitted_landmarks = landmarks_on_target(tmpl, r.fit, params.fitted_landmark_gate_iod);
  for (const auto& s : r.fit.timings) r.seconds.emplace_back(s.stage, s.seconds);
  r.interocular = r.fit.interocular;
  const auto skin_count = std::count(tmpl.skin.begin(), tmpl.skin.end(), 1);
  r.snapped_fraction = skin_count > 0 ? static_cast<double>(r.fit.snapped) / static_cast<double>(skin_count) : 0;
  r.landmark_residual_median_iod = median_residual_iod(r.fit);

  RepairSetting setting{face_view(tmpl, r), params.visible_repair, {}};
  const bool repair = params.repair_visible && setting.view.radius > 0 && !tmpl.review.skin.empty();
  setting.params.views = params.visibility.views;
  if (repair) setting.neutral_reference = r.fit.similarity.apply(tmpl.neutral.V);
  std::vector<ShapeVisibility> drawn;
  // The review judges the fit as it lies on the target, before the repair (which would rebuild a
  // torn region in the template's shape and hide the tear from the stretch), and the outputs as a
  // viewer sees them, after it.
  if (params.review && repair) {
    const auto t_review = Clock::now();
    r.review = review_figures(tmpl, r, params, &drawn);
    r.seconds.emplace_back("review", since(t_review));
  }
  render::VisibleInsideOut neutral_drawing;  // the repaired neutral's, to draw the expressions against
  if (repair) {
    const auto t_repair = Clock::now();
    neutral_drawing = repair_neutral(tmpl, setting, r, drawn);
    r.seconds.emplace_back("repair_neutral", since(t_repair));
  }
  const auto t_transfer = Clock::now();
  r.transfer = prepare_expression_transfer(tmpl.neutral.V, tmpl.neutral.F, r.fit.V, r.fit.similarity, params.transfer);
  r.transfer_mode = params.transfer.mode;
  r.keep_contacts = params.keep_contacts;
  r.seconds.emplace_back("transfer", since(t_transfer));
  if (repair) {
    const auto t_repair = Clock::now();
    repair_expressions(tmpl, setting, neutral_drawing, params.threads, r, drawn);
    r.seconds.emplace_back("repair_expressions", since(t_repair));
  }
  if (params.review && repair) {
    r.review.visibility = std::move(drawn);  // the repair's last drawings: every expression
    r.review_flags = review_flags(r.review, params.quality);
  } else if (params.review) {
    const auto t_review = Clock::now();
    r.review = review_figures(tmpl, r, params);
    r.review_flags = review_flags(r.review, params.quality);
    r.seconds.emplace_back("review", since(t_review));
  }
  r.surface.reset();  // the outputs do not need it, and on a dense scan it is large
  return r;
}

TargetResult compute_target(const FaceTemplate& tmpl, const TargetInput& input, const detect::DlibFaceModel* model,
                            const TargetParams& params) {
  return fit_prepared_target(tmpl, prepare_target(input, model, params), params);
}

render::FaceView face_view(const FaceTemplate& tmpl, const TargetResult& r) {
  render::FaceView view;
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

Eigen::MatrixX3d transferred_motion(const FaceTemplate& tmpl, const TargetResult& r, std::size_t k) {
  const Eigen::MatrixX3d& expression = tmpl.expressions.at(k).V;
  const Eigen::MatrixX3d template_motion = expression - tmpl.neutral.V;
  Eigen::MatrixX3d motion = transfer_motion(r.transfer, template_motion);
  const TemplateContacts& c = tmpl.contacts;
  if (r.keep_contacts && c.params.touching > 0)
    motion = keep_contacts(tmpl.neutral.F, r.fit.V, motion, tmpl.neutral.V, template_motion, c.pairs.at(k), r.transfer,
                           c.region, c.anchors, c.params);
  if (k < r.expression_repairs.size())
    for (const auto& [v, offset] : r.expression_repairs[k]) motion.row(v) += offset.transpose();
  return motion;
}

Eigen::MatrixX3d transferred_expression(const FaceTemplate& tmpl, const TargetResult& r, std::size_t k) {
  return r.fit.V + transferred_motion(tmpl, r, k);
}

}  // namespace fx::pipeline
