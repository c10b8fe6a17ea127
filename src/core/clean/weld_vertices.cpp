#include "core/clean/weld_vertices.h"

#include "core/geometry/bounding_box.h"

#include <cmath>
#include <numeric>
#include <unordered_map>

namespace fx {

namespace {
struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

int find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}
}  // namespace

WeldResult weld_vertices(const Eigen::MatrixX3d& V, const WeldParams& params) {
  const int n = static_cast<int>(V.rows());
  const BoundingBox box = bounding_box(V);
  WeldResult r;
  r.tolerance = params.relative_tolerance * box.diagonal();
  // A cell a little larger than the tolerance: every partner lies in the 27 cells around.
  const double cell = r.tolerance > 0 ? r.tolerance : 1.0;
  const double tol2 = r.tolerance * r.tolerance;

  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::unordered_map<CellKey, std::vector<int>, CellHash> grid;
  grid.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = V.row(i).transpose();
    if (!p.allFinite()) continue;
    const Eigen::Vector3d q = (p - box.min) / cell;
    const CellKey k{static_cast<std::int64_t>(std::floor(q.x())),
                    static_cast<std::int64_t>(std::floor(q.y())),
                    static_cast<std::int64_t>(std::floor(q.z()))};
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = grid.find({k.x + dx, k.y + dy, k.z + dz});
          if (it == grid.end()) continue;
          for (int j : it->second)
            if ((V.row(j).transpose() - p).squaredNorm() <= tol2) {
              const int a = find(parent, i), b = find(parent, j);
              if (a != b) parent[std::max(a, b)] = std::min(a, b);
            }
        }
    grid[k].push_back(i);
  }
  r.old_to_new.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    const int root = find(parent, i);
    if (root == i) {
      r.old_to_new[i] = static_cast<int>(r.new_to_old.size());
      r.new_to_old.push_back(i);
    } else {
      r.old_to_new[i] = r.old_to_new[root];  // root < i: already numbered
      ++r.merged;
    }
  }
  r.V.resize(static_cast<Eigen::Index>(r.new_to_old.size()), 3);
  for (std::size_t k = 0; k < r.new_to_old.size(); ++k) r.V.row(k) = V.row(r.new_to_old[k]);
  return r;
}

}  // namespace fx
