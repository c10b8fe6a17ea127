#include "core/geometry/close_pairs.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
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
}  // namespace

std::vector<std::pair<int, int>> close_pairs(const Eigen::MatrixX3d& P, double radius, const std::vector<char>& among) {
  assert(radius >= 0 && (among.empty() || among.size() == static_cast<std::size_t>(P.rows())));
  const int n = static_cast<int>(P.rows());
  const auto taken = [&](int i) { return (among.empty() || among[i]) && P.row(i).allFinite(); };
  // Cells are counted from the lowest point so that the integer cells stay small.
  Eigen::Vector3d origin = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (int i = 0; i < n; ++i)
    if (taken(i)) origin = origin.cwiseMin(P.row(i).transpose());
  // Cells four radii wide: a partner can only be in a neighbouring cell along an axis where the
  // point lies within one radius of its cell's face, so about 3 cells are searched, not 27.
  const double cell = radius > 0 ? 4 * radius : 1.0;
  const double margin = radius / cell;
  const double radius2 = radius * radius;
  // Per cell the last point put there, per point the one before it in its cell: no list per cell.
  // Each point is compared with the points put in before it, so every pair is met once.
  std::unordered_map<CellKey, int, CellHash> head;
  std::vector<int> next(n, -1);
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < n; ++i) {
    if (!taken(i)) continue;
    const Eigen::Vector3d p = P.row(i).transpose();
    const Eigen::Vector3d q = (p - origin) / cell;
    const CellKey k{static_cast<std::int64_t>(std::floor(q.x())), static_cast<std::int64_t>(std::floor(q.y())),
                    static_cast<std::int64_t>(std::floor(q.z()))};
    const Eigen::Vector3d frac(q.x() - static_cast<double>(k.x), q.y() - static_cast<double>(k.y),
                               q.z() - static_cast<double>(k.z));
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) lo[a] = frac[a] < margin ? -1 : 0, hi[a] = frac[a] > 1 - margin ? 1 : 0;
    for (int dx = lo[0]; dx <= hi[0]; ++dx)
      for (int dy = lo[1]; dy <= hi[1]; ++dy)
        for (int dz = lo[2]; dz <= hi[2]; ++dz) {
          const auto it = head.find({k.x + dx, k.y + dy, k.z + dz});
          if (it == head.end()) continue;
          for (int j = it->second; j >= 0; j = next[j])
            if ((P.row(j).transpose() - p).squaredNorm() <= radius2) pairs.emplace_back(j, i);
        }
    const auto [it, fresh] = head.try_emplace(k, i);
    if (!fresh) next[i] = it->second, it->second = i;
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

}  // namespace fx
