#include "pipeline/template_materials.h"

#include "core/deform/seat_lids.h"
#include "core/errors.h"
#include "core/geometry/layer_gaps.h"
#include "core/geometry/measures.h"
#include "core/geometry/median.h"
#include "core/io/file_bytes.h"
#include "core/io/mtl_io.h"
#include "pipeline/builtin_template_materials.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>

namespace fx::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A picture without blending draws mostly opaque groups solid and mostly clear ones not at all.
constexpr double kDrawnOpacity = 0.5;

// Specular strength at or above which the Phong exponent alone sets the roughness.
constexpr double kFullSpecular = 0.5;

// Walter et al. 2007, "Microfacet models for refraction through rough surfaces": a Phong
// exponent n matches a Beckmann width α = sqrt(2 / (n + 2)); glTF's roughness is sqrt(α).
double roughness_of(const MtlMaterial& m) {
  const double alpha = std::sqrt(2.0 / (m.shininess + 2.0));
  const double phong = std::sqrt(alpha);
  const double strength = std::min(1.0, m.specular.maxCoeff() / kFullSpecular);
  return 1.0 - (1.0 - phong) * strength;
}

// The look file's entry for one material.
struct Look {
  std::optional<Eigen::Vector3d> base_color;
  std::optional<double> opacity;
  bool shell = false;
  bool drop = false;       // left out of the .glb and the preview whatever --shells says
  std::string clear_over;  // the group whose cover in this one is clear (a cornea over the iris)
  double clear_opacity = 0.1;
  // The disc of the group beneath that shows through the clear cover: its iris and pupil colours
  // (none: the group beneath shows in its own colour) and the pupil's share of the disc's angle.
  std::optional<Eigen::Vector3d> iris_color;
  Eigen::Vector3d pupil_color{0.01, 0.01, 0.01};
  double pupil_share = 0.35;
};

std::map<std::string, Look> parse_looks(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw ParseError(source, std::string("invalid JSON: ") + e.what(), std::nullopt);
  }
  if (!j.is_object() || !j.contains("materials") || !j["materials"].is_object())
    throw ParseError(source, "expected {\"materials\": {name: {...}}}", std::nullopt);
  std::map<std::string, Look> out;
  for (const auto& item : j["materials"].items()) {
    const std::string& name = item.key();
    const json& entry = item.value();
    if (!entry.is_object()) throw ParseError(source, "material " + name + ": expected an object", std::nullopt);
    Look look;
    for (const auto& field : entry.items()) {
      const std::string& key = field.key();
      const json& value = field.value();
      auto bad = [&](const std::string& what) {
        std::string problem = "material ";
        problem.append(name).append(": ").append(key).append(" ").append(what);
        return ParseError(source, problem, std::nullopt);
      };
      auto colour = [&] {
        if (!value.is_array() || value.size() != 3) throw bad("must be [r, g, b]");
        Eigen::Vector3d c;
        for (int k = 0; k < 3; ++k) {
          if (!value[k].is_number() || value[k].get<double>() < 0 || value[k].get<double>() > 1)
            throw bad("components must be numbers in [0, 1]");
          c[k] = value[k].get<double>();
        }
        return c;
      };
      if (key == "base_color") {
        look.base_color = colour();
      } else if (key == "iris_color") {
        look.iris_color = colour();
      } else if (key == "pupil_color") {
        look.pupil_color = colour();
      } else if (key == "pupil_share") {
        if (!value.is_number() || value.get<double>() <= 0 || value.get<double>() >= 1)
          throw bad("must be a number between 0 and 1");
        look.pupil_share = value.get<double>();
      } else if (key == "drop") {
        if (!value.is_boolean()) throw bad("must be true or false");
        look.drop = value.get<bool>();
      } else if (key == "opacity") {
        if (!value.is_number() || value.get<double>() < 0 || value.get<double>() > 1)
          throw bad("must be a number in [0, 1]");
        look.opacity = value.get<double>();
      } else if (key == "shell") {
        if (!value.is_boolean()) throw bad("must be true or false");
        look.shell = value.get<bool>();
      } else if (key == "clear_over") {
        if (!value.is_string() || value.get<std::string>().empty()) throw bad("must name a material");
        look.clear_over = value.get<std::string>();
      } else if (key == "clear_opacity") {
        if (!value.is_number() || value.get<double>() < 0 || value.get<double>() > 1)
          throw bad("must be a number in [0, 1]");
        look.clear_opacity = value.get<double>();
      } else {
        throw bad(
            "is not a known key (base_color, opacity, shell, drop, clear_over, clear_opacity, iris_color, pupil_color, "
            "pupil_share)");
      }
    }
    out.emplace(name, look);
  }
  return out;
}

