#include "pipeline/target_outputs.h"

#include "core/errors.h"
#include "core/geometry/vertex_clustering.h"
#include "core/io/file_bytes.h"
#include "core/io/gltf_io.h"
#include "core/io/landmark_io.h"
#include "core/io/mesh_io.h"
#include "core/io/obj_io.h"
#include "core/io/weights_csv.h"
#include "detect/preview_sheet.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <thread>

namespace fx::pipeline {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json similarity_json(const fit::FitResult& f) {
  const Eigen::Matrix3d& R = f.similarity.R;
  return {{"scale", f.similarity.scale},
          {"rotation", {vec(R.row(0).transpose()), vec(R.row(1).transpose()), vec(R.row(2).transpose())}},
          {"translation", vec(f.similarity.t)},
          {"refinement",
           {{"initial_cost", f.similarity_fit.initial_cost},
            {"final_cost", f.similarity_fit.final_cost},
            {"iterations", f.similarity_fit.iterations},
            {"converged", f.similarity_fit.converged}}},
          {"icp_rounds", f.similarity_icp_rounds}};
}

nlohmann::json materials_json(const TemplateMaterials& m) {
  nlohmann::json blended = nlohmann::json::array(), dropped = nlohmann::json::array();
  for (const GlbMaterial& g : m.materials) {
    if (g.drop)
      dropped.push_back(g.name);
    else if (g.opacity < 1)
      blended.push_back(g.name);
  }
  return {{"groups", m.materials.size()}, {"library", m.mtl_path}, {"look", m.look_source}, {"shells", m.shells},
          {"blended", blended},           {"dropped", dropped},    {"warnings", m.warnings}};
}

nlohmann::json by_region(const std::array<double, kFaceRegionCount>& values) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t r = 0; r < values.size(); ++r) out[kFaceRegionNames[r]] = values[r];
  return out;
}

// The review's figures and flags (docs/formats.md#reportjson, "review").
nlohmann::json review_json(const TargetResult& r) {
  using nlohmann::json;
  const ReviewFigures& f = r.review;
  json flags = json::array();
  for (const ReviewFlag& g : r.review_flags)
    flags.push_back({{"figure", g.figure},
                     {"where", g.where},
                     {"value", g.value},
                     {"limit", g.limit},
                     {"severity", g.severity},
                     {"text", g.text}});
  json shapes = json::array();
  for (const ShapeVisibility& s : f.visibility) {
    json regions = json::object();
    for (std::size_t k = 0; k < s.by_region.size(); ++k)
      if (s.by_region[k] > 0) regions[kFaceRegionNames[k]] = s.by_region[k];
    shapes.push_back({{"shape", s.shape},
                      {"per_10k", s.per_10k},
                      {"inside_out_pixels", s.inside_out_pixels},
                      {"skin_pixels", s.skin_pixels},
                      {"inside_out_pixels_by_region", regions}});
  }
  const double iod = f.interocular > 0 ? f.interocular : 1;
  json distance = json::object();
  for (std::size_t k = 0; k < f.coverage.mean_distance_by_region.size(); ++k)
    distance[kFaceRegionNames[k]] = f.coverage.mean_distance_by_region[k] / iod;
  return {{"flags", flags},
          {"severity", severity_of(r.review_flags)},
          {"visible_inside_out", shapes},
          {"coverage", {{"visible_skin", f.coverage.coverage}, {"by_region", by_region(f.coverage.coverage_by_region)}}},
          {"covered_skin",
           {{"mean_distance_iod", f.coverage.mean_distance / iod},
            {"on_surface", f.coverage.on_surface},
            {"mean_distance_iod_by_region", distance}}},
          {"stretch_p90", by_region(f.stretch)},
          {"roughness", f.roughness}};
}

