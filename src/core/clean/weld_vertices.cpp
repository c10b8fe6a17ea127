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
  // Cells four tolerances wide: a partner can only be in a neighbouring cell along an axis where
  // the point lies within one tolerance of its cell's face, so about 3 cells are searched, not 27.
  const double cell = r.tolerance > 0 ? 4 * r.tolerance : 1.0;
  const double margin = r.tolerance / cell;
  const double tol2 = r.tolerance * r.tolerance;

  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  // Per cell the last vertex put there, per vertex the one before it in its cell: no list per cell.
  std::unordered_map<CellKey, int, CellHash> head;
  head.reserve(static_cast<std::size_t>(n));
  std::vector<int> next(n, -1);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = V.row(i).transpose();
    if (!p.allFinite()) continue;
    const Eigen::Vector3d q = (p - box.min) / cell;
    const CellKey k{static_cast<std::int64_t>(std::floor(q.x())), static_cast<std::int64_t>(std::floor(q.y())),
                    static_cast<std::int64_t>(std::floor(q.z()))};
    const Eigen::Vector3d frac(q.x() - k.x, q.y() - k.y, q.z() - k.z);
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) lo[a] = frac[a] < margin ? -1 : 0, hi[a] = frac[a] > 1 - margin ? 1 : 0;
    for (int dx = lo[0]; dx <= hi[0]; ++dx)
      for (int dy = lo[1]; dy <= hi[1]; ++dy)
        for (int dz = lo[2]; dz <= hi[2]; ++dz) {
          auto it = head.find({k.x + dx, k.y + dy, k.z + dz});
          if (it == head.end()) continue;
          for (int j = it->second; j >= 0; j = next[j])
            if ((V.row(j).transpose() - p).squaredNorm() <= tol2) {
              const int a = find(parent, i), b = find(parent, j);
              if (a != b) parent[std::max(a, b)] = std::min(a, b);
            }
        }
    auto [it, fresh] = head.try_emplace(k, i);
    if (!fresh) next[i] = it->second, it->second = i;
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
