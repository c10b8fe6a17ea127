#include "pipeline/template_materials.h"

#include "core/errors.h"
#include "core/geometry/layer_gaps.h"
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
  std::string clear_over;  // the group whose cover in this one is clear (a cornea over the iris)
  double clear_opacity = 0.1;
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
      if (key == "base_color") {
        if (!value.is_array() || value.size() != 3) throw bad("must be [r, g, b]");
        Eigen::Vector3d c;
        for (int k = 0; k < 3; ++k) {
          if (!value[k].is_number() || value[k].get<double>() < 0 || value[k].get<double>() > 1)
            throw bad("components must be numbers in [0, 1]");
          c[k] = value[k].get<double>();
        }
        look.base_color = c;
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
        throw bad("is not a known key (base_color, opacity, shell, clear_over, clear_opacity)");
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

// A group whose look says `clear_over: B`, a shell over B (ICT's sclera over its eyeball):
// where it stands off B by more than kBulge times its median gap (layer_gaps: the cornea's bulge)
// it becomes a clear, glossy material of its own, "<name>.clear", through which B shows.
void split_clear_covers(const Mesh& neutral, const std::map<std::string, Look>& looks, TemplateMaterials& out) {
  constexpr double kBulge = 3.0;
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
    std::vector<int> shell, beneath;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (Eigen::Index t = 0; t < neutral.F.rows(); ++t) {
      const int k = out.triangle_material[t];
      if (k == static_cast<int>(a)) {
        shell.push_back(static_cast<int>(t));
        for (int j = 0; j < 3; ++j) {
          lo = lo.cwiseMin(neutral.V.row(neutral.F(t, j)).transpose());
          hi = hi.cwiseMax(neutral.V.row(neutral.F(t, j)).transpose());
        }
      } else if (k == static_cast<int>(b - out.materials.begin())) {
        beneath.push_back(static_cast<int>(t));
      }
    }
    if (shell.empty() || beneath.empty()) continue;
    const std::vector<double> gaps = layer_gaps(neutral.V, neutral.F, shell, beneath, (hi - lo).norm());
    std::vector<double> met;
    for (double g : gaps)
      if (std::isfinite(g)) met.push_back(g);
    if (met.size() < 2) continue;
    std::nth_element(met.begin(), met.begin() + static_cast<long>(met.size() / 2), met.end());
    const double bulge = kBulge * met[met.size() / 2];
    GlbMaterial clear = out.materials[a];
    clear.name += ".clear";
    clear.opacity = look->second.clear_opacity;
    clear.roughness = 0.05;
    clear.base_color_image.clear();
    const int id = static_cast<int>(out.materials.size());
    int count = 0;
    for (std::size_t i = 0; i < shell.size(); ++i)
      if (std::isfinite(gaps[i]) && gaps[i] > bulge) out.triangle_material[shell[i]] = id, ++count;
    if (count > 0) out.materials.push_back(std::move(clear));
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
