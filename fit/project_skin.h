// facexfer — stage 4 of the fit: the skin projected onto the target.
#pragma once

#include "core/deform/project_to_surface.h"
#include "fit/dense_pairs.h"
#include "fit/fit_types.h"

#include <Eigen/Core>

#include <vector>

namespace fx::fit {

//! Skin vertices of X (not `absent`) onto the target where a trustworthy closest point exists
//! (project_to_surface, within FitParams::projection.gate_iod · `iod`, normals agreeing); the
//! rest of the skin follows their displacement harmonically (harmonic_fill). X is updated; the
//! projection's result (which vertices were snapped) is returned.
ProjectionResult project_skin(Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const std::vector<char>& skin,
                              const std::vector<char>& absent, const TargetSurface& target, double iod,
                              const FitParams& params);

}  // namespace fx::fit
