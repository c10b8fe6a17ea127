#include "core/geometry/surface_coverage.h"

#include <cassert>

namespace fx {

SurfaceCoverage surface_coverage(const SurfaceIndex& surface, const std::vector<unsigned char>& border,
                                 const Eigen::MatrixX3d& points, double reach, double tolerance) {
  const Eigen::MatrixX3i& F = surface.F();
  assert(border.size() == static_cast<std::size_t>(F.rows()));
  // A closest point at a corner lies on the border when the corner does, even when this
  // triangle's own edges there are interior (a fan whose other side is open).
  const std::vector<char> border_vertex = border_vertices(F, static_cast<int>(surface.V().rows()), border);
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
