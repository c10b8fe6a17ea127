// facexfer — the landmark pairs the fit places the template by.
#pragma once

#include "fit/fit_types.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace fx::fit {

//! Fewer pairs cannot place a similarity (three could be collinear).
inline constexpr std::size_t kMinLandmarkPairs = 4;

//! Landmark pairs by name: the template's point, the target's point.
struct LandmarkPairs {
  std::vector<std::string> names;
  Eigen::MatrixX3d from, to;
  //! Per pair, mean 1: how far the similarity trusts it (LandmarkPairParams::confidence_weights).
  Eigen::VectorXd weight;
};

//! The target's landmarks (FitInput::target_landmarks) the template has too, in the target's
//! order, without the jaw line or the brows when FitParams says so and without those below
//! LandmarkPairParams::min_confidence. Throws InvalidInputError for fewer than
//! kMinLandmarkPairs.
LandmarkPairs pair_landmarks(const FitInput& in, const FitParams& params);

//! The template's outer eye-corner distance, or a stand-in from the landmarks' spread (`from`:
//! their positions) when it lacks those corners.
double template_interocular(const LandmarkSet& landmarks, const Eigen::MatrixX3d& from);

}  // namespace fx::fit
