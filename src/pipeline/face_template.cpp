#include "pipeline/face_template.h"

#include "core/clean/clean_mesh.h"
#include "core/errors.h"
#include "core/io/landmark_io.h"
#include "core/io/mesh_io.h"
#include "detect/face_landmarks.h"

#include <algorithm>
#include <filesystem>

namespace fx::pipeline {

namespace fs = std::filesystem;

namespace {
std::string find_mesh(const fs::path& dir, const std::string& stem) {
  for (const char* ext : {".obj", ".ply", ".OBJ", ".PLY"})
    if (fs::exists(dir / (stem + ext))) return (dir / (stem + ext)).string();
  return {};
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
    throw InvalidInputError(dir + ": no template landmarks (give --template-landmarks, or put landmarks.json in the folder)");
  t.landmarks = read_landmarks(lm, &t.neutral);
  t.landmarks_source = lm;
  return t;
}

void detect_template_landmarks(FaceTemplate& tmpl, const detect::DlibFaceModel& model) {
  const CleanResult skin = clean_mesh(tmpl.neutral, {.weld = false}, tmpl.dir);
  detect::LandmarkResult r = detect::detect_landmarks(skin.mesh.V, skin.mesh.F, model, {}, tmpl.dir + "/neutral");
  for (Landmark& l : r.landmarks.points)
    if (l.triangle >= 0) l.triangle = skin.triangle_origin[l.triangle];
  tmpl.auto_landmarks = std::move(r.landmarks);
}

}  // namespace fx::pipeline
