// facexfer — let vertices lying on a target surface slide along it until their displacement
// from a rest shape is as smooth as possible.
#pragma once

#include "core/geometry/closest_point.h"

#include <Eigen/Core>

#include <vector>

namespace fx {

struct SlideParams {
  //! Linearise–solve–re-project rounds, at most: they end when a round's mean step is below
  //! `step_tolerance` × the mean edge length of `rest`. The default leaves room for a rest shape
  //! far from the target (the similarity-placed template), whose steps shrink more slowly than a
  //! near one's (docs/algorithms.md#measured-reasons-for-the-defaults).
  int rounds = 16;
  //! Convergence: a round's mean step as a fraction of the mean rest edge.
  double step_tolerance = 0.01;
  //! Tikhonov damping of each round's tangential step, relative to the edge weights (1 per
  //! edge): keeps a round's step inside the region where the tangent plane approximates the
  //! surface. 0 takes the full Gauss–Newton step.
  double damping = 0.05;
  //! Each round's linear system is solved by conjugate gradients (preconditioned with the
  //! scalar graph Laplacian) to this relative residual; a round needing more than
  //! `cg_iterations` falls back to a direct sparse Cholesky solve. Loose on purpose (inexact
  //! Gauss–Newton): the next round re-linearises anyway, so a tighter solve buys no accuracy and
  //! costs time (docs/algorithms.md#measured-reasons-for-the-defaults).
  double cg_tolerance = 1e-2;
  //! Conjugate-gradient iterations before the direct fallback.
  int cg_iterations = 60;
};

struct SlideResult {
  //! Slid positions (on the target for the vertices that slid).
  Eigen::MatrixX3d V;
  //! Dirichlet energy of the displacement (Σ of |d_i − d_j|² over the edges with an on_surface
  //! end, d = V − rest) before the first and after the last round, squared units of V.
  double energy_before = 0, energy_after = 0;
  //! Rounds run.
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
//! a step in every vertex's tangent plane (Gauss–Newton on the constraint "on the surface":
//! preconditioned conjugate gradients, a sparse Cholesky solve when they do not converge) and
//! projects back onto the target. Other vertices (and on_surface vertices without neighbours)
//! stay fixed and act as the boundary. Identity: when V − rest is already constant over a
//! connected region, nothing moves. Returns the new positions, the energies and each slid
//! vertex's triangle. Preconditions: `rest` has the rows of V, F indexes both, `on_surface` has
//! #V entries; V, rest and the target share units. Throws nothing.
SlideResult slide_on_surface(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                             const std::vector<char>& on_surface, const SurfaceIndex& target,
                             const SlideParams& params = {});

}  // namespace fx
