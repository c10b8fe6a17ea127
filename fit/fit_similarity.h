// facexfer — stage 1 of the fit: the template placed on the target by a similarity.
#pragma once

#include "core/deform/similarity.h"
#include "fit/dense_pairs.h"
#include "fit/fit_types.h"
#include "fit/landmark_pairs.h"
#include "fit/outline_pairs.h"
#include "fit/refine_similarity.h"

#include <vector>

namespace fx::fit {

struct IcpSimilarity {
  Similarity similarity;  //!< template → target
  //! The robust landmark-only refinement, before the ICP rounds.
  SimilarityFitResult landmark_fit;
  int icp_rounds = 0;  //!< ICP rounds run (they end on convergence)
  //! The target's outline points (FitInput::target_outline, with SimilarityStageParams::outline), those of
  //! them given (on the target's own outline: similarity_outline), those paired in the last round.
  int outline_points = 0, outline_usable = 0, outline_pairs = 0;
  //! The paired outline vertices' mean distance from their rays after it (target units).
  double outline_residual = 0;
  double interocular = 0;  //!< the template's, scaled by the similarity (target units)
};

//! The target's outline points (FitInput::target_outline) on its own outline, not on a crop's
//! or a mask's border (outline_on_target), gated by the landmarks' spread (the similarity is not
//! known yet); empty without SimilarityStageParams::outline or an outline.
std::vector<OutlinePoint> similarity_outline(const FitInput& in, const LandmarkPairs& lm, const FitParams& params);

//! Umeyama on the landmarks, a robust refinement (refine_similarity), then ICP rounds on dense
//! pairs of `skin_ids` samples (with their mirror images, SimilarityStageParams::mirror_pairs) plus the
//! landmarks and the `outline` paired with the silhouette of the `shown` skin, until they
//! converge or SimilarityStageParams::icp_rounds end. Each landmark has the weight w = dense
//! pairs / landmarks, which refine_similarity applies inside the Huber loss: beyond
//! kIcpHuberIod / √w (a fraction of a millimetre) a landmark counts linearly, so the landmarks
//! together weigh far less than the dense pairs (docs/algorithms.md has the measurements).
//! `template_iod`: template_interocular of the template's landmarks.
IcpSimilarity fit_similarity(const FitInput& in, const LandmarkPairs& lm, const std::vector<OutlinePoint>& outline,
                             const TargetSurface& target, const std::vector<int>& skin_ids, const std::vector<int>& shown,
                             double template_iod, const FitParams& params);

}  // namespace fx::fit