// The .mtl a neutral names by `mtllib`: beside it, in the folder above, in that folder's
// sub-folders (sorted, for a stable pick).
std::optional<fs::path> find_mtl(const Mesh& neutral, const fs::path& template_dir) {
  std::error_code ec;
  for (const std::string& lib : neutral.material_libraries) {
    std::vector<fs::path> dirs{template_dir, template_dir.parent_path()};
    std::vector<fs::path> subs;
    for (const auto& e : fs::directory_iterator(template_dir.parent_path(), ec))
      if (e.is_directory(ec)) subs.push_back(e.path());
    std::sort(subs.begin(), subs.end());
    dirs.insert(dirs.end(), subs.begin(), subs.end());
    for (const fs::path& d : dirs)
      if (fs::is_regular_file(d / lib, ec)) return d / lib;
  }
  return std::nullopt;
}

// The least-squares sphere through the vertices of `triangles` (fit_sphere, as the lid seating
// fits a scan's eyeball); none when they lie on no sphere (rms residual over 10 % of r: ICT's
// eyeball, its iris dipped in, has 4.5 %).
std::optional<Sphere> ball_of(const Mesh& mesh, const std::vector<int>& triangles) {
  std::vector<int> ids;
  for (int t : triangles)
    for (int j = 0; j < 3; ++j) ids.push_back(mesh.F(t, j));
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::vector<Eigen::Vector3d> points;
  points.reserve(ids.size());
  for (int id : ids) points.emplace_back(mesh.V.row(id).transpose());
  const Sphere s = fit_sphere(points);
  if (!(s.radius > 0) || s.rms > 0.1 * s.radius) return std::nullopt;
  return s;
}

Eigen::Vector3d centroid(const Mesh& mesh, int t) {
  return (mesh.V.row(mesh.F(t, 0)) + mesh.V.row(mesh.F(t, 1)) + mesh.V.row(mesh.F(t, 2))).transpose() / 3.0;
}

// The triangles of material `a` (the shell) and of `beneath_id`, and the shell's extent.
struct Layers {
  std::vector<int> shell, beneath;
  double extent = 0;  //!< the shell's bounding-box diagonal
};

Layers layers_of(const Mesh& neutral, const TemplateMaterials& out, std::size_t a, int beneath_id) {
  Layers l;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (Eigen::Index t = 0; t < neutral.F.rows(); ++t) {
    const int k = out.triangle_material[t];
    if (k == static_cast<int>(a)) {
      l.shell.push_back(static_cast<int>(t));
      for (int j = 0; j < 3; ++j) {
        lo = lo.cwiseMin(neutral.V.row(neutral.F(t, j)).transpose());
        hi = hi.cwiseMax(neutral.V.row(neutral.F(t, j)).transpose());
      }
    } else if (k == beneath_id) {
      l.beneath.push_back(static_cast<int>(t));
    }
  }
  l.extent = (hi - lo).norm();
  return l;
}

