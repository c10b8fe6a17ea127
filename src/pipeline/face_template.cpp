#include "pipeline/face_template.h"

#include "core/clean/clean_mesh.h"
#include "core/clean/connected_components.h"
#include "core/clean/inner_pieces.h"
#include "core/errors.h"
#include "core/geometry/exposure.h"
#include "core/geometry/mirror_symmetry.h"
#include "core/geometry/point_triangle.h"
#include "core/io/landmark_io.h"
#include "core/io/mesh_io.h"
#include "detect/face_landmarks.h"

#include "core/hash.h"
#include "core/io/file_bytes.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>

namespace fx::pipeline {

namespace fs = std::filesystem;

namespace {
std::string find_mesh(const fs::path& dir, const std::string& stem) {
  for (const char* ext : {".obj", ".ply", ".OBJ", ".PLY"})
    if (fs::exists(dir / (stem + ext))) return (dir / (stem + ext)).string();
  return {};
}
}  // namespace

namespace {

// The triangles that stop a camera's rays: the skin and the template's solid inner pieces
// (eyeballs, gums and tongue: those cleaning calls "inside"), so that no camera sees the eye
// sockets behind the eyeballs; not the thin pieces ("small": eye shells, lashes, teeth), which
// are see-through render helpers or too small to hide skin.
Eigen::MatrixX3i occluders(const Mesh& m) {
  const Components comps = connected_components(m.F, m.vertex_count(), Connectivity::ManifoldEdge);
  const PieceResult pieces = classify_pieces(m.V, m.F, comps);
  std::vector<char> solid(comps.count, 0);
  for (const Piece& p : pieces.pieces) solid[p.component] = p.fate != PieceFate::Small;
  std::vector<int> rows;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    if (solid[comps.face_component[f]]) rows.push_back(static_cast<int>(f));
  Eigen::MatrixX3i out(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = m.F.row(rows[i]);
  return out;
}

// The skin no camera sees (FaceTemplate::hidden, by ray-cast exposure), its fringe
// (FaceTemplate::hidden_fringe) and how exposed the hidden skin is on the skin alone
// (FaceTemplate::hidden_skin_exposure).
void hidden_parts(FaceTemplate& t, const CleanResult& skin, const TemplateParams& params) {
  const double decided_at = std::max(params.hidden_below_exposure, params.fringe_below_exposure);
  const std::vector<double> exposure =
      vertex_exposure(t.neutral.V, occluders(t.neutral), t.skin, {.decided_at = decided_at});
  t.hidden.assign(t.neutral.vertex_count(), 0);
  t.hidden_fringe.assign(t.neutral.vertex_count(), 0);
  for (std::size_t v = 0; v < exposure.size(); ++v) {
    t.hidden[v] = t.skin[v] && exposure[v] >= 0 && exposure[v] < params.hidden_below_exposure;
    t.hidden_fringe[v] = t.skin[v] && !t.hidden[v] && exposure[v] >= 0 && exposure[v] < params.fringe_below_exposure;
  }
  // ... and how exposed those are on the skin alone, as a target from which cleaning took the
  // eyes and teeth: what a target that has the part shows there.
  std::vector<char> hidden_skin(skin.vertex_origin.size(), 0);
  for (std::size_t i = 0; i < hidden_skin.size(); ++i) hidden_skin[i] = t.hidden[skin.vertex_origin[i]];
  const std::vector<double> on_skin = vertex_exposure(skin.mesh.V, skin.mesh.F, hidden_skin);
  t.hidden_skin_exposure.assign(t.neutral.vertex_count(), -1.0);
  for (std::size_t i = 0; i < on_skin.size(); ++i)
    if (hidden_skin[i]) t.hidden_skin_exposure[skin.vertex_origin[i]] = on_skin[i];
}

// Bump when the exposure or the hidden-part rule changes, so cached ones are recomputed.
constexpr const char* kTemplateExposureVersion = "facexfer-template-exposure-2";  // 2: the fringe

// A hash of what the hidden parts depend on: the geometry to the bit, the faces, the thresholds.
std::string exposure_key(const FaceTemplate& t, const TemplateParams& params) {
  const std::uint64_t h = Fnv1a()
                              .add(kTemplateExposureVersion)
                              .add(t.neutral.V.data(), sizeof(double) * t.neutral.V.size())
                              .add(t.neutral.F.data(), sizeof(int) * t.neutral.F.size())
                              .add(&params.hidden_below_exposure, sizeof params.hidden_below_exposure)
                              .add(&params.fringe_below_exposure, sizeof params.fringe_below_exposure)
                              .value();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

// {"version", "vertices", "hidden": [[vertex, skin-only exposure], ...], "fringe": [vertex, ...]};
// false when absent, unreadable or of another version or size (then computed again).
bool read_cached_exposure(const fs::path& file, FaceTemplate& t) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(read_file_bytes(file.string()));
    const int n = t.neutral.vertex_count();
    if (j.at("version").get<std::string>() != kTemplateExposureVersion || j.at("vertices").get<int>() != n) return false;
    std::vector<char> hidden(n, 0);
    std::vector<double> exposure(n, -1.0);
    for (const auto& e : j.at("hidden")) {
      const int v = e.at(0).get<int>();
      if (v < 0 || v >= n || !t.skin[v]) return false;
      hidden[v] = 1;
      exposure[v] = e.at(1).get<double>();
    }
    std::vector<char> fringe(n, 0);
    for (const auto& e : j.at("fringe")) {
      const int v = e.get<int>();
      if (v < 0 || v >= n || !t.skin[v] || hidden[v]) return false;
      fringe[v] = 1;
    }
    t.hidden = std::move(hidden);
    t.hidden_fringe = std::move(fringe);
    t.hidden_skin_exposure = std::move(exposure);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

void write_cached_exposure(const fs::path& file, const FaceTemplate& t) {
  nlohmann::json hidden = nlohmann::json::array();
  for (std::size_t v = 0; v < t.hidden.size(); ++v)
    if (t.hidden[v]) hidden.push_back({v, t.hidden_skin_exposure[v]});
  nlohmann::json fringe = nlohmann::json::array();
  for (std::size_t v = 0; v < t.hidden_fringe.size(); ++v)
    if (t.hidden_fringe[v]) fringe.push_back(v);
  try {
    fs::create_directories(file.parent_path());
    write_file_atomic(file.string(), nlohmann::json{{"version", kTemplateExposureVersion},
                                                    {"vertices", t.neutral.vertex_count()},
                                                    {"hidden", hidden},
                                                    {"fringe", fringe}}
                                             .dump() +
                                         "\n");
  } catch (const std::exception&) {
    // A read-only or full cache only costs the exposure next time.
  }
}

// The vertices of the given landmarks iBUG first … last (each landmark's nearest triangle
// corner), in order; empty when one of them is missing or has no triangle.
std::vector<int> landmark_vertices(const FaceTemplate& t, int first, int last) {
  std::vector<int> out;
  for (int k = first; k <= last; ++k) {
    const Landmark* l = t.landmarks.find(ibug_name(k));
    if (!l || l->triangle < 0) return {};
    out.push_back(nearest_corner(t.neutral.F, l->triangle, l->barycentric));
  }
  return out;
}

}  // namespace

FaceTemplate load_template(const std::string& dir, const TemplateParams& params) {
  FaceTemplate t;
  t.dir = dir;
  if (!fs::is_directory(dir)) throw IoError(dir, "template folder not found");
  const std::string neutral = find_mesh(dir, "neutral");
  if (neutral.empty()) throw InvalidInputError(dir + ": template folder has no neutral.obj or neutral.ply");
  t.neutral = read_mesh(neutral);

  // Skin: the template as cleaning sees it, without welding (vertex order must stay).
  const CleanResult skin = clean_mesh(t.neutral, {.weld = false}, neutral);
  t.skin.assign(t.neutral.vertex_count(), 0);
  for (int v : skin.vertex_origin) t.skin[v] = 1;
  const fs::path cached = params.cache_dir.empty()
                              ? fs::path()
                              : fs::path(params.cache_dir) / ("template-exposure-" + exposure_key(t, params) + ".json");
  if (cached.empty() || !read_cached_exposure(cached, t)) {
    hidden_parts(t, skin, params);
    if (!cached.empty()) write_cached_exposure(cached, t);
  }

  if (params.load_expressions && fs::is_directory(fs::path(dir) / "expressions")) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(fs::path(dir) / "expressions"))
      if (e.is_regular_file() && is_mesh_path(e.path().string())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      Mesh m = read_mesh(f.string());
      if (m.vertex_count() != t.neutral.vertex_count())
        throw InvalidInputError(f.string() + ": " + std::to_string(m.vertex_count()) + " vertices, the neutral has " +
                                std::to_string(t.neutral.vertex_count()) + " (an expression must share its topology)");
      if (m.F != t.neutral.F)
        throw InvalidInputError(f.string() + ": faces differ from the neutral's (an expression must share its topology)");
      t.expression_names.push_back(f.stem().string());
      t.expressions.push_back(std::move(m));
    }
  }

