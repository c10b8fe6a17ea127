// facexfer — how exposed each vertex of a surface is to the outside: what a camera could see.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fx {

class TriangleBvh;

struct ExposureParams {
  //! Rays cast from each vertex, within `cone_deg` of its normal (a Fibonacci sphere's directions
  //! in that cone; fewer for a narrow cone).
  int directions = 96;
  double cone_deg = 75;
  //! When ≥ 0: a point stops casting once at least this fraction of all its rays has escaped and
  //! gets the fraction counted so far — exact for telling exposures below this value from the
  //! rest, and far fewer rays for the exposed majority of a surface.
  double decided_at = -1;
};

//! Per vertex with `which[v]` (all when empty): the fraction of rays leaving it within the cone
//! around its area-weighted normal that escape the surface (V, F) altogether — 1 on an exposed
//! cheek, near 0 deep in a nostril, between the lips or behind the lids, where no camera looks.
//! Vertices not asked for, and those without a normal, get -1. Rays start a hair off the surface
//! (1e-9 of the bounding diagonal). Precondition: F indexes rows of V, consistently wound outward.
std::vector<double> vertex_exposure(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                    const std::vector<char>& which = {}, const ExposureParams& params = {});

//! The directions a point with unit normal `normal` casts its rays in: those of a Fibonacci
//! sphere within the cone, about `params.directions` of them.
class ExposureCone {
public:
  explicit ExposureCone(const ExposureParams& params = {});
  //! The fraction of rays from `p` (nudged off the surface by `eps` along `normal`) within the
  //! cone around `normal` that hit nothing of `bvh`; -1 when no ray falls in the cone.
  double exposure(const TriangleBvh& bvh, const Eigen::Vector3d& p, const Eigen::Vector3d& normal, double eps) const;

private:
  std::vector<Eigen::Vector3d> dirs_;
  double cos_cone_;
  double decided_at_;
};

}  // namespace fx
