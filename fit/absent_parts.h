// facexfer — stage 3 of the fit: the template's hidden parts the target lacks.
#pragma once

#include "fit/dense_pairs.h"
#include "fit/fit_types.h"

#include <Eigen/Core>

#include <vector>

namespace fx::fit {

struct AbsentParts {
  //! #V: vertices of absent and untested parts and of absent parts' fringes.
  std::vector<char> absent;
  //! Hidden parts the target has no counterpart of, and their vertices (with their fringes).
  int parts = 0, vertices = 0;
  //! Hidden parts too small to test (AbsentPartParams::min_tested) and their vertices.
  int untested_parts = 0, untested_vertices = 0;
};

//! Hidden template parts (FitInput::hidden) the target lacks: the connected pieces of hidden
//! skin vertices of which too few (AbsentPartParams::presence) find, on the densely warped
//! template X, a target point within AbsentPartParams::gate_iod · `iod` whose normal agrees with
//! theirs and which is no more exposed than the template's own skin there (plus
//! AbsentPartParams::exposure_margin). The fringe (FitInput::hidden_fringe) joined to an absent
//! part goes with it. All false without FitInput::hidden.
AbsentParts find_absent_parts(const Eigen::MatrixX3d& X, const FitInput& in, const TargetSurface& target, double iod,
                              const FitParams& params);

}  // namespace fx::fit