// report.json (docs/formats.md has the schema).
nlohmann::json report_json(const FaceTemplate& tmpl, const TargetResult& r, const StageSeconds& written, int expressions,
                           const render::FaceView& view) {
  using nlohmann::json;
  const fit::FitResult& f = r.fit;
  const CleanReport& cleaning = r.cleaned.report;
  json residuals = json::object();
  for (const auto& [name, d] : f.landmark_residuals) residuals[name] = d;
  json timings = json::object();
  for (const auto& [stage, s] : r.seconds) timings[stage] = s;
  for (const auto& [stage, s] : written) timings[stage] = s;
  json eyes = json::array();
  for (const EyeSeat& e : f.eyes)
    eyes.push_back({{"seated", e.seated},
                    {"eyeball_radius", e.seated ? json(e.radius) : json(nullptr)},
                    {"eyeball_shift", e.eyeball_shift}});
  return {
      {"target", r.mesh_path},
      {"template", tmpl.dir},
      {"status", r.review_flags.empty() ? "done" : "flagged"},
      {"review", review_json(r)},
      {"visible_repair",
       {{"neutral_pixels_before", r.repair.neutral_before},
        {"neutral_pixels_after", r.repair.neutral_after},
        {"neutral_vertices", r.repair.neutral_vertices},
        {"expression_pixels_before", r.repair.expressions_before},
        {"expression_pixels_after", r.repair.expressions_after},
        {"expressions_repaired", r.repair.expressions_repaired}}},
      {"landmarks_source", landmarks_source_text(r.landmark_source, r.landmark_file)},
      {"detection_look", r.detection_look.empty() ? json(nullptr) : json(r.detection_look)},
      {"colour_problems", r.colour_problems},
      {"landmark_pairs", f.landmark_pairs},
      {"outline",
       {{"points", f.outline_points},
        {"on_target", f.outline_usable},
        {"paired", f.outline_pairs},
        {"residual", f.outline_residual}}},
      {"similarity", similarity_json(f)},
      {"landmark_residuals", residuals},
      {"landmark_residual_median_iod", r.landmark_residual_median_iod},
      {"interocular", f.interocular},
      {"surface_distance", {{"mean", f.mean_distance}, {"max", f.max_distance}}},
      {"skin_vertices", {{"snapped", f.snapped}, {"followed_warp", f.unsnapped}}},
      {"slide_energy", {{"before", f.slide_energy_before}, {"after", f.slide_energy_after}}},
      {"slide_rounds", f.slide_rounds},
      {"folded_triangles", {{"before_relaxation", f.folded_before_relax}, {"after", f.folded_after}}},
      {"inside_out_triangles", {{"before_tuck", f.inside_out_before_tuck}, {"after", f.inside_out}}},
      {"absent_parts", {{"parts", f.absent_parts}, {"vertices", f.absent_vertices}}},
      {"untested_parts", {{"parts", f.untested_parts}, {"vertices", f.untested_vertices}}},
      {"lips_closed", f.lips_closed},
      {"lids_seated", f.lids_seated},
      {"eyes", eyes},
      {"cleaning",
       {{"welded", cleaning.welded_vertices},
        {"removed_pieces", cleaning.removed_piece_count},
        {"removed_triangles", cleaning.removed_piece_triangles + cleaning.degenerate.dropped()},
        {"turned_triangles", {{"for_consistency", cleaning.turned_for_consistency}, {"outward", cleaning.turned_outward}}}}},
      {"expressions", expressions},
      {"materials", materials_json(tmpl.materials)},
      {"transfer", r.transfer_mode == TransferMode::Similarity ? "similarity" : "local-frames"},
      {"view",
       {{"direction", vec(view.direction)}, {"up", vec(view.up)}, {"center", vec(view.center)}, {"radius", view.radius}}},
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

void write_preview(const FaceTemplate& tmpl, const TargetResult& r, const std::vector<Eigen::MatrixX3d>& motions,
                   const render::FaceView& view, const std::string& path) {
  detect::PreviewInput in;
  in.distance = r.fit.distance;  // the fit's own skin-to-target distances
  // Skin with no target under it (beyond a mask's border) is not fitted, not far off: grey.
  for (std::size_t v = 0; v < r.review.coverage.uncovered.size(); ++v)
    if (r.review.coverage.uncovered[v] && static_cast<Eigen::Index>(v) < in.distance.size())
      in.distance[static_cast<Eigen::Index>(v)] = std::numeric_limits<double>::quiet_NaN();
  in.distance_scale = 0.02 * r.interocular;  // 2 % of the eye distance: about 2 mm on a person
  const std::string flagged = r.review_flags.empty() ? "" : "FLAGGED: " + r.review_flags.front().figure;
  char title[256];
  std::snprintf(title, sizeof title, "%s   landmarks: %s   covered skin %.0f%%: distance %.3g, %.0f%% on target   %s",
                r.name.c_str(), r.landmark_source == LandmarkSource::Detected ? "automatic" : "given",
                100 * r.review.coverage.coverage, r.review.coverage.mean_distance, 100 * r.review.coverage.on_surface,
                flagged.c_str());
  in.title = title;
  if (!r.review.visibility.empty()) {
    const auto worst =
        std::max_element(r.review.visibility.begin(), r.review.visibility.end(),
                         [](const ShapeVisibility& a, const ShapeVisibility& b) { return a.per_10k < b.per_10k; });
    char note[160];
    std::snprintf(note, sizeof note, "inside-out / 10k px: neutral %.1f, worst %.1f (%s on %s)",
                  r.review.visibility.front().per_10k, worst->per_10k,
                  kFaceRegionNames[static_cast<std::size_t>(worst->worst_region())], worst->shape.c_str());
    in.visible_note = note;
  }
  in.target_V = &r.cleaned.mesh.V;
  in.target_F = &r.cleaned.mesh.F;
  in.target_landmarks = &r.landmarks;
  in.fitted_V = &r.fit.V;
  in.fitted_F = &tmpl.neutral.F;
  in.skin = &tmpl.skin;
  TriangleLooks looks;
  if (!tmpl.materials.materials.empty()) {
    looks = triangle_looks(tmpl.materials, tmpl.neutral.F.rows(), GlbMaterial{}.base_color);
    in.triangle_colour = &looks.colour;
    in.triangle_drawn = &looks.drawn;
  }
  std::vector<Eigen::MatrixX3d> shapes;
  shapes.reserve(motions.size());
  for (const Eigen::MatrixX3d& m : motions) shapes.push_back(r.fit.V + m);
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    in.expression_names.push_back(tmpl.expression_names[k]);
    in.expressions.push_back(&shapes[k]);
  }
  in.view = view;
  detect::write_preview_png(in, path);
}

// The template's .mtl and its maps beside neutral.obj, where its `mtllib` line points.
void ship_material_files(const FaceTemplate& tmpl, const fs::path& dir) {
  for (const TemplateMaterials::ShippedFile& f : tmpl.materials.shipped) {
    const fs::path to = dir / fs::path(f.as).lexically_normal();
    if (!to.lexically_relative(dir).empty() && to.lexically_relative(dir).begin()->string() == "..")
      continue;  // a map outside the template's own tree: the .mtl names it, we do not copy it
    fs::create_directories(to.parent_path());
    std::error_code ec;
    fs::copy_file(f.from, to, fs::copy_options::overwrite_existing, ec);
    if (ec) throw IoError(to.string(), "cannot copy " + f.from + ": " + ec.message());
  }
}

// The mesh as OBJ files one folder down (expressions/, frames/) write it: `mtllib` up one level
// when the material library is shipped beside neutral.obj.
Mesh one_folder_down(const FaceTemplate& tmpl, const Mesh& out) {
  Mesh down = out;
  if (!tmpl.materials.shipped.empty())
    for (std::string& lib : down.material_libraries) lib.insert(0, "../");
  return down;
}

// The expressions' target-frame motions (every output carries them, whatever the formats).
std::vector<Eigen::MatrixX3d> expression_motions(const FaceTemplate& tmpl, const TargetResult& r, const OutputParams& o) {
  std::vector<Eigen::MatrixX3d> motions;
  if (!o.expressions) return motions;
  motions.reserve(tmpl.expressions.size());
  for (std::size_t k = 0; k < tmpl.expressions.size(); ++k) motions.push_back(transferred_motion(tmpl, r, k));
  return motions;
}

// neutral and expressions/<name> as OBJ and PLY, as chosen.
void write_meshes(const FaceTemplate& tmpl, const TargetResult& r, const fs::path& dir, const OutputParams& o,
                  const std::vector<Eigen::MatrixX3d>& motions, Mesh& out) {
  // Faces, UVs and groups formatted once for all the OBJ files.
  std::optional<ObjFormatter> obj, down;
  if (o.obj) {
    obj.emplace(out, WriteParams{.significant_digits = o.significant_digits});
    obj->write(r.fit.V, (dir / "neutral.obj").string());
    ship_material_files(tmpl, dir);
  }
  if (o.ply) write_mesh(out, (dir / "neutral.ply").string());
  if (motions.empty() || (!o.obj && !o.ply)) return;
  fs::create_directory(dir / "expressions");
  if (o.obj) down.emplace(one_folder_down(tmpl, out), WriteParams{.significant_digits = o.significant_digits});
  for (std::size_t k = 0; k < motions.size(); ++k) {
    out.V = r.fit.V + motions[k];
    const fs::path stem = dir / "expressions" / tmpl.expression_names[k];
    if (o.obj) down->write(out.V, stem.string() + ".obj");
    if (o.ply) write_mesh(out, stem.string() + ".ply");
  }
}

MorphAnimation animation_of(const FaceTemplate& tmpl, const OutputParams& o, std::size_t count) {
  if (count > 0 && !o.animation_csv.empty()) return read_weights_csv(o.animation_csv, tmpl.expression_names, o.fps);
  if (count > 0 && o.sweep_frames > 0) return expression_sweep(tmpl.expression_names, o.sweep_frames, o.fps);
  return {};
}

// <name>.glb, and the cleaned target (kOverlayGlb) for the viewer's translucent overlay: a dense scan
// as a clustered stand-in (a browser draws it at once; the overlay is for looking, not measuring).
void write_glbs(const FaceTemplate& tmpl, const TargetResult& r, const fs::path& dir, const OutputParams& o, Mesh& out,
                const std::vector<Eigen::MatrixX3d>& motions, const MorphAnimation& animation) {
  const std::vector<std::string> names(tmpl.expression_names.begin(), tmpl.expression_names.begin() + motions.size());
  out.V = r.fit.V;
  write_glb((dir / (r.name + ".glb")).string(), out, names, motions, animation.times.empty() ? nullptr : &animation,
            tmpl.materials.materials, tmpl.materials.triangle_material);
  const Mesh& target = r.cleaned.mesh;
  const fs::path overlay = dir / kOverlayGlb;
  fs::create_directories(overlay.parent_path());
  if (target.F.rows() > o.overlay_triangles) {
    const ClusteredMesh coarse = cluster_vertices(target.V, target.F, {.target_triangles = o.overlay_triangles});
    write_glb(overlay.string(), make_mesh(coarse.V, coarse.F), {}, {});
  } else {
    write_glb(overlay.string(), make_mesh(target.V, target.F), {}, {});
  }
}

void write_frames(const FaceTemplate& tmpl, const TargetResult& r, const fs::path& dir, const OutputParams& o, Mesh& out,
                  const std::vector<Eigen::MatrixX3d>& motions, const MorphAnimation& animation) {
  const ObjFormatter obj(one_folder_down(tmpl, out), {.significant_digits = o.significant_digits});
  fs::create_directory(dir / "frames");
  for (Eigen::Index f = 0; f < animation.weights.rows(); ++f) {
    const Eigen::RowVectorXd w = animation.weights.row(f);
    char file[32];
    std::snprintf(file, sizeof file, "frame_%05d.obj", static_cast<int>(f));
    obj.write(blend_motions(r.fit.V, motions, std::vector<double>(w.data(), w.data() + w.size())),
              (dir / "frames" / file).string());
  }
}

}  // namespace