  std::string lm = params.landmarks_file;
  if (lm.empty()) {
    for (const fs::path& c : {fs::path(dir) / "landmarks.json", fs::path(dir) / ".." / "FaceXModel" / "vertex_indices.json"})
      if (fs::exists(c)) {
        lm = c.string();
        break;
      }
  }
  if (lm.empty())
    throw InvalidInputError(dir +
                            ": no template landmarks (give --template-landmarks, or put landmarks.json in the folder)");
  t.landmarks = read_landmarks(lm, &t.neutral);
  t.landmarks_source = lm;
  t.materials = load_template_materials(t.neutral, dir, params.materials);
  t.inner_lip = landmark_vertices(t, 60, 67);
  for (const int first : {36, 42})
    if (const std::vector<int> eye = landmark_vertices(t, first, first + 5); eye.size() == 6)
      t.lid_margins.push_back({eye[0], eye[1], eye[2], eye[3], eye[4], eye[5]});
  t.contacts = find_template_contacts(t, params.contacts);
  t.mirror = template_mirror(t);
  t.review = template_review(t);
  return t;
}

std::vector<int> template_mirror(const FaceTemplate& tmpl) {
  Eigen::Vector3d across = Eigen::Vector3d::Zero(), centre = Eigen::Vector3d::Zero();
  int pairs = 0;
  for (const char* side : {"_eye_outer", "_eye_inner", "_mouth_corner"}) {
    const Landmark* right = tmpl.landmarks.find(std::string("right") + side);
    const Landmark* left = tmpl.landmarks.find(std::string("left") + side);
    if (!right || !left) continue;
    across += left->xyz - right->xyz, centre += 0.5 * (left->xyz + right->xyz), ++pairs;
  }
  const Landmark* right_eye = tmpl.landmarks.find("right_eye_outer");
  const Landmark* left_eye = tmpl.landmarks.find("left_eye_outer");
  if (pairs < 2 || !right_eye || !left_eye || across.norm() <= 0) return {};
  const double iod = (left_eye->xyz - right_eye->xyz).norm();
  return mirror_map(tmpl.neutral.V, tmpl.neutral.F, centre / pairs, across.normalized(), iod);
}

TemplateContacts find_template_contacts(const FaceTemplate& tmpl, const TemplateContactParams& options) {
  TemplateContacts c;
  const Eigen::Index n = tmpl.neutral.V.rows();
  c.region.assign(n, 0);
  c.anchors.assign(n, -1);
  const Landmark* right = tmpl.landmarks.find("right_eye_outer");
  const Landmark* left = tmpl.landmarks.find("left_eye_outer");
  if (!right || !left || tmpl.expressions.empty()) return c;
  const double iod = (right->xyz - left->xyz).norm();
  for (const int first : {36, 42}) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    int found = 0;
    for (int k = first; k < first + 6; ++k)
      if (const Landmark* l = tmpl.landmarks.find(ibug_name(k))) centre += l->xyz, ++found;
    if (found < 6) continue;
    centre /= found;
    for (Eigen::Index v = 0; v < n; ++v)
      if (tmpl.skin[v] && (tmpl.neutral.V.row(v).transpose() - centre).norm() < options.eye_radius_iod * iod)
        c.region[v] = 1;
  }
  if (std::find(c.region.begin(), c.region.end(), 1) == c.region.end() || iod <= 0) return c;
  c.params = {.touching = options.touching_iod * iod, .apart = options.apart_iod * iod, .still = options.still_iod * iod};
  c.anchors = riding_anchors(tmpl.neutral.F, tmpl.neutral.V, c.region, tmpl.skin, options.riding_reach_iod * iod);
  for (const Mesh& e : tmpl.expressions) c.pairs.push_back(expression_contacts(tmpl.neutral.V, e.V, c.region, c.params));
  return c;
}

