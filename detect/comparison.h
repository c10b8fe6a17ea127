// facexfer — the picture of automatic against manual landmarks on one render of the target.
#pragma once

#include "render/camera.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace fx::detect {

struct LandmarkPair {
  std::string label;  //!< drawn beside the automatic point when non-empty
  //! The points in the frame of V: detected, given, and (when known) refined by the fit.
  Eigen::Vector3d automatic = Eigen::Vector3d::Zero();
  Eigen::Vector3d manual = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> refined;
};

//! The pairs' colours (RGB), named on the picture's legend.
inline const Eigen::Vector3i kManualColour{255, 60, 60}, kAutomaticColour{255, 220, 0}, kRefinedColour{0, 200, 255};

//! Renders the surface (V, F) from `view` (its sphere filling 95 % of the image height; without
//! a radius, the whole surface), draws each pair — manual red, automatic yellow with its label,
//! refined cyan — with a legend saying so in words (and what the labels measure: `label_note`),
//! and writes the picture atomically as PNG of `size` × `size` px. Precondition: F indexes rows
//! of V. Throws RenderError when rendering fails, IoError when writing fails.
void write_landmark_pairs_png(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const render::FaceView& view,
                              const std::vector<LandmarkPair>& pairs, const std::string& path, int size = 768,
                              const std::string& label_note = "labels: automatic to manual");

}  // namespace fx::detect
