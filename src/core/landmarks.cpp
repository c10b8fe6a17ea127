#include "core/landmarks.h"

#include <cctype>
#include <cstdio>

namespace fx {

std::string ibug_name(int k) {
  for (const auto& s : kSemanticLandmarks)
    if (s.ibug == k) return s.name;
  char buf[16];
  std::snprintf(buf, sizeof buf, "ibug68_%02d", k);
  return buf;
}

std::optional<int> ibug_index(const std::string& name) {
  for (const auto& s : kSemanticLandmarks)
    if (name == s.name) return s.ibug;
  if (name.size() == 9 && name.rfind("ibug68_", 0) == 0 && std::isdigit(name[7]) && std::isdigit(name[8])) {
    const int k = (name[7] - '0') * 10 + (name[8] - '0');
    if (k < 68) return k;
  }
  return std::nullopt;
}

bool is_named_landmark(const std::string& name) { return name.rfind("ibug68_", 0) != 0; }

double mean_named_confidence(const LandmarkSet& set) {
  double sum = 0;
  int n = 0;
  for (const Landmark& l : set.points)
    if (l.confidence >= 0 && is_named_landmark(l.name)) sum += l.confidence, ++n;
  if (n == 0)
    for (const Landmark& l : set.points)
      if (l.confidence >= 0) sum += l.confidence, ++n;
  return n ? sum / n : -1;
}

const Landmark* LandmarkSet::find(const std::string& name) const {
  for (const auto& p : points)
    if (p.name == name) return &p;
  return nullptr;
}

LandmarkSet carry_landmarks(const LandmarkSet& surface_points, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V) {
  LandmarkSet out;
  for (const Landmark& l : surface_points.points) {
    if (l.triangle < 0 || l.triangle >= F.rows()) continue;
    Landmark c = l;
    c.xyz.setZero();
    for (int k = 0; k < 3; ++k) c.xyz += l.barycentric(k) * V.row(F(l.triangle, k)).transpose();
    out.points.push_back(std::move(c));
  }
  return out;
}

}  // namespace fx
