// facexfer — one target through the pipeline: read, clean, landmarks, fit, transfer, write.
#pragma once

#include "core/deform/expression_transfer.h"
#include "fit/fit_template.h"
#include "detect/landmark_backend.h"
#include "pipeline/face_template.h"

#include <string>
#include <vector>

namespace fx::detect {
class DlibFaceModel;
}

namespace fx::pipeline {

struct TargetJob {
  std::string name;       //!< output sub-folder name
  std::string target;     //!< mesh file
  std::string landmarks;  //!< optional landmark file (JSON, .pp); empty: detect
  std::string out_dir;    //!< the target's output folder; empty: compute only, write nothing
  //! Or landmarks already detected on this target (target frame; e.g. by the `landmarks`
  //! command): used as detected ones, without detecting again. Not owned.
  const LandmarkSet* detected = nullptr;
};

//! What goes into a target's folder besides neutral.obj, landmarks.json and report.json.
struct OutputParams {
  bool expressions = true;      //!< expressions/<name>.obj for every template expression
  bool ply = false;             //!< also neutral.ply and expressions/<name>.ply
  bool glb = true;              //!< <target>.glb: neutral + expressions as named morph targets
  //! target.glb (the viewer's overlay): denser targets are written as a clustered stand-in.
  int overlay_triangles = 200000;
  std::string animation_csv;    //!< weights file (frame,name,weight) → animation in the .glb
  int sweep_frames = 0;         //!< > 0 and no CSV: each expression 0→1→0 over this many frames
  double fps = 30;              //!< frames per second of the animation
  bool frames = false;          //!< also frames/frame_NNNNN.obj for every animation frame
  bool preview = true;          //!< preview.png: target + landmarks, fit, distance heat map, expressions
};

//! A fit whose metrics pass one of these is flagged for review (in report.json and the batch
//! summary), not failed: the outputs are written. Distances are fractions of the target's outer
//! inter-ocular distance, so the gate does not depend on units. Defaults sit about 2× above the
//! worst value measured on ict-dev with automatic landmarks.
struct QualityGate {
  double max_landmark_median_residual_iod = 0.05;  //!< landmarks the fit could not follow
  double max_mean_surface_distance_iod = 0.05;     //!< skin left off the target (crops, holes)
  double min_snapped_fraction = 0.5;               //!< skin vertices placed on the target
  int max_folded_triangles = 0;                    //!< left after relaxation
};

struct FitTargetParams {
  fit::FitParams fit;  //!< as given for manual landmarks; adjusted for detected ones (below)
  //! With detected landmarks: no landmark RBF (similarity only, then the dense steps) and no jaw
  //! line. The kernel and smoothing apply when `auto_landmark_rbf` is switched back on.
  bool auto_landmark_rbf = false;
  bool auto_ignore_brows = false;
  double auto_landmark_regularization_iod = 0.5;
  RbfKernel auto_landmark_kernel = RbfKernel::Gaussian;
  //! Dense RBF levels with detected landmarks (`fit.rbf_levels` applies to given ones). Without a landmark RBF,
  //! a finest level of 1000 closest-point centres pulls the skin along the closest points'
  //! tangential errors: measured on ict-dev, {100, 300} gives 1.63 mm mean / 4.17 mm p95 fit error
  //! against 1.69 / 4.43 for {100, 300, 1000} (no case worse), and saves the largest solve.
  //! With the 68 true landmarks the finest level still helps (0.98 against 1.01 mm).
  std::vector<int> auto_rbf_levels = {100, 300};
  //! With detected landmarks the slide restores the similarity-placed template's spacing, not
  //! the dense warp's (fit::FitParams::rest_before_dense_warp).
  bool auto_rest_before_dense_warp = true;
  //! Fitted landmarks (FitTargetResult::fitted_landmarks) farther than this from the target
  //! surface (in outer inter-ocular distances; any corner of their triangle) are left out.
  double fitted_landmark_gate_iod = 0.05;
  //! Automatic landmarks (targets without a landmark file, and the template's) come from this.
  detect::LandmarkBackend backend = detect::LandmarkBackend::Dlib;
  TransferParams transfer;
  OutputParams output;
  QualityGate quality;
};

struct FitTargetResult {
  fit::FitResult fit;
  LandmarkSet landmarks;         //!< the target's, as used by the fit (target frame)
  //! The template's own landmarks (its vertex ids / surface points) where the fit put them:
  //! the best estimate of the target's landmarks (ict-dev, detected landmarks: 1.2 mm mean over
  //! the 9 named points, against 2.6 mm for the detector's own points). Target frame. Only those
  //! on the target surface (see FitTargetParams::fitted_landmark_gate_iod).
  LandmarkSet fitted_landmarks;
  std::string landmarks_source;  //!< "auto" or the file
  ExpressionTransfer transfer;   //!< template-frame motion → target-frame motion
  std::vector<std::string> review_flags;  //!< quality-gate findings; empty: passed
  double interocular = 0;        //!< target's outer inter-ocular distance (target units)
  double landmark_residual_median_iod = 0;  //!< median landmark residual after the fit, in IODs
  std::vector<std::pair<std::string, double>> seconds;  //!< per stage, then "total"
};

//! Runs the pipeline for one target. When `job.out_dir` is set, writes `neutral.obj` (template
//! topology, vertex order, faces, UVs, groups; target frame and units), `expressions/<name>.obj`,
//! `<name>.glb`, `landmarks.json` (fitted_landmarks), `target_landmarks.json` (the landmarks the
//! fit used: detected or given) and `report.json` as one folder that appears complete or not at
//! all (an earlier output there is replaced). `model` is needed only when the job has no landmarks.
FitTargetResult fit_target(const FaceTemplate& tmpl, const TargetJob& job, const detect::DlibFaceModel* model,
                           const FitTargetParams& params = {});

//! How to look at the fitted face (target frame): the template's frame from its landmarks (eyes
//! above mouth, subject's left to the viewer's right) carried by the fitted similarity, and the
//! fitted landmarks' centre with about one eye distance around it (radius 0 when unknown).
struct FaceView {
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();  //!< camera → face
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0;
};
FaceView face_view(const FaceTemplate& tmpl, const FitTargetResult& r);

//! Template expression k carried onto the fitted neutral (target frame).
Eigen::MatrixX3d transferred_expression(const FaceTemplate& tmpl, const FitTargetResult& r, std::size_t k);

//! True when `dir` holds a complete output of fit_target (its report.json), so it may be skipped
//! by a resumed batch or replaced by a new fit.
bool is_target_output(const std::string& dir);

//! An earlier output or an empty folder: fit_target may replace it (anything else is refused).
bool replaceable_output(const std::string& dir);

}  // namespace fx::pipeline