// The shell's triangles standing off the layer beneath by more than kBulge times the shell's
// median gap (layer_gaps: the cornea's bulge); none when fewer than two gaps are measured.
std::vector<int> bulging_part(const Mesh& neutral, const Layers& l) {
  constexpr double kBulge = 3.0;
  const std::vector<double> gaps = layer_gaps(neutral.V, neutral.F, l.shell, l.beneath, l.extent);
  std::vector<double> met;
  for (double g : gaps)
    if (std::isfinite(g)) met.push_back(g);
  if (met.size() < 2) return {};
  const double bulge = kBulge * median(met);
  std::vector<int> part;
  for (std::size_t i = 0; i < l.shell.size(); ++i)
    if (std::isfinite(gaps[i]) && gaps[i] > bulge) part.push_back(l.shell[i]);
  return part;
}

// The limbus on a ball beneath: the bulge's axis from the ball's centre, and the cosine of the
// limbus' angle about it (2: none found). The bulge's height over the ball along the shell,
// nearest the axis first; the limbus is where it has fallen to kLimbusLevel of the way from its
// top to the height the rest of the front keeps (ICT: 0.17 cm at the cornea's top, 0.03 over the
// front, limbus at 24°). With a limbus, the clear part becomes the round cap reaching
// kClearMargin past it (per-triangle gaps give a ragged edge; past the limbus the ball's own
// finer edge shows through).
struct Limbus {
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  double cos = 2.0;
};

Limbus limbus_of(const Mesh& neutral, const std::vector<int>& shell, const Sphere& ball, std::vector<int>& clear_part) {
  constexpr double kClearMargin = 1.15;
  constexpr double kLimbusLevel = 0.15;
  constexpr std::size_t kWindow = 9;  // triangles: the profile's median filter
  Limbus l;
  const Eigen::VectorXd areas = face_areas(neutral.V, neutral.F);
  for (int t : clear_part) l.axis += areas[t] * (centroid(neutral, t) - ball.center).normalized();
  l.axis.normalize();
  struct Sample {
    double cos, height;
    int triangle;
  };
  std::vector<Sample> by_angle;
  for (int t : shell) {
    const Eigen::Vector3d d = centroid(neutral, t) - ball.center;
    by_angle.push_back({l.axis.dot(d.normalized()), d.norm() - ball.radius, t});
  }
  std::sort(by_angle.begin(), by_angle.end(), [](const Sample& x, const Sample& y) { return x.cos > y.cos; });
  std::vector<double> front, top;
  for (const Sample& x : by_angle)
    if (x.cos > 0) front.push_back(x.height);
  const std::size_t top_count = std::max<std::size_t>(3, by_angle.size() / 20);
  for (std::size_t i = 0; i < std::min(top_count, by_angle.size()); ++i) top.push_back(by_angle[i].height);
  const double rest = median(front), peak = median(top);
  if (peak <= rest) return l;
  const double level = rest + kLimbusLevel * (peak - rest);
  for (std::size_t i = 0; i < by_angle.size(); ++i) {
    std::vector<double> window;
    for (std::size_t j = i; j < std::min(by_angle.size(), i + kWindow); ++j) window.push_back(by_angle[j].height);
    if (median(window) <= level) break;
    l.cos = by_angle[i].cos;
  }
  const double clear_cos = std::cos(std::min(M_PI, kClearMargin * std::acos(std::clamp(l.cos, -1.0, 1.0))));
  clear_part.clear();
  for (const Sample& x : by_angle)
    if (x.cos >= clear_cos) clear_part.push_back(x.triangle);
  return l;
}

