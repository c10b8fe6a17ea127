#include "core/clean/degenerate_triangles.h"

#include "core/geometry/bounding_box.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <utility>
#include <vector>

namespace fx {

DegenerateResult degenerate_triangles(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const DegenerateParams& params) {
  DegenerateResult r;
  r.keep.assign(F.rows(), true);
  const double diag = bounding_box(V).diagonal();
  const double min_area2 = 4.0 * std::pow(params.relative_area * diag * diag, 2);  // |cross|^2
  // Duplicates found by sorting (corner set, index): the first of each run, the earliest in the
  // file, is kept.
  std::vector<std::pair<std::array<int, 3>, int>> keys;
  keys.reserve(static_cast<std::size_t>(F.rows()));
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
    keys.emplace_back(key, static_cast<int>(f));
  }
  std::sort(keys.begin(), keys.end());
  for (std::size_t i = 1; i < keys.size(); ++i)
    if (keys[i].first == keys[i - 1].first) r.keep[keys[i].second] = false, ++r.duplicate;
  return r;
}

}  // namespace fx
