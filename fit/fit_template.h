// facexfer — fit a template mesh onto a target surface of any topology.
#pragma once

#include "core/deform/bilateral_smoothing.h"
#include "core/deform/project_to_surface.h"
#include "core/deform/rbf_warp.h"
#include "core/deform/relax_folds.h"
#include "core/deform/similarity.h"
#include "core/deform/slide_on_surface.h"
#include "core/landmarks.h"
#include "fit/refine_similarity.h"

#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace fx::fit {

struct FitParams {
  //! Detected iBUG jaw-line points (0–16) follow the 2D silhouette, not a fixed place on the
  //! skin: with automatic landmarks leave them out of the fit (they stay in landmarks.json).
  bool ignore_jaw_contour = false;
  //! Also leave out the brows (iBUG 17–26): on untextured renders the detector has little to
  //! see there and their place varies with the brow ridge.
  bool ignore_brows = false;
  //! Landmarks below this confidence (when known) are left out.
  double min_landmark_confidence = 0.0;
  //! Dense closest-point rounds that refine the landmark similarity (ICP with a robust loss), at
  //! most this many: they end when a round moves the template's samples by less than
  //! `icp_tolerance_iod` on average. Run to convergence, ICP measured better on ict-dev with
  //! detected landmarks than 3 fixed rounds (1.57 against 1.63 mm mean fit error, with
  //! `rbf_levels` {100, 300}), and the same with the 68 true landmarks (0.975 against 0.980).
  int similarity_icp_rounds = 10;
  double icp_tolerance_iod = 0.002;
  int icp_samples = 1500;  //!< template skin points used per ICP round
  //! Warp the template by an RBF through the landmark pairs. Off for detected landmarks: their
  //! few millimetres of inconsistent noise bend the template more than they help (measured on
  //! ict-dev: 1.93 mm mean fit error without, 2.10–3.2 mm with).
  bool landmark_rbf = true;
  //! Landmark RBF: smoothing in inter-ocular distances. Manual landmarks are near exact (small
  //! value); detected ones carry a few millimetres of noise and should only guide (≈ 0.5).
  double landmark_regularization_iod = 0.02;
  //! Kernel of the landmark RBF. Linear (biharmonic, with affine part) extrapolates the face's
  //! displacements across the head; Gaussian (width in inter-ocular distances, no affine part)
  //! keeps them local, leaving regions far from landmarks to the similarity and dense steps.
  RbfKernel landmark_kernel = RbfKernel::Linear;
  double landmark_gaussian_width_iod = 0.8;
  //! With fewer landmark pairs than this (e.g. the 9 named points a person picks), a biharmonic
  //! warp extrapolates their small errors across the head: use the local Gaussian kernel with
  //! `sparse_landmark_regularization_iod` instead. Measured on ict-dev with the 9 manual points:
  //! 1.73 mm mean fit error against 2.30 mm for the linear kernel.
  int sparse_landmark_count = 20;
  double sparse_landmark_regularization_iod = 0.5;
  //! Coarse-to-fine dense RBF levels: centres per level (farthest-point samples of the skin).
  std::vector<int> rbf_levels = {100, 300, 1000};
  int iterations_per_level = 2;
  //! Dense correspondence gate: farthest accepted closest point per level, in inter-ocular
  //! distances, shrinking from the first level to the last.
  double gate_first_iod = 0.25;
  double gate_last_iod = 0.06;
  double dense_regularization_iod = 0.01;
  ProjectionParams projection;       //!< max_distance is set from `projection_gate_iod`
  double projection_gate_iod = 0.1;  //!< farthest a skin vertex may be snapped
  //! After projection, slide the snapped skin along the target until its displacement from the
  //! rest shape is smoothest (slide_on_surface): undoes the bunching of closest-point
  //! projection. Measured on ict-dev with automatic landmarks: 1.39 mm mean / 3.07 mm p95 fit
  //! error against 2.05 / 4.46 without.
  bool slide = true;
  SlideParams slide_params;
  //! The rest shape the slide restores and folds are judged against: the template after the
  //! landmark warp only (true), or after the dense closest-point warp too (false). The dense
  //! warp's closest points carry tangential errors wherever the template meets the target at a
  //! slant; with exact landmarks the landmark warp has already placed the template so that these
  //! are small and the dense shape is the better rest (ict-dev, 68 true landmarks: 0.98 against
  //! 1.02 mm mean fit error), with detected landmarks (similarity only) they are not (1.39
  //! against 1.52 mm). The dense warp still gives the projection its starting points.
  bool rest_before_dense_warp = false;
  bool relax = true;
  RelaxParams relax_params;
  bool smooth = true;
  BilateralParams smoothing;
};

struct FitInput {
  const Eigen::MatrixX3d* template_V = nullptr;  //!< template neutral, #V by 3
  const Eigen::MatrixX3i* template_F = nullptr;  //!< its triangles
  const std::vector<char>* skin = nullptr;       //!< #V: vertices that lie on the outer skin
  const LandmarkSet* template_landmarks = nullptr;
  const Eigen::MatrixX3d* target_V = nullptr;    //!< target surface (cleaned)
  const Eigen::MatrixX3i* target_F = nullptr;
  const LandmarkSet* target_landmarks = nullptr;
};

struct StageTime {
  std::string stage;
  double seconds = 0;
};

struct FitResult {
  Eigen::MatrixX3d V;              //!< template topology, target frame and units
  Similarity similarity;           //!< template → target
  SimilarityFitResult similarity_fit;
  std::vector<std::pair<std::string, double>> landmark_residuals;  //!< after the fit, target units
  int landmark_pairs = 0;
  int similarity_icp_rounds = 0;   //!< ICP rounds run (they end on convergence)
  int snapped = 0;                 //!< skin vertices on the target
  int unsnapped = 0;               //!< skin vertices that followed the warp (no trustworthy target)
  //! Dirichlet energy of the skin's displacement from the warped template before and after the
  //! slide (squared target units; 0 when the slide is off).
  double slide_energy_before = 0, slide_energy_after = 0;
  int slide_rounds = 0;
  int folded_before_relax = 0;
  int folded_after = 0;
  double mean_distance = 0;        //!< skin vertices to the target surface, target units
  Eigen::VectorXd distance;        //!< per vertex: that distance for skin vertices, NaN for the rest
  double max_distance = 0;
  double interocular = 0;          //!< target units (scaled template landmarks 36–45)
  std::vector<StageTime> timings;
};

//! The whole fit: landmark similarity (Umeyama, Ceres refinement, robust ICP), landmark RBF and
//! coarse-to-fine dense RBF warp, projection of skin vertices onto the target (closest point with
//! normal compatibility; others follow the warp by harmonic interpolation), fold relaxation and
//! bilateral-normal smoothing with re-projection. Inner (non-skin) vertices follow the warp.
//! Throws InvalidInputError for fewer than 4 landmark pairs.
FitResult fit_template(const FitInput& in, const FitParams& params = {});

}  // namespace fx::fit
