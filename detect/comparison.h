// facexfer — the picture of automatic against manual landmarks on one render of the target.
#pragma once

#include "render/camera.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace fx::detect {

struct LandmarkPair {
  std::string label;  //!< drawn beside the automatic point when non-empty
  //! Both points in the frame of V.
  Eigen::Vector3d automatic = Eigen::Vector3d::Zero();
  Eigen::Vector3d manual = Eigen::Vector3d::Zero();
};

//! Renders the surface (V, F) from `view` (its sphere filling 95 % of the image height; without
//! a radius, the whole surface), draws each pair — manual red, automatic yellow with its label —
//! and writes the picture atomically as PNG of `size` × `size` px. Precondition: F indexes rows
//! of V. Throws RenderError when rendering fails, IoError when writing fails.
void write_landmark_pairs_png(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const render::FaceView& view,
                              const std::vector<LandmarkPair>& pairs, const std::string& path, int size = 768);

}  // namespace fx::detect
