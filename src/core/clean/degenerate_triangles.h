// facexfer — find triangles that carry no surface.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fx {

struct DegenerateParams {
  //! A triangle whose area is below this fraction of the squared bounding-box diagonal has no
  //! area. 1e-14 catches exact zeros and rounding noise, never a real (even tiny) triangle.
  double relative_area = 1e-14;
};

struct DegenerateResult {
  std::vector<bool> keep;   //!< #F, false for dropped triangles
  int repeated_vertex = 0;  //!< a vertex used twice (e.g. after welding)
  int zero_area = 0;        //!< three distinct but collinear/coincident vertices
  int non_finite = 0;       //!< a corner with NaN/Inf coordinates
  int duplicate = 0;        //!< same three vertices as an earlier triangle (either orientation)
  int dropped() const { return repeated_vertex + zero_area + non_finite + duplicate; }
};

//! Classifies every triangle of F (rows of V); the first reason that applies is counted, tested
//! in the order repeated vertex, non-finite corner, zero area, duplicate (the earliest of
//! duplicates is kept). The area threshold is relative to V's bounding box (finite rows).
//! Precondition: F indexes rows of V. Throws nothing.
DegenerateResult degenerate_triangles(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                      const DegenerateParams& params = {});

}  // namespace fx
