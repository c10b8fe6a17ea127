// facexfer — automatic against manual landmarks: how far apart, and what it costs downstream.
#pragma once

#include "pipeline/batch.h"
#include "pipeline/target.h"
#include "pipeline/target_outputs.h"

#include <string>
#include <vector>

namespace fx::pipeline {

struct LandmarkDifference {
  std::string name;
  //! From the automatic (detected) point to the manual one.
  double distance = 0;     //!< target units
  double percent_iod = 0;  //!< % of the outer inter-ocular distance
  //! The automatic fit's refined point (TargetResult::fitted_landmarks) to the manual one,
  //! target units; −1 when the template has no such landmark.
  double fitted_distance = -1;
};

struct FitComparison {
  std::vector<LandmarkDifference> landmarks;  //!< names present in both sets, in the manual set's order
  double landmark_mean = 0;                   //!< target units
  //! Mean fitted_distance over the landmarks that have one, target units.
  double fitted_landmark_mean = 0;  //!< of the refined points, over the landmarks that have one
  double interocular = 0;           //!< outer inter-ocular distance (manual eye corners, else the fit's), target units
  double neutral_mean = 0, neutral_max = 0;          //!< between the two fitted neutrals, over all vertices
  double expressions_mean = 0, expressions_max = 0;  //!< over all vertices of all expressions
  //! Template expressions compared.
  int expressions = 0;
};

//! Compares the fit with automatic landmarks against the fit with manual ones (same target and
//! template; expressions transferred by each fit's own transfer). Distances in target units.
//! Precondition: both results come from `tmpl` and the same target. Throws nothing.
FitComparison compare_fits(const FaceTemplate& tmpl, const TargetResult& automatic, const TargetResult& manual);

//! A picture of both landmark sets on one render of the cleaned target (automatic yellow, named
//! points labelled with their distance, in mm when `mm_per_unit` > 0, else in % IOD; manual red),
//! written atomically as PNG. Throws RenderError, IoError.
void write_comparison_png(const FaceTemplate& tmpl, const TargetResult& automatic, const TargetResult& manual,
                          const FitComparison& c, const std::string& path, double mm_per_unit = 0);

//! The comparison as JSON (compare.json), with distances also in mm when `mm_per_unit` > 0.
//! Written atomically; throws IoError.
void write_comparison(const FitComparison& c, const std::string& path, double mm_per_unit = 0);

struct CompareParams {
  //! Both fits' computation.
  TargetParams target;
  OutputParams output;     //!< of both fits' folders; `output.preview` also draws compare.png
  double mm_per_unit = 0;  //!< > 0: distances also in millimetres
};

//! Fits `t` twice — automatic landmarks into `out_dir/auto/`, `t.landmarks` (the manual ones)
//! into `out_dir/manual/` — and writes `out_dir/compare.json` (and compare.png). Throws
//! InvalidInputError when `t` has no manual landmark file, and what compute_target and
//! write_target throw (an existing foreign folder: IoError).
FitComparison compare_target(const FaceTemplate& tmpl, const BatchTarget& t, const detect::DlibFaceModel* model,
                             const std::string& out_dir, const CompareParams& params = {});

struct CompareRow {
  BatchTarget target;
  bool failed = false;
  std::string reason;  //!< why it failed
  //! Empty when failed.
  FitComparison comparison;
};

//! compare_target for every target into `out_dir/<name>/`; a target that fails is recorded with
//! its reason and the rest go on. Writes `out_dir/compare.csv` (one row per target, in mm when
//! known). Throws IoError when `out_dir` cannot be created or compare.csv written.
std::vector<CompareRow> compare_batch(const FaceTemplate& tmpl, const std::vector<BatchTarget>& targets,
                                      const detect::DlibFaceModel* model, const std::string& out_dir,
                                      const CompareParams& params = {});

}  // namespace fx::pipeline
