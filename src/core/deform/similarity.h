// facexfer — similarity transforms (scale, rotation, translation).
#pragma once

#include <Eigen/Core>

namespace fx {

//! x ↦ scale · R · x + t.
struct Similarity {
  //! > 0.
  double scale = 1.0;
  //! Rotation (orthonormal, det +1).
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  //! Translation, in the destination's units.
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * (R * p) + t; }
  //! Applies to every row.
  Eigen::MatrixX3d apply(const Eigen::MatrixX3d& P) const;
  //! Rotates and scales directions/offsets (no translation).
  Eigen::MatrixX3d apply_linear(const Eigen::MatrixX3d& D) const;
  //! The inverse map (precondition: scale ≠ 0).
  Similarity inverse() const;
};

//! `outer` after `inner`: x ↦ outer.apply(inner.apply(x)).
Similarity compose(const Similarity& outer, const Similarity& inner);

//! Least-squares similarity mapping rows of `from` onto rows of `to` (Umeyama, "Least-squares
//! estimation of transformation parameters between two point patterns", PAMI 1991), optionally
//! weighted: `weights` holds one non-negative weight per pair; any other size means all 1.
//! Throws InvalidInputError for fewer than 3 pairs, row counts that differ, weights summing to
//! zero, coincident source points and collinear points.
Similarity umeyama_similarity(const Eigen::MatrixX3d& from, const Eigen::MatrixX3d& to,
                              const Eigen::VectorXd& weights = Eigen::VectorXd());

}  // namespace fx