bool is_target_output(const std::string& dir) { return fs::is_regular_file(fs::path(dir) / "report.json"); }

bool replaceable_output(const std::string& dir) {
  std::error_code ec;
  return is_target_output(dir) || (fs::is_directory(dir, ec) && fs::is_empty(dir, ec));
}

void check_output_folder(const std::string& out_dir) {
  if (fs::exists(out_dir) && !replaceable_output(out_dir))
    throw IoError(out_dir, "exists and is not an earlier output of this tool; not replacing it");
}

StageSeconds write_target(const FaceTemplate& tmpl, const TargetResult& r, const std::string& out_dir,
                          const OutputParams& o) {
  StageSeconds seconds;
  check_output_folder(out_dir);
  const double compute_seconds = r.total_seconds();
  const auto start = Clock::now();
  const render::FaceView view = face_view(tmpl, r);
  StagedFolder folder(out_dir);
  const fs::path dir = folder.path();
  Mesh out = fitted_mesh(tmpl, r.fit.V);
  const std::vector<Eigen::MatrixX3d> motions = expression_motions(tmpl, r, o);
  // The preview (a render) and the files (formatting, compression) read the same shapes and write
  // apart: with a second thread the preview is drawn while the files are written.
  double preview_seconds = 0;
  std::exception_ptr preview_error;
  auto draw_preview = [&] {
    try {
      const auto t_preview = Clock::now();
      write_preview(tmpl, r, motions, view, (dir / "preview.png").string());
      preview_seconds = since(t_preview);
    } catch (...) {
      preview_error = std::current_exception();
    }
  };
  std::thread preview;
  if (o.preview && o.threads > 1) preview = std::thread(draw_preview);
  struct JoinAtExit {
    std::thread& t;
    ~JoinAtExit() {
      if (t.joinable()) t.join();
    }
  } join_preview{preview};
  write_meshes(tmpl, r, dir, o, motions, out);
  seconds.emplace_back("write_expressions", since(start));

  const auto t_glb = Clock::now();
  const MorphAnimation animation = animation_of(tmpl, o, motions.size());
  if (o.glb) write_glbs(tmpl, r, dir, o, out, motions, animation);
  if (o.frames && !animation.times.empty()) write_frames(tmpl, r, dir, o, out, motions, animation);
  write_landmarks_json(r.fitted_landmarks, (dir / "landmarks.json").string());
  write_landmarks_json(r.landmarks, (dir / "target_landmarks.json").string());
  seconds.emplace_back("write_glb_landmarks", since(t_glb));
  if (o.preview) {
    if (preview.joinable())
      preview.join();
    else
      draw_preview();
    if (preview_error) std::rethrow_exception(preview_error);
    seconds.emplace_back("preview", preview_seconds);  // on its own thread: overlapping the stages above
  }
  seconds.emplace_back("total", compute_seconds + since(start));  // all but the report itself
  // report.json last: its presence marks a complete folder (see is_target_output).
  write_file_atomic((dir / "report.json").string(),
                    report_json(tmpl, r, seconds, static_cast<int>(motions.size()), view).dump(1) + "\n");
  folder.publish(&replaceable_output);
  return seconds;
}

}  // namespace fx::pipeline
