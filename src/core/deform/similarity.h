// facexfer — similarity transforms (scale, rotation, translation).
#pragma once

#include <Eigen/Core>

namespace fx {

//! x ↦ scale · R · x + t.
struct Similarity {
  double scale = 1.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * (R * p) + t; }
  //! Applies to every row.
  Eigen::MatrixX3d apply(const Eigen::MatrixX3d& P) const;
  //! Rotates and scales directions/offsets (no translation).
  Eigen::MatrixX3d apply_linear(const Eigen::MatrixX3d& D) const;
  Similarity inverse() const;
};

//! Least-squares similarity mapping rows of `from` onto rows of `to` (Umeyama, "Least-squares
//! estimation of transformation parameters between two point patterns", PAMI 1991), optionally
//! weighted. Needs ≥ 3 non-collinear pairs; throws InvalidInputError otherwise.
Similarity umeyama_similarity(const Eigen::MatrixX3d& from, const Eigen::MatrixX3d& to,
                              const Eigen::VectorXd& weights = Eigen::VectorXd());

}  // namespace fx
