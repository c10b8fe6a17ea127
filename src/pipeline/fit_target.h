// facexfer — one target through the pipeline: read, clean, landmarks, fit, write.
#pragma once

#include "fit/fit_template.h"
#include "pipeline/face_template.h"

#include <string>

namespace fx::detect {
class DlibFaceModel;
}

namespace fx::pipeline {

struct TargetJob {
  std::string name;             //!< output sub-folder name
  std::string target;           //!< mesh file
  std::string landmarks;        //!< optional landmark file (JSON, .pp); empty: detect
  std::string out_dir;          //!< where neutral.obj, landmarks.json, report.json go
};

struct FitTargetParams {
  fit::FitParams fit;  //!< as given for manual landmarks; adjusted for detected ones (below)
  //! With detected landmarks: no landmark RBF (similarity only, then the dense steps) and no jaw
  //! line. The kernel and smoothing apply when `auto_landmark_rbf` is switched back on.
  bool auto_landmark_rbf = false;
  bool auto_ignore_brows = false;
  double auto_landmark_regularization_iod = 0.5;
  RbfKernel auto_landmark_kernel = RbfKernel::Gaussian;
  bool write_report = true;
};

struct FitTargetResult {
  fit::FitResult fit;
  std::string landmarks_source;  //!< "auto" or the file
  double seconds = 0;
};

//! Runs the pipeline for one target and writes `out_dir/neutral.obj` (template topology, vertex
//! order, faces, UVs, groups; target frame and units), `landmarks.json` and `report.json`
//! (atomically; the folder is created). `model` is needed only when the job has no landmarks.
FitTargetResult fit_target(const FaceTemplate& tmpl, const TargetJob& job, const detect::DlibFaceModel* model,
                           const FitTargetParams& params = {});

}  // namespace fx::pipeline
