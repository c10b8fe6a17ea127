#include "core/io/ljson_io.h"

#include "core/errors.h"
#include "core/io/file_bytes.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <map>

namespace fx {

namespace {

using nlohmann::json;

constexpr int kIbugPoints = 68;

// menpo's face_ibug_68 labels and their index ranges [first, last].
struct IbugLabel {
  const char* label;
  int first, last;
};
constexpr std::array<IbugLabel, 7> kIbugLabels{{{"jaw", 0, 16},
                                                {"left_eyebrow", 17, 21},
                                                {"right_eyebrow", 22, 26},
                                                {"nose", 27, 35},
                                                {"left_eye", 36, 41},
                                                {"right_eye", 42, 47},
                                                {"mouth", 48, 67}}};

json parse(const std::string& text, const std::string& path) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw ParseError(path, std::string("invalid JSON: ") + e.what(), std::nullopt, static_cast<std::int64_t>(e.byte));
  }
}

bool has_points(const json& j) {
  return j.is_object() && j.contains("landmarks") && j["landmarks"].is_object() && j["landmarks"].contains("points") &&
         j["landmarks"]["points"].is_array();
}

// The group read: version 3's first with 68 points (else its first), version 2's document.
std::pair<std::string, const json*> chosen_group(const json& doc, const std::string& path) {
  if (!doc.contains("groups")) {
    if (!has_points(doc)) throw ParseError(path, "LJSON without groups or landmarks.points", std::nullopt);
    return {"landmarks", &doc};
  }
  const json& groups = doc["groups"];
  if (!groups.is_object() || groups.empty())
    throw ParseError(path, "LJSON 'groups' is empty or not an object", std::nullopt);
  const json* first = nullptr;
  std::string first_name;
  for (const auto& [name, g] : groups.items()) {
    if (!has_points(g)) throw ParseError(path, "LJSON group '" + name + "' has no landmarks.points", std::nullopt);
    if (!first) first = &g, first_name = name;
    if (g["landmarks"]["points"].size() == kIbugPoints) return {name, &g};
  }
  return {first_name, first};
}

// Per point: the name its label gives it ("<label>_<i>"), where a label's mask covers it.
std::map<std::size_t, std::string> label_names(const json& group, std::size_t count, const std::string& path) {
  std::map<std::size_t, std::string> out;
  if (!group.contains("labels")) return out;
  if (!group["labels"].is_array()) throw ParseError(path, "LJSON 'labels' must be an array", std::nullopt);
  for (const json& l : group["labels"]) {
    if (!l.is_object() || !l.contains("label") || !l["label"].is_string() || !l.contains("mask") || !l["mask"].is_array())
      throw ParseError(path, "LJSON label without a name and a mask", std::nullopt);
    std::size_t i = 0;
    for (const json& m : l["mask"]) {
      if (!m.is_number_integer() || m.get<long long>() < 0 || static_cast<std::size_t>(m.get<long long>()) >= count)
        throw ParseError(path, "LJSON label '" + l["label"].get<std::string>() + "': mask index out of range", std::nullopt);
      out.emplace(static_cast<std::size_t>(m.get<long long>()), l["label"].get<std::string>() + "_" + std::to_string(i++));
    }
  }
  return out;
}

}  // namespace

bool is_ljson_text(const std::string& text) {
  try {
    const json doc = json::parse(text);
    return doc.is_object() && (doc.contains("groups") || has_points(doc));
  } catch (const json::parse_error&) {
    return false;
  }
}

LandmarkSet read_ljson(const std::string& path) { return parse_ljson(read_file_bytes(path), path); }

LandmarkSet parse_ljson(const std::string& text, const std::string& path) {
  const json doc = parse(text, path);
  if (!doc.is_object()) throw ParseError(path, "LJSON must be an object", std::nullopt);
  const auto [group_name, group] = chosen_group(doc, path);
  const json& points = (*group)["landmarks"]["points"];
  const std::size_t n = points.size();
  const std::map<std::size_t, std::string> labelled = label_names(*group, n, path);
  LandmarkSet set;
  for (std::size_t k = 0; k < n; ++k) {
    const json& p = points[k];
    const std::string where = "LJSON point " + std::to_string(k);
    if (p.is_null() || (p.is_array() && !p.empty() && p[0].is_null())) continue;  // missing (menpo writes NaN as null)
    if (!p.is_array() || (p.size() != 2 && p.size() != 3))
      throw ParseError(path, where + ": expected [x, y, z]", std::nullopt);
    if (p.size() == 2) throw ParseError(path, where + ": 2D points are image landmarks; a mesh needs 3D ones", std::nullopt);
    for (const json& c : p)
      if (!c.is_number()) throw ParseError(path, where + ": a coordinate is not a number", std::nullopt);
    const Eigen::Vector3d xyz(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    if (!xyz.allFinite()) throw ParseError(path, where + ": non-finite coordinate", std::nullopt);
    std::string name;
    if (n == kIbugPoints)
      name = ibug_name(static_cast<int>(k));
    else if (const auto l = labelled.find(k); l != labelled.end())
      name = l->second;
    else
      name = group_name + "_" + std::to_string(k);
    set.points.push_back({name, xyz, -1, Eigen::Vector3d::Zero(), -1});
  }
  if (set.points.empty()) throw ParseError(path, "LJSON has no point", std::nullopt);
  return set;
}

void write_ljson(const LandmarkSet& set, const std::string& path) {
  json points = json::array(), labels = json::array();
  bool ibug = !set.points.empty();
  for (const Landmark& l : set.points) ibug = ibug && ibug_index(l.name).has_value();
  if (ibug) {
    for (int k = 0; k < kIbugPoints; ++k) {
      const Landmark* l = set.find(ibug_name(k));
      points.push_back(l ? json{l->xyz.x(), l->xyz.y(), l->xyz.z()} : json{nullptr, nullptr, nullptr});
    }
    for (const IbugLabel& l : kIbugLabels) {
      json mask = json::array();
      for (int k = l.first; k <= l.last; ++k) mask.push_back(k);
      labels.push_back({{"label", l.label}, {"mask", mask}});
    }
  } else {
    json mask = json::array();
    for (std::size_t k = 0; k < set.points.size(); ++k) {
      const Landmark& l = set.points[k];
      points.push_back({l.xyz.x(), l.xyz.y(), l.xyz.z()});
      mask.push_back(k);
    }
    labels.push_back({{"label", "all"}, {"mask", mask}});
  }
  const json doc = {
      {"groups", {{"facexfer", {{"landmarks", {{"points", points}, {"connectivity", json::array()}}}, {"labels", labels}}}}},
      {"version", 3}};
  write_file_atomic(path, doc.dump(1) + "\n");
}

}  // namespace fx
