// facexfer — landmarks of one target: detected on renders, then refined by fitting the template.
#pragma once

#include "detect/face_landmarks.h"
#include "pipeline/target.h"

#include <string>

namespace fx::pipeline {

struct TargetLandmarksParams {
  bool clean = true;           //!< detect on the cleaned surface (false: the mesh as it is)
  TargetParams fit;            //!< the refining fit; its backend detects
  std::string reference_file;  //!< optional landmarks to read alongside (JSON, .pp, vertex ids)
};

struct TargetLandmarks {
  //! What to report: the template's own landmarks where the fit put them (`refined`; triangle
  //! ids cleared, they referred to the template), else the detector's points. Mesh frame.
  LandmarkSet landmarks;
  //! True when `landmarks` come from the fit.
  bool refined = false;
  detect::LandmarkResult detection;          //!< the detector's own result: views, frontal render, rejections
  LandmarkSet reference;                     //!< params.reference_file, read against the mesh
  std::string detection_look;                //!< what the detector's views showed (PreparedTarget::detection_look)
  std::vector<std::string> colour_problems;  //!< PreparedTarget::colour_problems
};

//! Reads `mesh_path`, cleans it (unless !params.clean), detects its landmarks with
//! `params.fit.backend` and, when `tmpl` is given (with its automatic landmarks detected),
//! refines them: fits the template with them and reads the template's landmarks off the fit
//! (more accurate than the detector's own; docs/accuracy.md). The mesh is read and cleaned once.
//! `model` is needed for the dlib backend. Throws what prepare_target and fit_prepared_target
//! throw.
TargetLandmarks detect_target_landmarks(const std::string& mesh_path, const FaceTemplate* tmpl,
                                        const detect::DlibFaceModel* model, const TargetLandmarksParams& params = {});

//! The detector's frontal render with the landmarks drawn (named ones yellow and labelled, the
//! others green) and the reference points in red, written atomically as PNG. Throws IoError,
//! InvalidInputError when the detection has no frontal colour render.
void write_landmark_overlay(const TargetLandmarks& t, const std::string& path);

}  // namespace fx::pipeline