// The part of the ball within the limbus as "<B>.iris", its middle (`pupil_share` of the
// limbus' angle) and the ball's far half (what an opening in the iris shows) as "<B>.pupil".
void add_iris_and_pupil(const Mesh& neutral, const std::vector<int>& beneath, int beneath_id, const Sphere& ball,
                        const Limbus& limbus, const Look& look, TemplateMaterials& out) {
  const double pupil_cos = std::cos(look.pupil_share * std::acos(limbus.cos));
  GlbMaterial iris = out.materials[beneath_id];
  GlbMaterial pupil = out.materials[beneath_id];
  iris.name += ".iris";
  iris.base_color = *look.iris_color;
  iris.base_color_image.clear();
  pupil.name += ".pupil";
  pupil.base_color = look.pupil_color;
  pupil.base_color_image.clear();
  const int iris_id = static_cast<int>(out.materials.size()), pupil_id = iris_id + 1;
  for (int t : beneath) {
    const double c = limbus.axis.dot((centroid(neutral, t) - ball.center).normalized());
    if (c >= pupil_cos || c < 0)  // the far half is what an opening in the iris shows
      out.triangle_material[t] = pupil_id;
    else if (c >= limbus.cos)
      out.triangle_material[t] = iris_id;
  }
  out.materials.push_back(std::move(iris));
  out.materials.push_back(std::move(pupil));
}

// A group whose look says `clear_over: B`, a shell over B (ICT's sclera over its eyeball):
// where it bulges off B (bulging_part: the cornea) it becomes a clear, glossy material of its
// own, "<name>.clear", through which B shows; on a ball B (ICT's eyeball) the clear part is the
// cap past the limbus (limbus_of), and with `iris_color` B's iris and pupil are drawn
// (add_iris_and_pupil): what the template's textures would draw.
void split_clear_covers(const Mesh& neutral, const std::map<std::string, Look>& looks, TemplateMaterials& out) {
  const std::size_t named = out.materials.size();
  for (std::size_t a = 0; a < named; ++a) {
    const auto look = looks.find(out.materials[a].name);
    if (look == looks.end() || look->second.clear_over.empty()) continue;
    const auto b = std::find_if(out.materials.begin(), out.materials.begin() + static_cast<long>(named),
                                [&](const GlbMaterial& g) { return g.name == look->second.clear_over; });
    if (b == out.materials.begin() + static_cast<long>(named)) {
      out.warnings.push_back("material " + out.materials[a].name + ": clear_over names " + look->second.clear_over +
                             ", which the template does not have");
      continue;
    }
    const int beneath_id = static_cast<int>(b - out.materials.begin());
    const Layers layers = layers_of(neutral, out, a, beneath_id);
    if (layers.shell.empty() || layers.beneath.empty()) continue;
    std::vector<int> clear_part = bulging_part(neutral, layers);
    if (clear_part.empty()) continue;
    const std::optional<Sphere> ball = ball_of(neutral, layers.beneath);
    const Limbus limbus = ball ? limbus_of(neutral, layers.shell, *ball, clear_part) : Limbus{};
    GlbMaterial clear = out.materials[a];
    clear.name += ".clear";
    clear.opacity = look->second.clear_opacity;
    clear.roughness = 0.05;
    clear.base_color_image.clear();
    for (int t : clear_part) out.triangle_material[t] = static_cast<int>(out.materials.size());
    out.materials.push_back(std::move(clear));
    if (ball && look->second.iris_color && limbus.cos <= 1)
      add_iris_and_pupil(neutral, layers.beneath, beneath_id, *ball, limbus, look->second, out);
  }
}

}  // namespace

ShellMode parse_shell_mode(const std::string& text) {
  if (text == "transparent") return ShellMode::Transparent;
  if (text == "drop") return ShellMode::Drop;
  if (text == "opaque") return ShellMode::Opaque;
  throw InvalidInputError("--shells " + text + ": expected transparent, drop or opaque");
}

