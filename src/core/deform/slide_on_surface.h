// facexfer — let vertices lying on a target surface slide along it until their displacement
// from a rest shape is as smooth as possible.
#pragma once

#include "core/geometry/closest_point.h"

#include <Eigen/Core>

#include <vector>

namespace fx {

struct SlideParams {
  //! Linearise–solve–re-project rounds, at most: they end when a round's mean step is below
  //! `step_tolerance` × the mean edge length of `rest`. From a rest shape far from the target
  //! (the similarity-placed template) the steps shrink by about a third per round (ict-01: 1 mm,
  //! then 0.55, 0.35, …, 0.03 mm after 12 rounds); near it (a landmark-warped one) in half as many.
  int rounds = 16;
  double step_tolerance = 0.01;
  //! Tikhonov damping of each round's tangential step, relative to the edge weights (1 per
  //! edge): keeps a round's step inside the region where the tangent plane approximates the
  //! surface. 0 takes the full Gauss–Newton step.
  double damping = 0.05;
  //! Each round's linear system is solved by conjugate gradients (preconditioned with the
  //! scalar graph Laplacian) to this relative residual; a round needing more than
  //! `cg_iterations` falls back to a direct sparse Cholesky solve. Loose on purpose (inexact
  //! Gauss–Newton: the next round re-linearises anyway): 1e-2 fits as well as 1e-6 on ict-dev and
  //! halves the slide's time.
  double cg_tolerance = 1e-2;
  int cg_iterations = 60;
};

struct SlideResult {
  Eigen::MatrixX3d V;
  //! Dirichlet energy of the displacement (Σ over edges of |d_i − d_j|², d = V − rest) before
  //! the first and after the last round, in squared units of V.
  double energy_before = 0, energy_after = 0;
  int rounds = 0;
  double last_step = 0;  //!< mean tangential step of the last round, units of V
  //! Per vertex: the target triangle it lies on (−1 for vertices that did not slide); a good
  //! hint for later closest-point queries of the same vertices.
  std::vector<int> triangle;
};

//! Closest-point projection bunches and stretches a mesh where it meets the target at a slant;
//! the template's own spacing is in `rest` (e.g. the warped template). This moves every vertex
//! with on_surface[v] along the target so that the displacement field V − rest has the least
//! Dirichlet energy over the mesh edges (uniform weights): the fixed point of "each vertex at its
//! neighbours' centroid plus its rest Laplacian coordinate, tangentially". Each round solves for
//! a step in every vertex's tangent plane (one sparse Cholesky solve, Gauss–Newton on the
//! constraint "on the surface") and projects back onto the target. Other vertices stay fixed
//! and act as the boundary. Identity: when V − rest is already constant over a connected
//! region, nothing moves.
SlideResult slide_on_surface(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                             const std::vector<char>& on_surface, const SurfaceIndex& target,
                             const SlideParams& params = {});

}  // namespace fx
