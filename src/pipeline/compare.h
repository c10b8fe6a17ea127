// facexfer — automatic against manual landmarks: how far apart, and what it costs downstream.
#pragma once

#include "pipeline/fit_target.h"

#include <string>
#include <vector>

namespace fx::pipeline {

struct LandmarkDifference {
  std::string name;
  double distance = 0;     //!< target units
  double percent_iod = 0;  //!< % of the outer inter-ocular distance
  //! The automatic fit's refined point (FitTargetResult::fitted_landmarks) to the manual one,
  //! target units; −1 when the template has no such landmark.
  double fitted_distance = -1;
};

struct FitComparison {
  std::vector<LandmarkDifference> landmarks;  //!< names present in both sets, in the manual set's order
  double landmark_mean = 0;                   //!< target units
  double fitted_landmark_mean = 0;  //!< of the refined points, over the landmarks that have one
  double interocular = 0;  //!< outer inter-ocular distance (manual eye corners, else the fit's), target units
  double neutral_mean = 0, neutral_max = 0;   //!< between the two fitted neutrals, over all vertices
  double expressions_mean = 0, expressions_max = 0;  //!< over all vertices of all expressions
  int expressions = 0;
};

//! Compares the fit with automatic landmarks against the fit with manual ones (same target and
//! template; expressions transferred by each fit's own transfer).
FitComparison compare_fits(const FaceTemplate& tmpl, const FitTargetResult& automatic, const FitTargetResult& manual);

//! A picture of both landmark sets on one render of the cleaned `target` (automatic yellow,
//! manual red, each pair joined, labelled with its distance), written atomically as PNG.
void write_comparison_png(const FaceTemplate& tmpl, const Mesh& target, const FitTargetResult& automatic,
                          const FitTargetResult& manual, const FitComparison& c, const std::string& path,
                          double mm_per_unit = 0);

//! `dir/compare.json`: the comparison, with distances also in mm when `mm_per_unit` > 0.
void write_comparison(const FitComparison& c, const std::string& path, double mm_per_unit = 0);

}  // namespace fx::pipeline
