// facexfer — stage 5 of the fit: the snapped skin slid along the target to the rest shape's
// spacing, and the absent parts rebuilt in the rest shape's form.
#pragma once

#include "core/deform/slide_on_surface.h"
#include "fit/dense_pairs.h"
#include "fit/fit_types.h"

#include <Eigen/Core>

#include <vector>

namespace fx::fit {

//! The `snapped` skin of X slid along the target towards the rest shape's spacing
//! (slide_on_surface, FitParams::slide_params). Without FitParams::slide: X as it is, every
//! vertex's triangle −1 and no rounds.
SlideResult slide_skin(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const Eigen::MatrixX3d& rest,
                       const std::vector<char>& snapped, const TargetSurface& target, const FitParams& params);

//! The `absent` vertices of X rebuilt in the rest shape's own form, hanging from the fitted skin
//! around them (laplacian_edit, the rest fixed); X itself when none is absent.
Eigen::MatrixX3d rebuild_absent(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const Eigen::MatrixX3d& rest,
                                const std::vector<char>& absent);

}  // namespace fx::fit
