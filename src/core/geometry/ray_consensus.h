// facexfer — the point nearest to several rays, with outlier rays rejected: one landmark seen by
// several cameras.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fx {

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  //!< unit
};

//! Distance of `p` from the line through `origin` along the unit vector `direction`.
double distance_to_line(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, const Eigen::Vector3d& p);

struct RayConsensusParams {
  //! A ray passing farther than this from the consensus point is an outlier (units of the rays'
  //! space; > 0). The farthest outlier is dropped and the point found again, until every ray left
  //! passes within it.
  double outlier_distance = 1.0;
  //! Fewer rays left than this: no consensus (≥ 1).
  int min_rays = 2;
  //! Rays closer to parallel than this many degrees (all of them) fix no point along them: the
  //! consensus is then the point of their common line nearest `prior`.
  double min_angle_deg = 2.0;
};

struct RayConsensus {
  bool found = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::vector<char> inlier;  //!< per ray
  int inliers = 0;
  //! Root mean square distance of the inlier rays from `point`.
  double rms = 0;
};

//! The point minimising the summed squared distances to the rays (the normal equations
//! Σ (I − d dᵀ) p = Σ (I − d dᵀ) o), regularised towards `prior` along the directions the rays do
//! not fix (a weight of 1e-6 per ray: nearly parallel rays fix no depth). Outliers are dropped one
//! at a time, farthest first (RayConsensusParams::outlier_distance), as in multi-view landmark
//! triangulation (Paulsen, Andersen, Larsen, Bærentzen, "Multi-view Consensus CNN for 3D Facial
//! Landmark Placement", ACCV 2018, which fits by least squares with outlier removal).
//! Preconditions: directions are unit vectors.
RayConsensus nearest_to_rays(const std::vector<Ray>& rays, const Eigen::Vector3d& prior,
                             const RayConsensusParams& params = {});

}  // namespace fx
