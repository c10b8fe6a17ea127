// facexfer — one target through the pipeline, computed: read, clean, landmarks, fit, transfer,
// metrics and the quality gate. Writing the result is a separate step (target_outputs.h).
#pragma once

#include "core/clean/clean_mesh.h"
#include "core/deform/expression_transfer.h"
#include "core/geometry/closest_point.h"
#include "detect/landmark_backend.h"
#include "detect/surface_look.h"
#include "fit/fit_template.h"
#include "pipeline/face_template.h"
#include "pipeline/review.h"
#include "pipeline/visible_repair.h"
#include "render/camera.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace fx::detect {
class DlibFaceModel;
}

namespace fx::pipeline {

//! Seconds per named stage, in order.
using StageSeconds = std::vector<std::pair<std::string, double>>;

//! Where a target's landmarks came from.
enum class LandmarkSource {
  Detected,  //!< the detector's, on the target's renders
  File,      //!< a file given with the target
};

//! As report.json and the summaries write it: "auto" for detected landmarks, else the file.
inline std::string landmarks_source_text(LandmarkSource source, const std::string& file) {
  return source == LandmarkSource::Detected ? "auto" : file;
}

//! Which target, and where its landmarks come from.
struct TargetInput {
  std::string name;       //!< names the target in its outputs (`<name>.glb`, the preview's title)
  std::string mesh;       //!< mesh file (OBJ, PLY, .glb or .gltf)
  std::string landmarks;  //!< landmark file (JSON, .pp, vertex ids); empty: detect them
};

//! The fit for landmarks found by the detector rather than picked by a person: they carry a few
//! millimetres of noise, so they place the template (similarity) and leave the shape to the
//! dense stages — no landmark RBF, no jaw line (it follows the 2D silhouette), the dense RBF's
//! two coarse levels only, and the slide restores the similarity-placed template's spacing.
//! Everything else as in `given`. The reasons, measured, are in
//! docs/algorithms.md#measured-reasons-for-the-defaults.
fit::FitParams detected_landmark_fit_params(fit::FitParams given = {});

struct TargetParams {
  fit::FitParams fit_given;                                      //!< landmarks from a file
  fit::FitParams fit_detected = detected_landmark_fit_params();  //!< landmarks detected here
  //! Automatic landmarks (targets without a landmark file, and the template's) come from this.
  detect::LandmarkBackend backend = detect::LandmarkBackend::Dlib;
  //! Fitted landmarks (TargetResult::fitted_landmarks) farther than this from the target surface
  //! (in IODs; any corner of their triangle) are left out: the warp carried them off the target.
  double fitted_landmark_gate_iod = 0.05;
  //! How expressions are carried onto the fitted neutral.
  TransferParams transfer;
  //! The template's expression contacts (FaceTemplate::contacts: the lids' on a blink) are kept
  //! on the target (keep_contacts). Without it a blink stays open by however much wider the
  //! fitted lids stand than the template's.
  bool keep_contacts = true;
  //! When a fit is flagged for review.
  QualityGate quality;
  //! Measure and gate the fit (TargetResult::review, review_flags); off where only the fitted
  //! landmarks are wanted (`facexfer landmarks`).
  bool review = true;
  //! Which expressions the review draws besides the neutral, and from where.
  VisibilityParams visibility;
  //! Rebuild, in the template's local shape, the skin a viewer would see inside-out on the fitted
  //! neutral and on every transferred expression (repair_visible_inside_out).
  bool repair_visible = true;
  VisibleRepairParams visible_repair;
  //! Threads for the work of one target that splits (the expressions' visible repair, the
  //! spatial indices of a dense target): the outputs are the same for any count. 1 in a batch,
  //! whose workers already use the cores; `facexfer fit` and `compare` use all of them.
  int threads = 1;
  //! Detect on renders painted with the target's own colours when its file has them (a scan's
  //! texture, vertex colours; detect::LandmarkParams::paint), else on the shaded geometry.
  bool paint_detection = true;
};

//! A target read from its file and cleaned, with the landmarks the fit will use.
struct PreparedTarget {
  //! TargetInput::name.
  std::string name;
  //! TargetInput::mesh.
  std::string mesh_path;
  CleanResult cleaned;  //!< the surface to fit (cleaned.mesh) and what cleaning removed
  //! cleaned.mesh's spatial index, built once and shared by the detection, the fit and the review.
  std::shared_ptr<const SurfaceIndex> surface;
  LandmarkSet landmarks;  //!< target frame; triangle ids refer to the file's triangles
  //! Detected landmarks only: the jaw line as each view's rays (detect::LandmarkResult::outline).
  std::vector<OutlinePoint> outline;
  LandmarkSource landmark_source = LandmarkSource::Detected;
  std::string landmark_file;  //!< with LandmarkSource::File
  //! What the detector's views showed: "texture" (the file's colour images), "vertex colours",
  //! "shaded" (the geometry alone), or "" when the landmarks were given.
  std::string detection_look;
  //! Colours the file names but that could not be used (a texture missing or undecodable).
  std::vector<std::string> colour_problems;
  //! Wall time of the two steps.
  double seconds_read_clean = 0, seconds_landmarks = 0;
  //! True when the landmarks came from the detector.
  bool detected() const { return landmark_source == LandmarkSource::Detected; }
};

//! Everything known about one fitted target: what the outputs are written from.
struct TargetResult {
  //! TargetInput::name.
  std::string name;
  //! TargetInput::mesh.
  std::string mesh_path;
  CleanResult cleaned;  //!< the target surface the template was fitted to
  //! cleaned.mesh's spatial index (PreparedTarget::surface) while it is fitted; null after.
  std::shared_ptr<const SurfaceIndex> surface;
  //! The fitted neutral and its metrics.
  fit::FitResult fit;
  LandmarkSet landmarks;  //!< the target's, as used by the fit (target frame)
  //! The template's own landmarks where the fit put them (target frame): the best estimate of
  //! the target's landmarks. Only those on the target surface (TargetParams::fitted_landmark_gate_iod).
  LandmarkSet fitted_landmarks;
  LandmarkSource landmark_source = LandmarkSource::Detected;  //!< PreparedTarget::landmark_source
  std::string landmark_file;                                  //!< with LandmarkSource::File
  std::string detection_look;                                 //!< PreparedTarget::detection_look
  //! PreparedTarget::colour_problems.
  std::vector<std::string> colour_problems;
  ExpressionTransfer transfer;  //!< template-frame motion → target-frame motion
  //! TargetParams::keep_contacts: the transfer keeps the template's expression contacts.
  bool keep_contacts = false;
  //! The mode `transfer` was prepared with.
  TransferMode transfer_mode = TransferMode::Similarity;
  //! Per template expression, the vertices repair_visible_inside_out rebuilt and by how much
  //! (target units; added to its transferred motion); empty where nothing was.
  std::vector<std::vector<std::pair<int, Eigen::Vector3d>>> expression_repairs;
  //! What the repair did: inside-out skin pixels at its resolution before and after, on the
  //! neutral and summed over the expressions, the neutral's vertices rebuilt and the expressions
  //! changed.
  struct RepairSummary {
    long neutral_before = 0, neutral_after = 0, expressions_before = 0, expressions_after = 0;
    int neutral_vertices = 0, expressions_repaired = 0;
  } repair;
  ReviewFigures review;                     //!< what the gate judged
  std::vector<ReviewFlag> review_flags;     //!< the gate's findings, worst first; empty: passed
  double interocular = 0;                   //!< target's outer inter-ocular distance (target units)
  double landmark_residual_median_iod = 0;  //!< median landmark residual after the fit, in IODs
  double snapped_fraction = 0;              //!< of the template's skin vertices, on the target
  StageSeconds seconds;                     //!< per stage of the computation (write_target returns its own)
  //! Sum of `seconds`.
  double total_seconds() const;
};

//! The look of `cleaned` (clean_mesh of `mesh`, read from `path`; or `mesh` itself with identity
//! maps) as the file paints it — its textures and vertex colours, decoded for the detector's
//! renders. What the file names but cannot be used is appended to `problems`; never throws.
detect::DecodedLook surface_look_of(const Mesh& mesh, const std::string& path, const CleanResult& cleaned,
                                    std::vector<std::string>& problems);
//! What a detection's views showed, as PreparedTarget::detection_look names it.
std::string detection_look_name(const detect::LandmarkResult& detection, const render::SurfaceLook* look);

//! Reads and cleans `input.mesh` and takes its landmarks: from `input.landmarks`, else detected
//! with `params.backend` (`model` is needed for dlib) on the cleaned surface, painted with the
//! file's colours (TargetParams::paint_detection). Landmark triangle
//! ids refer to the file's triangles. Throws ParseError/IoError naming the file,
//! InvalidInputError (nothing left after cleaning, vertex-id landmarks out of range, no landmarks
//! and no detector), NoFaceError, RenderError.
PreparedTarget prepare_target(const TargetInput& input, const detect::DlibFaceModel* model, const TargetParams& params = {});

//! Fits the template onto a prepared target and transfers, measures and gates the result.
//! Detected landmarks pair with `tmpl.auto_landmarks` (when filled) and use
//! `params.fit_detected`; given ones pair with `tmpl.landmarks` and use `params.fit_given`.
//! Throws InvalidInputError (fewer than 4 landmark pairs) and what the fit throws.
TargetResult fit_prepared_target(const FaceTemplate& tmpl, PreparedTarget target, const TargetParams& params = {});

//! The figures the quality gate judges `r` by (r.review, set by fit_prepared_target): the fit's
//! own, what a viewer sees on the fitted neutral and the expressions params.visibility names
//! (transferred), how much of the visible skin the target covers and how well the fit lies on
//! what it covers, and the skin's stretch. With `drawn` (the neutral first, then expressions), the
//! visibility is taken from it instead of drawn again: fit_prepared_target passes what the
//! visible repair drew last, the neutral and all the expressions. Throws RenderError.
ReviewFigures review_figures(const FaceTemplate& tmpl, const TargetResult& r, const TargetParams& params = {},
                             const std::vector<ShapeVisibility>* drawn = nullptr);

//! prepare_target, then fit_prepared_target: one target's whole computation. Writes nothing.
//! Throws what those two throw.
TargetResult compute_target(const FaceTemplate& tmpl, const TargetInput& input, const detect::DlibFaceModel* model,
                            const TargetParams& params = {});

//! How to look at the fitted face (target frame): the template's frame from its landmarks (eyes
//! above mouth, subject's left to the viewer's right) carried by the fitted similarity, and the
//! fitted landmarks' centre with about one eye distance around it (radius 0 when unknown).
render::FaceView face_view(const FaceTemplate& tmpl, const TargetResult& r);

//! Template expression k's motion carried onto the fitted neutral (target frame and units), its
//! contacts (FaceTemplate::contacts) kept when r.keep_contacts. Preconditions: k <
//! tmpl.expressions.size() and tmpl.contacts found for these expressions (std::out_of_range
//! otherwise); `r` was fitted with this template.
Eigen::MatrixX3d transferred_motion(const FaceTemplate& tmpl, const TargetResult& r, std::size_t k);

//! The fitted neutral plus transferred_motion(tmpl, r, k).
Eigen::MatrixX3d transferred_expression(const FaceTemplate& tmpl, const TargetResult& r, std::size_t k);

}  // namespace fx::pipeline
