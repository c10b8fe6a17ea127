// facexfer — fit a template mesh onto a target surface of any topology.
#pragma once

#include "fit/fit_types.h"

namespace fx::fit {

//! The whole fit, in stages (fit/README.md): 1. similarity (Umeyama, Ceres refinement, robust
//! ICP), 2. landmark RBF and coarse-to-fine dense RBF warps, 3. absent parts, 4. projection of
//! skin vertices onto the target (closest point with normal compatibility; others follow by
//! harmonic interpolation), 5. the slide along the target, 6. lips, 7. lids, 8. fold
//! relaxation, 9. bilateral-normal smoothing with re-projection, 10. the tuck, 11. measures.
//! Inner (non-skin) vertices follow the warp. Returns the fitted neutral in the target's frame and units, with
//! its metrics. Preconditions: every FitInput pointer is set, template_F indexes template_V and
//! `skin` has #V entries, target_F indexes target_V. Throws InvalidInputError for fewer than 4
//! landmark pairs or degenerate (collinear) ones, SolverError when an RBF system is singular.
FitResult fit_template(const FitInput& in, const FitParams& params = {});

}  // namespace fx::fit
