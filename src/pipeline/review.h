// facexfer — what a reviewer should look at: figures of a fitted target a viewer would see
// (inside-out skin in renders), judged over the skin the target covers, and the gate that turns
// them into flags with a region and a severity.
#pragma once

#include "core/geometry/closest_point.h"
#include "core/landmarks.h"
#include "render/camera.h"
#include "render/visible_inside_out.h"

#include <Eigen/Core>

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace fx::pipeline {

struct FaceTemplate;

//! Where on the face a figure is: each template triangle's region (face_regions).
enum class FaceRegion { Nostrils, Nose, Lips, Lids, Brows, Chin, Jaw, Rest, EarsSide };
inline constexpr int kFaceRegionCount = 9;
//! The names report.json uses, indexed by FaceRegion.
inline constexpr std::array<const char*, kFaceRegionCount> kFaceRegionNames = {
    "nostrils", "nose", "lips", "lids", "brows", "chin", "jaw", "rest", "ears_side"};
//! The regions a target must cover to be judged at all: what every face scan, mask or crop has.
//! Not the nostrils: a scanner sees a varying part of their skin (scan-dev covers 0.54–0.92).
inline constexpr std::array<FaceRegion, 4> kFaceCore = {FaceRegion::Nose, FaceRegion::Lips, FaceRegion::Lids,
                                                        FaceRegion::Brows};

//! Per triangle of the template's neutral, its FaceRegion as an int: the group of its nearest
//! given iBUG-68 landmark (nostrils 31–35, nose 27–30, lips 48–67, lids 36–47, brows 17–26,
//! chin 6–10, jaw 0–5 and 11–16) within `near_iod` inter-ocular distances (outer eye corners);
//! beyond it "rest" (cheeks, forehead); "ears_side" beyond `side_iod` of every landmark or
//! sideways beyond the jaw line's ends (ears, neck, the back of the head). As
//! ../shared/tools/score_visible.py groups its pixels, split finer. All "rest" when the landmarks
//! lack the outer eye corners or the jaw's ends.
std::vector<int> face_regions(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const LandmarkSet& landmarks,
                              double near_iod = 0.35, double side_iod = 0.6);

//! What the review needs of a template, found once when it is loaded (template_review), per
//! triangle of its neutral: its FaceRegion (face_regions of the given landmarks), whether it hides
//! what lies behind it in a picture (not a see-through shell or the lashes: triangle_looks' drawn)
//! and whether it is skin (all three corners).
struct TemplateReview {
  std::vector<int> regions;
  std::vector<char> opaque, skin;
};
TemplateReview template_review(const FaceTemplate& tmpl);

//! Inside-out skin a viewer sees on one shape (the neutral or an expression).
struct ShapeVisibility {
  std::string shape;                               //!< "neutral" or the expression's name
  double per_10k = 0;                              //!< inside-out skin pixels per 10,000 skin pixels
  long inside_out_pixels = 0, skin_pixels = 0;     //!< over all views
  std::array<long, kFaceRegionCount> by_region{};  //!< inside-out pixels per FaceRegion
  //! The region with the most inside-out pixels (Rest when there are none).
  FaceRegion worst_region() const;
};

struct VisibilityParams {
  //! The expressions drawn besides the neutral: one of each kind, and both sides of the mouth's
  //! (jaw open and to one side, the mouth to either side, closed, funnelled, pursed, smiling,
  //! stretched and rolled, both lids closed, the brows raised, a cheek puffed, the nose
  //! sneering). Drawing all 53 of ICT-FaceKit's costs about 4 s a target; how the set compares
  //! with all 53 on the dev heads is in docs/algorithms.md#the-review-gate. Names the template
  //! lacks are skipped; {"*"}: all.
  std::vector<std::string> expressions = {"mouthRight",  "mouthClose",  "jawOpen",       "jawLeft",        "mouthLeft",
                                          "mouthFunnel", "mouthPucker", "mouthSmile_L",  "mouthStretch_L", "mouthRollLower",
                                          "eyeBlink_L",  "eyeBlink_R",  "browInnerUp_L", "cheekPuff_L",    "noseSneer_L"};
  render::VisibleInsideOutParams views;
};

//! One shape's figures from a render::visible_inside_out over tmpl.review's regions.
ShapeVisibility shape_visibility(const std::string& name, const render::VisibleInsideOut& drawn);

//! Draws the fitted `neutral` and each of `shapes` (name, positions; template topology) as a
//! viewer would (render::visible_inside_out: the template's opaque groups, its skin scored, the
//! see-through shells and lashes left out) around `face`, and counts the inside-out skin.
//! Uses tmpl.review (load_template fills it). Throws RenderError.
std::vector<ShapeVisibility> measure_visibility(const FaceTemplate& tmpl,
                                                const std::vector<std::pair<std::string, const Eigen::MatrixX3d*>>& shapes,
                                                const render::FaceView& face, const VisibilityParams& params = {});

//! How much of the template's skin the target covers, and how well the fit lies on what it covers.
//! Hidden skin (the walls no scanner sees) is left out of every figure: it may rightly lie behind
//! the surface.
struct CoverageFigures {
  double coverage = 0;  //!< of the visible skin, covered (surface_coverage: the closest point inside the target)
  std::array<double, kFaceRegionCount> coverage_by_region{};  //!< per FaceRegion; 1 where it has no skin
  //! Over the covered skin: mean distance to the target (target units) and the share within
  //! `on_surface_iod` of it.
  double mean_distance = 0;
  double on_surface = 0;
  std::array<double, kFaceRegionCount> mean_distance_by_region{};  //!< over its covered skin
  //! Per vertex of V: 1 where visible skin has no target under it (beyond a mask's or a crop's
  //! border), else 0. The preview draws it as not fitted, not as far off.
  std::vector<char> uncovered;
};

//! Figures of the fitted skin `V` (template topology, target frame; by tmpl.review's regions) against the target's surface
//! (`target`, its index): a skin vertex counts when it is skin and not hidden; `interocular`
//! is the target's (target units). Vertices within `on_surface_iod` of the surface are on it; a
//! hole is covered where a vertex lies within `hole_reach_iod` of its rim (a scan's small holes,
//! where cameras saw nothing, are no missing part of the face; a nose cut away is).
CoverageFigures measure_coverage(const FaceTemplate& tmpl, const Eigen::MatrixX3d& V, const SurfaceIndex& target,
                                 double interocular, double on_surface_iod = 0.01, double hole_reach_iod = 0.05);

//! How much the fit stretched the template's skin: per skin triangle, the larger of its in-plane
//! stretch and compression (the singular values σ1 ≥ σ2 of the map from the template's triangle,
//! scaled by the fit's similarity, onto the fitted one: max(σ1, 1 / σ2)); per region the 90th
//! percentile over its skin triangles (at most 1000: a triangle collapsed). A person's face fitted onto another person's
//! stays within about 1.5; a fit that drags the mouth corners or swaps the eyes tears far beyond.
std::array<double, kFaceRegionCount> stretch_by_region(const FaceTemplate& tmpl, const Eigen::MatrixX3d& V, double scale);

//! How rough the fitted skin is against the template's own: the mean angle between the normals of
//! neighbouring skin triangles outside ears_side, on `V` over on the template's neutral. A fit that
//! follows a noisy scan's noise is rough; smoothing keeps a right fit near 1.
double roughness(const FaceTemplate& tmpl, const Eigen::MatrixX3d& V);

//! One reason to look at a target: the figure, where, how far over its limit.
struct ReviewFlag {
  std::string figure;  //!< e.g. "visible_inside_out", "coverage", "surface_distance"
  std::string where;   //!< a FaceRegion's name (and the shape, "lips on jawOpen"), or "" for the whole
  double value = 0;
  double limit = 0;
  //! How far over: value / limit for an upper limit, limit / value for a lower one (> 1; at most
  //! 1000, where the value is 0).
  double severity = 0;
  std::string text;  //!< one line for a person
};

//! All the figures the gate judges a fitted target by.
struct ReviewFigures {
  double landmark_residual_median_iod = 0;  //!< median landmark residual after the fit, IODs
  int folded_triangles = 0;                 //!< left after relaxation
  int inside_out_triangles = 0;             //!< skin lying on the target inside-out (reported, not gated alone)
  CoverageFigures coverage;
  std::array<double, kFaceRegionCount> stretch{};  //!< stretch_by_region
  double roughness = 1;                            //!< roughness
  std::vector<ShapeVisibility> visibility;         //!< the neutral first, then the expressions drawn
  double interocular = 0;                          //!< target units
};

//! When a fitted target is flagged for review: its outputs are written and it is listed, worst
//! first, for a person to look at. Distances are fractions of the target's outer inter-ocular
//! distance (IOD), so the gate does not depend on units. Each limit leaves a margin above the dev
//! heads that meet the scorers' bounds and below every defect of the labelled set
//! (docs/algorithms.md#the-review-gate has the measurements behind them).
struct QualityGate {
  //! Inside-out skin a viewer sees, per 10,000 skin pixels, on the neutral or any expression drawn
  //! (the template itself shows 0.0–0.2).
  double max_visible_inside_out_per_10k = 2.0;
  //! Landmarks the fit could not follow.
  double max_landmark_median_residual_iod = 0.05;
  //! The face core (kFaceCore) the target must cover, per region: less is a target that lacks part
  //! of the face (a nose cut away, no head at all).
  double min_core_coverage = 0.7;
  //! Over the covered skin: the mean distance to the target and the share lying on it.
  double max_mean_surface_distance_iod = 0.02;
  double min_on_surface = 0.8;
  //! 90th-percentile stretch (stretch_by_region) in any region but ears_side.
  double max_stretch = 2.0;
  //! The fitted skin's roughness against the template's.
  double max_roughness = 2.2;
  //! Folded triangles left after relaxation: a few single ones do not show (the visible figure
  //! judges what does); many are a fit that went wrong.
  int max_folded_triangles = 10;
};

//! The gate's flags for `figures`, worst first.
std::vector<ReviewFlag> review_flags(const ReviewFigures& figures, const QualityGate& gate = {});

//! Worst severity of `flags`, 0 when there are none.
double severity_of(const std::vector<ReviewFlag>& flags);

//! The flags' texts joined with "; ", worst first.
std::string flags_text(const std::vector<ReviewFlag>& flags);

}  // namespace fx::pipeline
