#include "fit/fit_types.h"

namespace fx::fit {

ProjectionParams ProjectionStageParams::in_target_units(double iod) const {
  ProjectionParams p;
  p.mode = mode;
  p.max_distance = gate_iod * iod;
  p.min_normal_dot = min_normal_dot;
  p.reject_border = reject_border;
  return p;
}

LipClosureParams LipStageParams::in_target_units(double iod) const {
  LipClosureParams p;
  p.rings = rings;
  p.depth = depth_iod * iod;
  p.absent_reach = absent_reach;
  p.max_seam_distance = seam_gate_iod * iod;
  return p;
}

LidSeatParams LidStageParams::in_target_units(double iod) const {
  LidSeatParams p;
  p.rings = rings;
  p.max_recess = max_recess_iod * iod, p.min_radius = min_radius_iod * iod, p.max_rms = max_rms_iod * iod;
  p.rise = rise_iod * iod;
  p.corner_sector_deg = corner_sector_deg;
  p.step = step_iod * iod;
  p.ray_start = ray_start_iod * iod;
  return p;
}

TuckParams TuckStageParams::in_target_units(double iod) const {
  TuckParams p;
  p.on_surface = on_surface_iod * iod;
  p.other_layer = other_layer_iod * iod;
  p.margin = margin_iod * iod;
  p.rounds = rounds;
  return p;
}

}  // namespace fx::fit
