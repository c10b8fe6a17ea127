// facexfer detect tests — the ICT template's cleaned skin and its 68 landmark vertices, read once.
#pragma once

#include "core/clean/clean_mesh.h"
#include "core/io/landmark_io.h"
#include "core/io/mesh_io.h"
#include "test_support.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fx::detect::test_data {

struct Skin {
  Mesh mesh;                 // ICT skin, cleaned
  Eigen::MatrixX3d truth68;  // the 68 landmark vertices
};

inline const Skin* ict_skin() {
  static const Skin* skin = []() -> const Skin* {
    const auto shared = ::fx::test::shared_dir();
    if (shared.empty()) return nullptr;  // the tests say why (FX_REQUIRE_SHARED)
    const Mesh t = read_mesh((shared / "data/ict-facekit/template/neutral.obj").string());
    const LandmarkSet lm = read_vertex_landmarks((shared / "data/ict-facekit/FaceXModel/vertex_indices.json").string(), t);
    auto* s = new Skin{clean_mesh(t, {.weld = false}).mesh, Eigen::MatrixX3d(68, 3)};
    for (int k = 0; k < 68; ++k) s->truth68.row(k) = lm.points[k].xyz.transpose();
    return s;
  }();
  return skin;
}

inline double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / std::numbers::pi;
}

}  // namespace fx::detect::test_data
