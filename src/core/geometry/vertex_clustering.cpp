#include "core/geometry/vertex_clustering.h"

#include "core/geometry/bounding_box.h"
#include "core/geometry/measures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

namespace fx {

ClusteredMesh cluster_vertices(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const ClusterParams& params) {
  ClusteredMesh out;
  const BoundingBox box = bounding_box(V);
  const double area = surface_area(V, F);
  // A smooth surface cut by a grid of cell c has about area / c² occupied cells and twice as
  // many triangles.
  out.cell = std::sqrt(2.0 * area / std::max(params.target_triangles, 1));
  if (!(out.cell > 0)) {
    out.V = V;
    out.F = F;
    return out;
  }
  const Eigen::Vector3d lo = box.min;
  auto key = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = ((p - lo) / out.cell).array().floor();
    return (static_cast<std::uint64_t>(q.x()) << 42) | (static_cast<std::uint64_t>(q.y()) << 21) |
           static_cast<std::uint64_t>(q.z());
  };
  std::unordered_map<std::uint64_t, int> cell_of;
  cell_of.reserve(V.rows() / 2 + 1);
  std::vector<int> cluster(V.rows(), -1);
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    if (!V.row(v).allFinite()) continue;
    const auto [it, fresh] = cell_of.try_emplace(key(V.row(v).transpose()), static_cast<int>(sum.size()));
    if (fresh) sum.emplace_back(Eigen::Vector3d::Zero()), count.push_back(0);
    cluster[v] = it->second;
    sum[it->second] += V.row(v).transpose();
    ++count[it->second];
  }
  out.V.resize(static_cast<Eigen::Index>(sum.size()), 3);
  for (std::size_t c = 0; c < sum.size(); ++c) out.V.row(static_cast<Eigen::Index>(c)) = (sum[c] / count[c]).transpose();
  std::vector<std::array<int, 3>> kept;
  struct Hash {
    std::size_t operator()(const std::array<int, 3>& r) const {
      return (static_cast<std::size_t>(r[0]) * 0x9E3779B97F4A7C15ull) ^
             (static_cast<std::size_t>(r[1]) * 0xC2B2AE3D27D4EB4Full) ^ static_cast<std::size_t>(r[2]);
    }
  };
  std::unordered_set<std::array<int, 3>, Hash> seen;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const int a = cluster[F(t, 0)], b = cluster[F(t, 1)], c = cluster[F(t, 2)];
    if (a < 0 || b < 0 || c < 0 || a == b || b == c || a == c) continue;
    // The same triangle once, whichever corner it starts from (same orientation).
    const int m = std::min({a, b, c});
    const std::array<int, 3> r = m == a ? std::array{a, b, c} : m == b ? std::array{b, c, a} : std::array{c, a, b};
    if (seen.insert(r).second) kept.push_back(r);
  }
  out.F.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t t = 0; t < kept.size(); ++t)
    out.F.row(static_cast<Eigen::Index>(t)) << kept[t][0], kept[t][1], kept[t][2];
  return out;
}

}  // namespace fx