TemplateMaterials load_template_materials(const Mesh& neutral, const std::string& template_dir,
                                          const MaterialParams& params) {
  TemplateMaterials out;
  TriangleMaterials used = triangle_materials(neutral);
  out.triangle_material = std::move(used.of_triangle);
  const std::vector<std::string>& names = used.names;
  if (names.empty()) return out;

  std::map<std::string, MtlMaterial> mtl;
  std::optional<fs::path> mtl_path;
  if (!params.mtl_file.empty())
    mtl_path = fs::path(params.mtl_file);
  else
    mtl_path = find_mtl(neutral, fs::path(template_dir));
  if (mtl_path) {
    for (MtlMaterial& m : read_mtl(mtl_path->string())) mtl.emplace(m.name, std::move(m));
    out.mtl_path = mtl_path->string();
    const std::string as =
        neutral.material_libraries.empty() ? mtl_path->filename().string() : neutral.material_libraries[0];
    out.shipped.push_back({mtl_path->string(), as});
  } else if (!neutral.material_libraries.empty()) {
    out.warnings.push_back("material library " + neutral.material_libraries[0] + " not found near " + template_dir +
                           " (give it with --mtl); default colours used");
  }

  std::error_code ec;
  const fs::path own_look = fs::path(template_dir) / "materials.json";
  std::map<std::string, Look> looks;
  if (!params.look_file.empty()) {
    looks = parse_looks(read_file_bytes(params.look_file), params.look_file);
    out.look_source = params.look_file;
  } else if (fs::is_regular_file(own_look, ec)) {
    looks = parse_looks(read_file_bytes(own_look.string()), own_look.string());
    out.look_source = own_look.string();
  } else {
    looks = parse_looks(kBuiltinTemplateMaterials, "built-in data/template_materials.json");
    out.look_source = "built-in";
  }

  for (const std::string& name : names) {
    GlbMaterial g{.name = name};
    if (const auto it = mtl.find(name); it != mtl.end()) {
      const MtlMaterial& m = it->second;
      g.base_color = m.diffuse;
      g.roughness = roughness_of(m);
      g.opacity = m.opacity;
      if (!m.diffuse_map.empty()) {
        const fs::path map =
            fs::path(m.diffuse_map).is_absolute() ? fs::path(m.diffuse_map) : mtl_path->parent_path() / m.diffuse_map;
        if (fs::is_regular_file(map, ec)) {
          g.base_color_image = map.string();
          g.base_color = Eigen::Vector3d::Ones();  // the image is the colour (glTF multiplies them)
          if (!fs::path(m.diffuse_map).is_absolute()) out.shipped.push_back({map.string(), m.diffuse_map});
        } else {
          out.warnings.push_back("material " + name + ": map " + map.string() + " not found; its colour used");
        }
      }
    } else if (mtl_path) {
      out.warnings.push_back("material " + name + " is not in " + mtl_path->string() + "; default colour used");
    }
    if (const auto it = looks.find(name); it != looks.end()) {
      const Look& look = it->second;
      if (look.base_color) g.base_color = *look.base_color, g.base_color_image.clear();
      if (look.shell) {
        out.shells.push_back(name);
        if (params.shells == ShellMode::Drop) g.drop = true;
        if (params.shells == ShellMode::Opaque) g.opacity = 1.0;
      }
      if (look.opacity && !(look.shell && params.shells == ShellMode::Opaque)) g.opacity = *look.opacity;
      if (look.drop) g.drop = true;
    }
    out.materials.push_back(std::move(g));
  }
  split_clear_covers(neutral, looks, out);
  return out;
}

TriangleLooks triangle_looks(const TemplateMaterials& m, Eigen::Index triangles, const Eigen::Vector3d& fallback) {
  TriangleLooks out;
  out.colour.resize(triangles, 3);
  out.drawn.assign(triangles, 1);
  for (Eigen::Index t = 0; t < triangles; ++t) {
    const int k = t < static_cast<Eigen::Index>(m.triangle_material.size()) ? m.triangle_material[t] : -1;
    if (k < 0) {
      out.colour.row(t) = fallback.transpose();
      continue;
    }
    const GlbMaterial& g = m.materials[k];
    out.colour.row(t) = g.base_color.transpose();
    out.drawn[t] = !g.drop && g.opacity >= kDrawnOpacity;
  }
  return out;
}

}  // namespace fx::pipeline
