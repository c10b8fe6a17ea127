#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cstdlib>
#include <fstream>
#include <map>
#include <random>

namespace fx::test {

namespace fs = std::filesystem;

fs::path shared_dir() {
  fs::path dir = FACEXFER_SHARED_DIR;
  if (const char* env = std::getenv("FACEXFER_SHARED"); env && *env) dir = env;
  std::error_code ec;
  if (fs::exists(dir / "data" / "ict-facekit" / "template" / "neutral.obj", ec) && fs::exists(dir / "bench" / "ict-dev", ec))
    return dir;
  return {};
}

bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && *ci;
}

TempDir::TempDir() {
  std::random_device rd;
  path_ = fs::temp_directory_path() / ("facexfer-test-" + std::to_string(rd()) + std::to_string(rd()));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

Eigen::MatrixX3d random_points(int n, unsigned seed, double scale) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::MatrixX3d P(n, 3);
  for (int i = 0; i < n; ++i) P.row(i) << u(rng), u(rng), u(rng);
  return P;
}

Similarity make_similarity(double scale, double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  Similarity s;
  s.scale = scale;
  s.R = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  s.t = t;
  return s;
}

const char* const kAsciiPlyQuad =
    "ply\nformat ascii 1.0\ncomment a quad and a triangle\n"
    "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
    "property uchar red\n"
    "element face 2\nproperty list uchar int vertex_indices\n"
    "end_header\n"
    "0 0 0 255\n1 0 0 0\n1 1 0 0\n0 1 0 0\n0.5 2 0.25 7\n"
    "4 0 1 2 3\n3 3 2 4\n";

Mesh cube_mesh() {
  Eigen::MatrixX3d V(8, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1;
  Eigen::MatrixX3i F(12, 3);
  F << 0, 2, 1, 0, 3, 2,  // bottom (z=0), normal -z
      4, 5, 6, 4, 6, 7,   // top
      0, 1, 5, 0, 5, 4,   // y=0
      2, 3, 7, 2, 7, 6,   // y=1
      1, 2, 6, 1, 6, 5,   // x=1
      3, 0, 4, 3, 4, 7;   // x=0
  return make_mesh(V, F);
}

Mesh sphere_mesh(double radius, int subdivisions, const Eigen::Vector3d& center) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> f = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                    {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& p : v) p.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> next;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    f = std::move(next);
  }
  Eigen::MatrixX3d V(v.size(), 3);
  for (std::size_t i = 0; i < v.size(); ++i) V.row(i) = (center + radius * v[i]).transpose();
  Eigen::MatrixX3i F(f.size(), 3);
  for (std::size_t i = 0; i < f.size(); ++i) F.row(i) = f[i].transpose();
  return make_mesh(V, F);
}

Mesh grid_mesh(int n) {
  Mesh m;
  m.V.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.V.row(j * (n + 1) + i) << double(i) / n, double(j) / n, 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      for (int v : {a, a + 1, a + n + 2, a + n + 1}) m.polygons.vertices.push_back(v);
      m.polygons.offsets.push_back(static_cast<int>(m.polygons.vertices.size()));
    }
  triangulate_polygons(m);
  return m;
}

Mesh concatenate(const Mesh& a, const Mesh& b) {
  Eigen::MatrixX3d V(a.V.rows() + b.V.rows(), 3);
  V << a.V, b.V;
  Eigen::MatrixX3i F(a.F.rows() + b.F.rows(), 3);
  F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return make_mesh(V, F);
}

Mesh to_soup(const Mesh& m) {
  Eigen::MatrixX3d V(m.F.rows() * 3, 3);
  Eigen::MatrixX3i F(m.F.rows(), 3);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      V.row(3 * f + k) = m.V.row(m.F(f, k));
      F(f, k) = static_cast<int>(3 * f + k);
    }
  return make_mesh(V, F);
}

std::vector<int> all_vertex_ids(const Mesh& m) {
  std::vector<int> ids(m.vertex_count());
  for (int i = 0; i < m.vertex_count(); ++i) ids[i] = i;
  return ids;
}

}  // namespace fx::test
