#include "core/io/landmark_io.h"

#include "core/errors.h"
#include "core/io/file_bytes.h"
#include "core/io/landmark_csv.h"
#include "core/io/ljson_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

namespace fx {

namespace {

using nlohmann::json;

json parse_json(const std::string& text, const std::string& path) {
  if (text.empty()) throw ParseError(path, "empty file", std::nullopt);
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw ParseError(path, std::string("invalid JSON: ") + e.what(), std::nullopt, static_cast<std::int64_t>(e.byte));
  }
}

Eigen::Vector3d vec3(const json& j, const std::string& path, const std::string& what) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw ParseError(path, what + ": expected [x, y, z]", std::nullopt);
  Eigen::Vector3d v(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  if (!v.allFinite()) throw ParseError(path, what + ": non-finite coordinate", std::nullopt);
  return v;
}

// iBUG points under their canonical names (ibug_name: "ibug68_36" is "right_eye_outer"), so that
// files naming the same point either way pair up; a point given under both names is an error.
LandmarkSet canonical(LandmarkSet set, const std::string& path) {
  std::vector<std::string> given;
  for (Landmark& l : set.points) {
    given.push_back(l.name);
    if (const auto k = ibug_index(l.name)) l.name = ibug_name(*k);
    for (std::size_t j = 0; j + 1 < given.size(); ++j)
      if (set.points[j].name == l.name)
        throw ParseError(path, "landmark " + l.name + " is given twice (as " + given[j] + " and " + given.back() + ")",
                         std::nullopt);
  }
  return set;
}

const json& landmark_object(const json& doc, const std::string& path) {
  const json& pts = doc.contains("landmarks") ? doc["landmarks"] : doc;
  if (!pts.is_object()) throw ParseError(path, "'landmarks' must be an object of named points", std::nullopt);
  return pts;
}

Landmark on_vertex(const Mesh& mesh, int v, const std::string& name, const std::string& path) {
  if (v < 0 || v >= mesh.vertex_count())
    throw InvalidInputError(path + ": landmark " + name + " uses vertex " + std::to_string(v) + " but the mesh has " +
                            std::to_string(mesh.vertex_count()));
  Landmark l;
  l.name = name;
  l.xyz = mesh.V.row(v).transpose();
  // The first triangle using the vertex, with the vertex's barycentric weight 1.
  for (int t = 0; t < mesh.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k)
      if (mesh.F(t, k) == v) {
        l.triangle = t;
        l.barycentric = Eigen::Vector3d::Zero();
        l.barycentric(k) = 1;
        return l;
      }
  return l;
}

bool is_vertex_file(const json& doc) {
  if (doc.contains("idx_to_landmark_verts")) return true;
  if (!doc.is_object()) return false;
  const json& pts = doc.contains("landmarks") ? doc["landmarks"] : doc;
  if (!pts.is_object() || pts.empty()) return false;
  return std::all_of(pts.begin(), pts.end(), [](const json& v) { return v.is_number_integer(); });
}

std::string attribute(const std::string& tag, const std::string& key) {
  const std::string pat = key + "=\"";
  std::size_t p = 0;
  while ((p = tag.find(pat, p)) != std::string::npos) {
    if (p == 0 || std::isspace(static_cast<unsigned char>(tag[p - 1]))) {
      const std::size_t s = p + pat.size(), e = tag.find('"', s);
      if (e == std::string::npos) return {};
      return tag.substr(s, e - s);
    }
    p += pat.size();
  }
  return {};
}

}  // namespace

namespace {
LandmarkSet coordinates_from(const json& doc, const std::string& path) {
  LandmarkSet set;
  for (const auto& [name, value] : landmark_object(doc, path).items()) {
    Landmark l;
    l.name = name;
    if (value.is_array()) {
      l.xyz = vec3(value, path, name);
    } else if (value.is_object() && value.contains("xyz")) {
      l.xyz = vec3(value["xyz"], path, name);
      if (value.contains("triangle") && value["triangle"].is_number_integer()) l.triangle = value["triangle"].get<int>();
      if (value.contains("barycentric")) l.barycentric = vec3(value["barycentric"], path, name + ".barycentric");
      if (value.contains("confidence") && value["confidence"].is_number()) l.confidence = value["confidence"].get<double>();
    } else {
      throw ParseError(path, "landmark " + name + ": expected [x,y,z] or {\"xyz\": [...]}", std::nullopt);
    }
    set.points.push_back(std::move(l));
  }
  if (set.points.empty()) throw ParseError(path, "no landmarks in the file", std::nullopt);
  return set;
}
}  // namespace

