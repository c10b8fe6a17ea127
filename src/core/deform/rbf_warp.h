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
  //! φ of the basis functions.
  RbfKernel kernel = RbfKernel::Linear;
  //! λ on the kernel matrix's diagonal (subtracted for Linear, whose Green's function −r/(8π) is
  //! negative; added for Cubic and Gaussian): 0 interpolates the centres exactly; larger values
  //! trade fidelity for smoothness (in displacement units times kernel units).
  double regularization = 0.0;
  double gaussian_width = 1.0;  //!< Gaussian only, mesh units
  bool affine = true;           //!< add the affine part (needs ≥ 4 non-coplanar centres)
};

//! d(x) = Σᵢ wᵢ φ(|x − cᵢ|) + Aᵀ[x; 1].
struct RbfWarp {
  //! cᵢ, one per row.
  Eigen::MatrixX3d centers;
  //! wᵢ, one per centre.
  Eigen::MatrixX3d weights;
  //! A: rows 0–2 the linear part, row 3 the translation (zero without the affine part).
  Eigen::Matrix<double, 4, 3> affine = Eigen::Matrix<double, 4, 3>::Zero();
  //! Kernel and width the field was fitted with.
  RbfParams params;

  //! Displacement at each row of X (same units as the centres).
  Eigen::MatrixX3d displacement(const Eigen::MatrixX3d& X) const;
};

//! Fits the field with d(cᵢ) = Dᵢ (up to regularisation) by solving
//! [Φ + λI  P; Pᵀ 0] [w; a] = [D; 0] (Noh & Neumann, "Expression Cloning", SIGGRAPH 2001, use this
//! warp to carry a source face onto a target), with λ's sign as in RbfParams::regularization.
//! `displacements` has one row per centre. Throws SolverError when there are no centres or the
//! system is singular (coincident centres; with `affine`, fewer than 4 non-coplanar ones).
RbfWarp fit_rbf(const Eigen::MatrixX3d& centers, const Eigen::MatrixX3d& displacements, const RbfParams& params = {});

//! Indices of min(count, #P) rows of P spread by farthest-point sampling, starting from `first`
//! (a valid row index); empty for an empty P.
std::vector<int> farthest_point_sample(const Eigen::MatrixX3d& P, int count, int first = 0);

}  // namespace fx
