// facexfer — feature-preserving smoothing by bilateral filtering of face normals.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fx {

struct BilateralParams {
  int normal_iterations = 3;  //!< rounds of normal filtering
  //! Spatial Gaussian width, units of V; ≤ 0 means the mean distance between the centroids of
  //! faces that share a vertex.
  double sigma_spatial = 0.0;
  //! Range Gaussian width on |n_i − n_j|: creases sharper than about 2·asin(σ/2) (≈ 40° for
  //! 0.35) are kept (Zheng et al. use 0.2–0.5).
  double sigma_range = 0.35;
  int vertex_iterations = 10;  //!< rounds of the vertex update that follows the normals
};

//! Bilateral normal filtering (Zheng, Fu, Au, Tai, "Bilateral Normal Filtering for Mesh
//! Denoising", IEEE TVCG 2011): face normals are averaged over vertex-adjacent faces with area,
//! spatial and normal-difference weights; then vertices move to agree with the filtered normals
//! (x ← x + 1/|Fᵥ| Σ n nᵀ (c − x)). Only vertices with movable[v] (and at least one triangle)
//! move. Returns the new #V positions. Preconditions: F indexes rows of V, `movable` has #V
//! entries. Throws nothing.
Eigen::MatrixX3d bilateral_normal_smoothing(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                            const std::vector<char>& movable, const BilateralParams& params = {});

}  // namespace fx
