// facexfer — radial-basis-function displacement fields.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fx {

enum class RbfKernel {
  Linear,    //!< φ(r) = r: the biharmonic spline in 3D, smoothest interpolant (Carr et al. 2001)
  Cubic,     //!< φ(r) = r³: triharmonic
  Gaussian,  //!< φ(r) = exp(-(r/width)²): local, for fine levels
};

struct RbfParams {
  RbfKernel kernel = RbfKernel::Linear;
  //! λ added to the kernel matrix's diagonal: 0 interpolates the centres exactly; larger values
  //! trade fidelity for smoothness (in displacement units times kernel units).
  double regularization = 0.0;
  double gaussian_width = 1.0;  //!< Gaussian only, mesh units
  bool affine = true;           //!< add the affine part (needs ≥ 4 non-coplanar centres)
};

//! d(x) = Σᵢ wᵢ φ(|x − cᵢ|) + Aᵀ[x; 1].
struct RbfWarp {
  Eigen::MatrixX3d centers;
  Eigen::MatrixX3d weights;
  Eigen::Matrix<double, 4, 3> affine = Eigen::Matrix<double, 4, 3>::Zero();
  RbfParams params;

  //! Displacement at each row of X.
  Eigen::MatrixX3d displacement(const Eigen::MatrixX3d& X) const;
};

//! Fits the field with d(cᵢ) = Dᵢ (up to regularisation) by solving
//! [Φ + λI  P; Pᵀ 0] [w; a] = [D; 0] (Noh & Neumann, "Expression Cloning", SIGGRAPH 2001, use this
//! warp to carry a source face onto a target). Throws SolverError when the system is singular.
RbfWarp fit_rbf(const Eigen::MatrixX3d& centers, const Eigen::MatrixX3d& displacements, const RbfParams& params = {});

//! Indices of `count` rows of P spread by farthest-point sampling, starting from `first`.
std::vector<int> farthest_point_sample(const Eigen::MatrixX3d& P, int count, int first = 0);

}  // namespace fx