namespace {

// A hash of the template's geometry (positions to the bit, faces) and skin mask.
std::string template_key(const FaceTemplate& tmpl, detect::LandmarkBackend backend) {
  const std::uint64_t h = Fnv1a()
                              .add(kTemplateLandmarksVersion)
                              .add(detect::to_string(backend))
                              .add(tmpl.neutral.V.data(), sizeof(double) * tmpl.neutral.V.size())
                              .add(tmpl.neutral.F.data(), sizeof(int) * tmpl.neutral.F.size())
                              .add(tmpl.skin.data(), tmpl.skin.size())
                              .value();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

std::optional<LandmarkSet> read_cached(const fs::path& file, int triangle_count) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(read_file_bytes(file.string()));
    if (j.at("version").get<std::string>() != kTemplateLandmarksVersion) return std::nullopt;
    LandmarkSet set;
    for (const auto& p : j.at("points")) {
      Landmark l;
      l.name = p.at("name").get<std::string>();
      for (int k = 0; k < 3; ++k)
        l.xyz(k) = p.at("xyz")[k].get<double>(), l.barycentric(k) = p.at("barycentric")[k].get<double>();
      l.triangle = p.at("triangle").get<int>();
      l.confidence = p.at("confidence").get<double>();
      if (l.triangle >= triangle_count) return std::nullopt;
      set.points.push_back(std::move(l));
    }
    return set;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable or from another version: detect again
  }
}

