#include "core/clean/degenerate_triangles.h"

#include "core/geometry/bounding_box.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <unordered_set>

namespace fx {

namespace {
struct TripleHash {
  std::size_t operator()(const std::array<int, 3>& t) const {
    std::uint64_t h = static_cast<std::uint32_t>(t[0]);
    h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint32_t>(t[1]);
    h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint32_t>(t[2]);
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};
}  // namespace

DegenerateResult degenerate_triangles(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                      const DegenerateParams& params) {
  DegenerateResult r;
  r.keep.assign(F.rows(), true);
  const double diag = bounding_box(V).diagonal();
  const double min_area2 = 4.0 * std::pow(params.relative_area * diag * diag, 2);  // |cross|^2
  std::unordered_set<std::array<int, 3>, TripleHash> seen;
  seen.reserve(static_cast<std::size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    if (a == b || b == c || a == c) {
      r.keep[f] = false, ++r.repeated_vertex;
      continue;
    }
    const Eigen::Vector3d pa = V.row(a), pb = V.row(b), pc = V.row(c);
    if (!pa.allFinite() || !pb.allFinite() || !pc.allFinite()) {
      r.keep[f] = false, ++r.non_finite;
      continue;
    }
    if ((pb - pa).cross(pc - pa).squaredNorm() <= min_area2) {
      r.keep[f] = false, ++r.zero_area;
      continue;
    }
    std::array<int, 3> key{a, b, c};
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) r.keep[f] = false, ++r.duplicate;
  }
  return r;
}

}  // namespace fx
