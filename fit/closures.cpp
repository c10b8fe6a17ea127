#include "fit/closures.h"

#include <algorithm>
#include <array>

namespace fx::fit {

LipClosure close_target_lips(const Eigen::MatrixX3d& X, const FitInput& in, const Eigen::MatrixX3d& rest,
                             const std::vector<char>& absent, int absent_vertices, const TargetSurface& target, double iod,
                             const FitParams& params) {
  if (!params.close_lips || !in.inner_lip || in.inner_lip->size() != 8 || absent_vertices == 0) return {X, false, {}};
  std::array<int, 8> lip{};
  std::copy(in.inner_lip->begin(), in.inner_lip->end(), lip.begin());
  LipClosureParams lp = params.lip_closure;
  lp.depth = params.lip_depth_iod * iod;
  lp.max_seam_distance = params.lip_seam_gate_iod * iod;
  return close_lips(X, *in.template_F, rest, *in.skin, absent, lip, target.index, target.normals, lp);
}

LidSeating seat_target_lids(const Eigen::MatrixX3d& X, const FitInput& in, const Eigen::MatrixX3d& rest,
                            const std::vector<char>& absent, const TargetSurface& target, double iod,
                            const FitParams& params) {
  if (!params.seat_lids || !in.lid_margins || in.lid_margins->empty()) return {X, {}, {}};
  LidSeatParams lp = params.lid_seat;
  lp.max_recess = params.lid_max_recess_iod * iod, lp.min_radius = params.lid_min_radius_iod * iod;
  lp.max_rms = params.lid_max_rms_iod * iod;
  lp.rise = params.lid_rise_iod * iod, lp.step = params.lid_step_iod * iod, lp.ray_start = 0.2 * iod;
  return seat_lids(X, *in.template_F, rest, *in.skin, absent, *in.lid_margins, target.index, lp);
}

}  // namespace fx::fit
