// facexfer — what the fit reads, its parameters and what it returns.
#pragma once

#include "core/deform/bilateral_smoothing.h"
#include "core/deform/close_lips.h"
#include "core/deform/project_to_surface.h"
#include "core/deform/rbf_warp.h"
#include "core/deform/relax_folds.h"
#include "core/deform/seat_lids.h"
#include "core/deform/similarity.h"
#include "core/deform/slide_on_surface.h"
#include "core/deform/tuck_behind_target.h"
#include "core/geometry/closest_point.h"
#include "core/landmarks.h"
#include "fit/outline_pairs.h"
#include "fit/refine_similarity.h"

#include <Eigen/Core>

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace fx::fit {

//! Which landmark pairs place the template (pair_landmarks, stage 1).
struct LandmarkPairParams {
  //! Detected iBUG jaw-line points (0–16) follow the 2D silhouette, not a fixed place on the
  //! skin: with automatic landmarks leave them out of the fit (they stay in landmarks.json).
  bool ignore_jaw_contour = false;
  //! Also leave out the brows (iBUG 17–26): on untextured renders the detector has little to
  //! see there and their place varies with the brow ridge.
  bool ignore_brows = false;
  //! Landmarks below this confidence (0..1, when known) are left out.
  double min_confidence = 0.0;
  //! Weigh each pair in the similarity by its confidences (the target's and the template's,
  //! when known: the detector's agreement between views), normalised to a mean of 1. Off: it
  //! measured no better (docs/experiments.md, "Automatic landmarks on scans"): views agree as
  //! well on a point dlib misplaces as on one it places well.
  bool confidence_weights = false;
};

//! Stage 1 (fit_similarity): the landmark similarity refined by ICP rounds. Lengths in
//! inter-ocular distances; the measurements behind the values are in docs/algorithms.md
//! (#measured-reasons-for-the-defaults) and docs/experiments.md.
struct SimilarityStageParams {
  //! Pair the target's outline points (FitInput::target_outline: the detected jaw line as rays)
  //! with the template's own silhouette seen from their cameras (pair_outline), anew in every
  //! ICP round, weighing together as much as the landmarks (landmark marching). Only points on
  //! the target's own outline count (outline_on_target); a point with no template silhouette
  //! vertex within `outline_gate_iod` of its ray is left out, one within `outline_dead_zone_iod`
  //! already lies on it as far as the detector can tell (dlib draws its jaw line a pixel or two
  //! off the outline it sees).
  bool outline = true;
  double outline_gate_iod = 0.05;
  double outline_dead_zone_iod = 0.02;
  //! ICP rounds at most: they end when a round moves the template's samples by less than
  //! `icp_tolerance_iod` on average (or a round finds fewer than 10 pairs).
  int icp_rounds = 10;
  double icp_tolerance_iod = 0.002;
  int icp_samples = 1500;  //!< template skin points used per round (and their mirror images)
  //! With FitInput::mirror: the samples come with their mirror images, and a round keeps a
  //! sample's pair only when its mirror image found one too; a target seen more on one side (a
  //! turned head's frontal scan, a hole, a crop) otherwise pulls the template towards that side.
  bool mirror_pairs = true;
};

//! Stage 2 (warps): the similarity-placed template warped onto the target, and the rest shape
//! the slide restores and folds are judged against. Lengths in inter-ocular distances; the
//! measurements behind the values are in docs/algorithms.md#measured-reasons-for-the-defaults.
struct WarpStageParams {
  //! Warp the template by an RBF through the landmark pairs (off for detected landmarks: their
  //! few millimetres of inconsistent noise bend the template more than they help).
  bool landmark_rbf = true;
  //! Its smoothing λ (with the Gaussian kernel used as it is: the kernel is dimensionless).
  //! Manual landmarks are near exact (small value); detected ones should only guide (≈ 0.5).
  double landmark_regularization_iod = 0.02;
  //! Linear (biharmonic, with affine part) extrapolates the face's displacements across the
  //! head; Gaussian (no affine part) keeps them local, leaving regions far from landmarks to the
  //! similarity and the dense warp.
  RbfKernel landmark_kernel = RbfKernel::Linear;
  double landmark_gaussian_width_iod = 0.8;  //!< the Gaussian kernel's width
  //! With fewer pairs than this (e.g. the 9 named points a person picks), a biharmonic warp
  //! extrapolates their small errors across the head: the local Gaussian kernel with
  //! `sparse_landmark_regularization` (dimensionless) instead.
  int sparse_landmark_count = 20;
  double sparse_landmark_regularization = 0.5;
  //! Coarse-to-fine dense RBF levels: centres per level (farthest-point samples of the skin).
  std::vector<int> rbf_levels = {100, 300, 1000};
  //! RBF fits per level, each re-pairing the centres (a level stops with fewer than 8 pairs).
  int iterations_per_level = 2;
  //! The dense pairs' gate, shrinking linearly from the first level to the last.
  double gate_first_iod = 0.25, gate_last_iod = 0.06;
  double dense_regularization_iod = 0.01;  //!< λ of the dense (linear-kernel) RBFs
  //! The rest shape: the template after the landmark warp only (true), or after the dense
  //! closest-point warp too (false). The dense warp's closest points carry tangential errors
  //! where the template meets the target at a slant; with exact landmarks the landmark warp has
  //! placed the template so that these are small, with detected ones (similarity only) it has
  //! not (docs/algorithms.md#the-rest-shape).
  bool rest_from_landmark_warp = false;
  //! With rest_from_landmark_warp: that rest placed by the similarity that best maps it onto the
  //! densely warped template (Umeyama over the skin that pulled the warp): the ICP's scale drifts
  //! where the target covers only part of the skin, and the slide restores the rest's spacing.
  bool place_rest_on_dense_warp = true;
};

//! Stage 3 (find_absent_parts): a hidden part (FitInput::hidden) is present on the target when at
//! least `presence` of its sampled vertices, on the densely warped template, find a target point
//! within `gate_iod` whose normal agrees with theirs (within 60°) and whose exposure
//! (core/geometry/exposure.h) exceeds the template's own there (FitInput::hidden_skin_exposure)
//! by at most `exposure_margin`: a cavity like the template's, not a surface closing over one (a
//! scan's, over a nostril or between the lips, faces another way than the walls behind it).
//! docs/algorithms.md#measured-reasons-for-the-defaults has the measurements behind the values.
struct AbsentPartParams {
  double presence = 0.25;
  double gate_iod = 0.03;
  double exposure_margin = 0.25;
  //! Parts of fewer vertices are not tested (a few samples cannot tell a cavity from a surface
  //! closing over it): like an absent part they keep the template's shape, hanging from the
  //! fitted skin around them (FitResult::untested_parts).
  int min_tested = 16;
};

//! Stage 4 (project_skin): skin vertices onto the target, lengths in inter-ocular distances.
struct ProjectionStageParams {
  double gate_iod = 0.1;  //!< farthest a skin vertex may be snapped
  ProjectionMode mode = ProjectionMode::ClosestPoint;
  double min_normal_dot = 0.5;  //!< ProjectionParams::min_normal_dot
  bool reject_border = true;    //!< ProjectionParams::reject_border
  //! project_to_surface's parameters for a target of inter-ocular distance `iod`.
  ProjectionParams in_target_units(double iod) const;
};

//! Stage 6 (close_target_lips): where the target's lips are one surface (its inner lips judged
//! absent: a scan), the template's lips closed on it (close_lips) through FitInput::inner_lip,
//! after the slide and before the relaxation; otherwise the absent inner lips keep the template's
//! parted shape and the fitted lips stand open over the scan's closed ones. Lengths in
//! inter-ocular distances.
struct LipStageParams {
  bool enabled = true;
  double depth_iod = 0.01;  //!< how far behind the target's surface the contact lines meet
  //! The lips close only where the target's surface passes this close to the midpoint of the
  //! fitted contact lines: a closed mouth's lies on it, a mouth open by a jaw's drop leaves it
  //! a tenth of an IOD or more in the air (docs/experiments.md, "Lips closed on a scan").
  double seam_gate_iod = 0.05;
  int rings = 2;         //!< LipClosureParams::rings
  int absent_reach = 3;  //!< LipClosureParams::absent_reach
  LipClosureParams in_target_units(double iod) const;
};

//! Stage 7 (seat_target_lids): where the target's eyes are closed over (a scan: the surface seen
//! through the lid margin lies near it and fits a sphere, where an open socket lies deep), the
//! template's lid margins (FitInput::lid_margins) seated in the crease where the target's lids
//! rise from it, its eyeballs put on it (seat_lids). Lengths in inter-ocular distances.
struct LidStageParams {
  bool enabled = true;
  //! The closed-over eye's surface: how far behind the loop it may lie on average, and the
  //! sphere it must fit (an eyeball is about 12 mm in radius: 0.13 IOD; docs/experiments.md,
  //! "Lids seated on a scan").
  double max_recess_iod = 0.1, min_radius_iod = 0.05, max_rms_iod = 0.01;
  //! How far the lid stands in front of the sphere where the crease is, and the walk's step.
  double rise_iod = 0.005, step_iod = 0.004;
  double ray_start_iod = 0.2;     //!< rays start this far in front of the margin
  int rings = 4;                  //!< LidSeatParams::rings
  double corner_sector_deg = 45;  //!< LidSeatParams::corner_sector_deg
  LidSeatParams in_target_units(double iod) const;
};

//! Stage 10 (tuck_cycles): every fitted triangle lying on the target inside-out goes behind it
//! (tuck_behind_target), what that folded is relaxed with the tucked vertices off the target, up
//! to `cycles` times, each cycle's changes kept piece by connected piece only where they leave
//! fewer faults (docs/experiments.md, "The tuck decided piece by piece"). Lengths in
//! inter-ocular distances.
struct TuckStageParams {
  bool enabled = true;
  int cycles = 6;
  double on_surface_iod = 0.01;   //!< TuckParams::on_surface: what counts as lying on the target
  double other_layer_iod = 0.01;  //!< TuckParams::other_layer
  double margin_iod = 0.01;       //!< TuckParams::margin: how far behind the surface tucked vertices go
  int rounds = 4;                 //!< TuckParams::rounds
  TuckParams in_target_units(double iod) const;
};

//! The fit's parameters, one struct per stage in the stages' order (fit/README.md); lengths in
//! the target's inter-ocular distances throughout.
struct FitParams {
  LandmarkPairParams landmark_pairs;  //!< which landmark pairs place the template
  SimilarityStageParams similarity;   //!< 1. the similarity
  WarpStageParams warps;              //!< 2. the landmark and dense RBF warps, the rest shape
  AbsentPartParams absent_parts;      //!< 3. the template's hidden parts the target lacks
  ProjectionStageParams projection;   //!< 4. the skin projected onto the target
  //! 5. Slide the snapped skin along the target until its displacement from the rest shape is
  //! smoothest (slide_on_surface): undoes the bunching of closest-point projection.
  bool slide = true;
  SlideParams slide_params;  //!< the slide's rounds and solver
  LipStageParams lips;       //!< 6. the lips closed where the target's are one surface
  LidStageParams lids;       //!< 7. the lids seated where the target's eyes are closed over
  //! 8. Relax folds (relax_folds) after the slide, and again after smoothing.
  bool relax = true;
  RelaxParams relax_params;  //!< the relaxation's rounds and solves
  //! 9. Bilateral normal smoothing, with re-projection onto the target.
  bool smooth = true;
  BilateralParams smoothing;  //!< the smoothing's widths and rounds
  TuckStageParams tuck;       //!< 10. skin lying on the target inside-out tucked behind it
  //! 11. FitResult::inside_out counts triangles with every corner within this many IODs of the
  //! target (0.5 mm at a typical 90 mm between the outer eye corners, as score_foreign.py does).
  double inside_out_on_surface_iod = 0.0055;
};

//! What the fit reads (not owned; every pointer must be set).
struct FitInput {
  const Eigen::MatrixX3d* template_V = nullptr;  //!< template neutral, #V by 3
  const Eigen::MatrixX3i* template_F = nullptr;  //!< its triangles
  const std::vector<char>* skin = nullptr;       //!< #V: vertices that lie on the outer skin
  //! Template frame; triangle and barycentric (on template_F) let them be read off the fit.
  const LandmarkSet* template_landmarks = nullptr;
  const Eigen::MatrixX3d* target_V = nullptr;  //!< target surface (cleaned)
  //! Its triangles (indexing target_V).
  const Eigen::MatrixX3i* target_F = nullptr;
  //! Target frame; paired with the template's by name.
  const LandmarkSet* target_landmarks = nullptr;
  //! #V, optional: skin vertices no camera sees on the template (nostril walls, inner lips, the
  //! lids' inner margins), which a target may lack — a scan closes them over. Each connected part
  //! of them is fitted to the target only if the target has its counterpart there (FitParams::
  //! part_presence); otherwise it keeps its own shape behind the target's surface.
  const std::vector<char>* hidden = nullptr;
  //! #V, optional with `hidden`: each hidden vertex's exposure (core/geometry/exposure.h) on the
  //! template's skin alone — what a target that has the part shows there (FitParams::
  //! part_exposure_margin). Without it, 0 is assumed.
  const std::vector<double>* hidden_skin_exposure = nullptr;
  //! #V, optional with `hidden`: skin around the hidden parts that is a little more exposed (the
  //! entrances of nostrils and mouth). Where a part is absent, the fringe joined to it is treated
  //! as absent too: a scanner sees only the first millimetres into a nostril, and its shallow
  //! surface there is no place for the template's wall.
  const std::vector<char>* hidden_fringe = nullptr;
  //! Optional: 8 template vertices on the lips' contact line, iBUG 60–67 order (the inner mouth
  //! contour: right corner, three upper, left corner, three lower), for FitParams::lips.
  const std::vector<int>* inner_lip = nullptr;
  //! Optional: per eye, 6 template vertices on the lid margin, iBUG 36–41 / 42–47 order (outer
  //! corner, two upper, inner corner, two lower), for FitParams::lids.
  const std::vector<std::array<int, 6>>* lid_margins = nullptr;
  //! Optional: the target's outline points (the detector's jaw line, as each view's rays), target
  //! frame, for SimilarityStageParams::outline.
  const std::vector<OutlinePoint>* target_outline = nullptr;
  //! Optional, #V: each template vertex's mirror image across the template's plane of left–right
  //! symmetry, −1 where it has none (mirror_partners), for SimilarityStageParams::mirror_pairs.
  const std::vector<int>* mirror = nullptr;
  //! Optional: a spatial index of exactly target_V and target_F the caller keeps (built here
  //! when null).
  const SurfaceIndex* target_index = nullptr;
};

struct StageTime {
  //! "similarity", "rbf_landmarks", … "measures" (fit/README.md lists them).
  std::string stage;
  //! Wall time of the stage.
  double seconds = 0;
};

struct FitResult {
  Eigen::MatrixX3d V;     //!< template topology, target frame and units
  Similarity similarity;  //!< template → target
  //! The rest shape's placement (FitParams::place_rest_on_dense_warp): the template → target
  //! similarity the rest shape has (with the landmark RBF on, the one applied around its
  //! warp), `similarity` where it was not re-placed.
  Similarity rest_similarity;
  //! The robust landmark-only refinement, before ICP.
  SimilarityFitResult similarity_fit;
  //! Per landmark pair: distance of the template's landmark on the fit (or, without a template
  //! triangle, moved by the similarity) to the target's, target units.
  std::vector<std::pair<std::string, double>> landmark_residuals;  //!< after the fit, target units
  //! Pairs used (after the jaw, brow and confidence filters).
  int landmark_pairs = 0;
  //! The target's outline points (FitInput::target_outline), those of them on its own outline
  //! (outline_on_target: not on a crop's or a mask's border), those paired with the template's
  //! silhouette in the last ICP round, and the paired vertices' mean distance from their rays
  //! after it (target units; 0 when none was paired).
  int outline_points = 0, outline_usable = 0, outline_pairs = 0;
  double outline_residual = 0;
  int similarity_icp_rounds = 0;  //!< ICP rounds run (they end on convergence)
  int snapped = 0;                //!< skin vertices on the target
  //! Hidden template parts (FitInput::hidden) the target has no counterpart of, and their skin
  //! vertices: not snapped, rebuilt in the template's shape behind the target's surface.
  int absent_parts = 0, absent_vertices = 0;
  //! Hidden parts too small to test (FitParams::min_tested_part) and their vertices: fitted like
  //! absent parts, not counted among them.
  int untested_parts = 0, untested_vertices = 0;
  std::vector<char> absent;   //!< #V: vertices of absent and untested parts and of absent parts' fringes
  int unsnapped = 0;          //!< skin vertices that followed the warp (no trustworthy target)
  bool lips_closed = false;   //!< FitParams::lips closed the lips on the target
  int lids_seated = 0;        //!< eyes whose lid margins FitParams::lids seated in the target's crease
  std::vector<EyeSeat> eyes;  //!< per FitInput::lid_margins entry, when seat_lids ran
  //! Dirichlet energy of the skin's displacement from the rest shape (the warped template) before
  //! and after the slide (squared target units; 0 when the slide is off).
  double slide_energy_before = 0, slide_energy_after = 0;
  int slide_rounds = 0;
  //! Skin triangles turned over or collapsed against the rest shape's normals, before the
  //! relaxation and at the end.
  int folded_before_relax = 0;
  int folded_after = 0;
  //! Skin triangles lying on the target inside-out (inside_out_on_target: every corner within
  //! `inside_out_on_surface_iod`, facing against it) before the tuck and at the end, and the
  //! vertices the tuck moved behind the target's surface.
  int inside_out_before_tuck = 0, inside_out = 0, tucked = 0;
  double mean_distance = 0;  //!< skin vertices to the target surface, target units
  Eigen::VectorXd distance;  //!< per vertex: that distance for skin vertices, NaN for the rest
  //! Largest of those distances, target units.
  double max_distance = 0;
  //! Target units: the template's outer eye corners (iBUG 36 and 45) scaled by the similarity,
  //! or a stand-in from the landmarks' spread when the template lacks them.
  double interocular = 0;  //!< target units (scaled template landmarks 36–45)
  //! Per stage, in order.
  std::vector<StageTime> timings;
};

}  // namespace fx::fit
