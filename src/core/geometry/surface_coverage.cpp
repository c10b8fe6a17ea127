#include "core/geometry/surface_coverage.h"

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <utility>

namespace fx {

std::vector<unsigned char> border_edges(const Eigen::MatrixX3i& F) {
  // Undirected edge key, triangle and which edge of it; sorted, a key seen once is a border.
  std::vector<std::pair<std::uint64_t, std::pair<int, int>>> edges;
  edges.reserve(static_cast<std::size_t>(F.rows()) * 3);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = F(t, (k + 1) % 3), b = F(t, (k + 2) % 3);
      if (a == b) continue;
      const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::uint32_t(std::max(a, b));
      edges.push_back({key, {static_cast<int>(t), k}});
    }
  std::sort(edges.begin(), edges.end());
  std::vector<unsigned char> border(static_cast<std::size_t>(F.rows()), 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j - i == 1) border[static_cast<std::size_t>(edges[i].second.first)] |= 1u << edges[i].second.second;
    i = j;
  }
  return border;
}

SurfaceCoverage surface_coverage(const SurfaceIndex& surface, const std::vector<unsigned char>& border,
                                 const Eigen::MatrixX3d& points, double reach, double tolerance) {
  const Eigen::MatrixX3i& F = surface.F();
  assert(border.size() == static_cast<std::size_t>(F.rows()));
  // Border vertices: a closest point at a corner lies on the border when the corner does, even
  // when this triangle's own edges there are interior (a fan whose other side is open).
  std::vector<char> border_vertex(static_cast<std::size_t>(surface.V().rows()), 0);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (border[static_cast<std::size_t>(t)] >> k & 1u)
        border_vertex[static_cast<std::size_t>(F(t, (k + 1) % 3))] =
            border_vertex[static_cast<std::size_t>(F(t, (k + 2) % 3))] = 1;
  SurfaceCoverage out;
  out.closest.resize(static_cast<std::size_t>(points.rows()));
  out.covered.assign(static_cast<std::size_t>(points.rows()), 0);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const ClosestPoint c = surface.closest(points.row(i).transpose());
    out.closest[static_cast<std::size_t>(i)] = c;
    if (c.triangle < 0) continue;
    bool on_border = false;
    for (int k = 0; k < 3 && !on_border; ++k) {
      if (c.barycentric(k) >= 1 - tolerance)  // at corner k
        on_border = border_vertex[static_cast<std::size_t>(F(c.triangle, k))] != 0;
      else if (c.barycentric(k) <= tolerance)  // on the edge opposite corner k
        on_border = (border[static_cast<std::size_t>(c.triangle)] >> k & 1u) != 0;
    }
    out.covered[static_cast<std::size_t>(i)] = !on_border || c.distance <= reach;
  }
  return out;
}

}  // namespace fx