LandmarkSet read_landmarks_json(const std::string& path) {
  return canonical(coordinates_from(parse_json(read_file_bytes(path), path), path), path);
}

void write_landmarks_json(const LandmarkSet& set, const std::string& path) {
  json pts = json::object();
  for (const Landmark& l : set.points) {
    json p = {{"xyz", {l.xyz.x(), l.xyz.y(), l.xyz.z()}}};
    if (l.triangle >= 0) {
      p["triangle"] = l.triangle;
      p["barycentric"] = {l.barycentric.x(), l.barycentric.y(), l.barycentric.z()};
    }
    if (l.confidence >= 0) p["confidence"] = l.confidence;
    pts[l.name] = p;
  }
  write_file_atomic(path, json{{"landmarks", pts}}.dump(1) + "\n");
}

LandmarkSet read_picked_points(const std::string& path) {
  const std::string text = read_file_bytes(path);
  if (text.find("<PickedPoints") == std::string::npos)
    throw ParseError(path, "not a MeshLab PickedPoints file (no <PickedPoints>)", std::nullopt);
  LandmarkSet set;
  std::size_t p = 0;
  while ((p = text.find("<point", p)) != std::string::npos) {
    const std::size_t e = text.find('>', p);
    if (e == std::string::npos)
      throw ParseError(path, "unterminated <point> tag", std::nullopt, static_cast<std::int64_t>(p));
    const std::string tag = text.substr(p, e - p);
    p = e;
    if (attribute(tag, "active") == "0") continue;
    Landmark l;
    l.name = attribute(tag, "name");
    try {
      l.xyz =
          Eigen::Vector3d(std::stod(attribute(tag, "x")), std::stod(attribute(tag, "y")), std::stod(attribute(tag, "z")));
    } catch (const std::exception&) {
      throw ParseError(path, "point '" + l.name + "' lacks numeric x/y/z", std::nullopt);
    }
    if (!l.xyz.allFinite()) throw ParseError(path, "point '" + l.name + "' is not finite", std::nullopt);
    set.points.push_back(std::move(l));
  }
  if (set.points.empty()) throw ParseError(path, "no active points", std::nullopt);
  return canonical(std::move(set), path);
}

namespace {
LandmarkSet vertices_from(const json& doc, const std::string& path, const Mesh& mesh) {
  LandmarkSet set;
  if (doc.contains("idx_to_landmark_verts")) {
    const json& ids = doc["idx_to_landmark_verts"];
    if (!ids.is_array() || ids.size() != 68)
      throw ParseError(path, "idx_to_landmark_verts must list 68 vertex ids", std::nullopt);
    for (int k = 0; k < 68; ++k) {
      if (!ids[k].is_number_integer()) throw ParseError(path, "vertex id is not an integer", std::nullopt);
      set.points.push_back(on_vertex(mesh, ids[k].get<int>(), ibug_name(k), path));
    }
    return set;
  }
  for (const auto& [name, value] : landmark_object(doc, path).items()) {
    if (!value.is_number_integer()) throw ParseError(path, "landmark " + name + ": expected a vertex id", std::nullopt);
    set.points.push_back(on_vertex(mesh, value.get<int>(), name, path));
  }
  return set;
}
}  // namespace

LandmarkSet read_vertex_landmarks(const std::string& path, const Mesh& mesh) {
  return canonical(vertices_from(parse_json(read_file_bytes(path), path), path, mesh), path);
}

LandmarkSet read_landmarks(const std::string& path, const Mesh* mesh) {
  const std::string extension = lower_extension(path);
  if (extension == ".pp") return read_picked_points(path);
  if (extension == ".csv") return canonical(read_landmarks_csv(path), path);
  const std::string text = read_file_bytes(path);  // read once, whichever JSON it is
  if (extension == ".ljson" || is_ljson_text(text)) return canonical(parse_ljson(text, path), path);
  const json doc = parse_json(text, path);
  if (is_vertex_file(doc)) {
    if (!mesh) throw InvalidInputError(path + ": landmarks given as vertex ids need their mesh");
    return canonical(vertices_from(doc, path, *mesh), path);
  }
  return canonical(coordinates_from(doc, path), path);
}

}  // namespace fx
