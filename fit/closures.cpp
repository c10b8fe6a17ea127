#include "fit/closures.h"

#include <algorithm>
#include <array>

namespace fx::fit {

LipClosure close_target_lips(const Eigen::MatrixX3d& X, const FitInput& in, const Eigen::MatrixX3d& rest,
                             const std::vector<char>& absent, int absent_vertices, const TargetSurface& target, double iod,
                             const FitParams& params) {
  if (!params.lips.enabled || !in.inner_lip || in.inner_lip->size() != 8 || absent_vertices == 0) return {X, false, {}};
  std::array<int, 8> lip{};
  std::copy(in.inner_lip->begin(), in.inner_lip->end(), lip.begin());
  return close_lips(X, *in.template_F, rest, *in.skin, absent, lip, target.index, target.normals,
                    params.lips.in_target_units(iod));
}

LidSeating seat_target_lids(const Eigen::MatrixX3d& X, const FitInput& in, const Eigen::MatrixX3d& rest,
                            const std::vector<char>& absent, const TargetSurface& target, double iod,
                            const FitParams& params) {
  if (!params.lids.enabled || !in.lid_margins || in.lid_margins->empty()) return {X, {}, {}};
  return seat_lids(X, *in.template_F, rest, *in.skin, absent, *in.lid_margins, target.index,
                   params.lids.in_target_units(iod));
}

}  // namespace fx::fit
