// facexfer — stages 6 and 7 of the fit: lips closed and lids seated where the target closes
// them over (a scan).
#pragma once

#include "core/deform/close_lips.h"
#include "core/deform/seat_lids.h"
#include "fit/dense_pairs.h"
#include "fit/fit_types.h"

#include <Eigen/Core>

#include <vector>

namespace fx::fit {

//! The template's lips closed on a target whose lips are one surface (close_lips through
//! FitInput::inner_lip, FitParams::lips in target units): when enabled, the template has its 8
//! contact-line vertices and some part is `absent` (inner lips judged absent). Otherwise X
//! unchanged, not closed, none moved.
LipClosure close_target_lips(const Eigen::MatrixX3d& X, const FitInput& in, const Eigen::MatrixX3d& rest,
                             const std::vector<char>& absent, int absent_vertices, const TargetSurface& target, double iod,
                             const FitParams& params);

//! The template's lid margins (FitInput::lid_margins) seated where the target's eyes are closed
//! over (seat_lids, FitParams::lids in target units), when enabled. Otherwise X unchanged, no
//! eyes.
LidSeating seat_target_lids(const Eigen::MatrixX3d& X, const FitInput& in, const Eigen::MatrixX3d& rest,
                            const std::vector<char>& absent, const TargetSurface& target, double iod,
                            const FitParams& params);

}  // namespace fx::fit
