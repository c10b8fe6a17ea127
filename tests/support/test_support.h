// facexfer tests — shared helpers: meshes made by code and access to ../shared data.
#pragma once

#include "core/deform/similarity.h"
#include "core/mesh.h"

#include <filesystem>
#include <string>
#include <vector>

namespace fx::test {

//! `../shared` (FACEXFER_SHARED_DIR at configure time, or $FACEXFER_SHARED), or empty when it
//! lacks the ICT template or ict-dev. Tests use FX_REQUIRE_SHARED instead of calling it.
std::filesystem::path shared_dir();

//! True when the environment variable CI is set (and not empty).
bool in_ci();

//! In a test body (or a fixture's SetUp): declares `var` as the ../shared folder, or ends the test
//! when the data is missing: skipped locally (GTEST_SKIP), failed under CI.
#define FX_REQUIRE_SHARED(var)                                                                   \
  [[maybe_unused]] const std::filesystem::path var = ::fx::test::shared_dir();                   \
  if (var.empty()) {                                                                             \
    if (::fx::test::in_ci()) FAIL() << "CI is set but the shared data folder is missing";        \
    GTEST_SKIP() << "shared data missing (set FACEXFER_SHARED or FACEXFER_SHARED_DIR): skipped"; \
  }

//! A fresh empty temporary directory, removed with all contents when the object dies.
class TempDir {
public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

private:
  std::filesystem::path path_;
};

void write_text(const std::string& path, const std::string& text);

//! `n` points uniform in the cube [-scale, scale]^3, the same for the same `seed`.
Eigen::MatrixX3d random_points(int n, unsigned seed, double scale = 1.0);

//! x → scale · R x + t with R the rotation by `angle` (radians) about `axis` (normalised here).
Similarity make_similarity(double scale, double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t);

//! An ascii PLY of a quad and a triangle (5 vertices, an extra vertex property).
extern const char* const kAsciiPlyQuad;

//! Axis-aligned unit cube [0,1]^3 as 12 outward triangles, 8 vertices.
Mesh cube_mesh();
//! Icosphere of `radius` around `center` with `subdivisions` 1:4 splits (outward triangles).
Mesh sphere_mesh(double radius = 1.0, int subdivisions = 3, const Eigen::Vector3d& center = Eigen::Vector3d::Zero());
//! n×n quads on the unit square in z=0 (as quads in `polygons`), (n+1)^2 vertices.
Mesh grid_mesh(int n);
//! Concatenates meshes as separate components (triangles only).
Mesh concatenate(const Mesh& a, const Mesh& b);
//! Every triangle with its own three vertices (polygon soup), triangles only.
Mesh to_soup(const Mesh& m);
//! 0, 1, …, #V − 1: every vertex of `m` as a candidate list.
std::vector<int> all_vertex_ids(const Mesh& m);

}  // namespace fx::test
