#include "core/clean/weld_vertices.h"

#include "core/geometry/bounding_box.h"
#include "core/geometry/close_pairs.h"

#include <algorithm>
#include <numeric>

namespace fx {

namespace {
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
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& [i, j] : close_pairs(V, r.tolerance)) {
    const int a = find(parent, i), b = find(parent, j);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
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