void write_cached(const fs::path& file, const LandmarkSet& set) {
  nlohmann::json points = nlohmann::json::array();
  for (const Landmark& l : set.points)
    points.push_back({{"name", l.name},
                      {"xyz", {l.xyz.x(), l.xyz.y(), l.xyz.z()}},
                      {"triangle", l.triangle},
                      {"barycentric", {l.barycentric.x(), l.barycentric.y(), l.barycentric.z()}},
                      {"confidence", l.confidence}});
  try {
    fs::create_directories(file.parent_path());
    write_file_atomic(file.string(),
                      nlohmann::json{{"version", kTemplateLandmarksVersion}, {"points", points}}.dump() + "\n");
  } catch (const std::exception&) {
    // A read-only or full cache only costs the detection next time.
  }
}

}  // namespace

bool detect_template_landmarks(FaceTemplate& tmpl, detect::LandmarkBackend backend, const detect::DlibFaceModel* model,
                               const std::string& cache_dir) {
  const fs::path file =
      cache_dir.empty() ? fs::path() : fs::path(cache_dir) / ("template-" + template_key(tmpl, backend) + ".json");
  if (!file.empty())
    if (auto cached = read_cached(file, tmpl.neutral.triangle_count())) {
      tmpl.auto_landmarks = std::move(*cached);
      return true;
    }
  const CleanResult skin = clean_mesh(tmpl.neutral, {.weld = false}, tmpl.dir);
  detect::LandmarkResult r = detect::detect_landmarks_with(backend, skin.mesh.V, skin.mesh.F, model, tmpl.dir + "/neutral");
  for (Landmark& l : r.landmarks.points)
    if (l.triangle >= 0) l.triangle = skin.triangle_origin[l.triangle];
  tmpl.auto_landmarks = std::move(r.landmarks);
  if (!file.empty()) write_cached(file, tmpl.auto_landmarks);
  return false;
}

}  // namespace fx::pipeline
