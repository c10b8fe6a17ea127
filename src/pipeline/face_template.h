// facexfer — a template: neutral mesh, expressions in its topology, skin mask and landmarks.
#pragma once

#include "core/landmarks.h"
#include "core/mesh.h"

#include <string>
#include <vector>

namespace fx::pipeline {

struct TemplateParams {
  bool load_expressions = true;
  //! Template landmarks: a file (vertex ids, JSON or .pp in the template's frame). Empty: the
  //! ICT layout's `../FaceXModel/vertex_indices.json` or `landmarks.json` in the template folder.
  std::string landmarks_file;
};

struct FaceTemplate {
  std::string dir;
  Mesh neutral;
  std::vector<std::string> expression_names;  //!< file stems, sorted
  std::vector<Mesh> expressions;              //!< same topology as `neutral`
  std::vector<char> skin;                     //!< per vertex: on the outer skin (what gets fitted)
  LandmarkSet landmarks;          //!< given (vertex ids / file): pair with manual target landmarks
  std::string landmarks_source;
  //! Detected on the template's skin like a target's (triangle ids refer to `neutral.F`): pair
  //! with automatic target landmarks, so the detector's systematic offsets on untextured renders
  //! (brows, eye and mouth contours) cancel out. Empty until detect_template_landmarks().
  LandmarkSet auto_landmarks;
};

//! Loads `dir/neutral.(obj|ply)` and `dir/expressions/*.(obj|ply)`. Every expression must have
//! the neutral's vertex count and faces: InvalidInputError naming the file otherwise. Throws
//! InvalidInputError when no template landmarks are found (pass landmarks_file).
FaceTemplate load_template(const std::string& dir, const TemplateParams& params = {});

}  // namespace fx::pipeline

#include "detect/landmark_backend.h"

namespace fx::pipeline {

//! Bump when the detector's results change, so cached template landmarks are recomputed.
inline constexpr const char* kTemplateLandmarksVersion = "facexfer-template-landmarks-1";

//! Fills `tmpl.auto_landmarks` by running the automatic detector on the template's skin (`model`
//! is needed for dlib). With a `cache_dir`, the result is kept there (`template-<hash>.json`, keyed by the neutral's bytes,
//! the skin, the backend and kTemplateLandmarksVersion) and read back on the next run instead of detecting
//! again (2–3 s saved per run). Returns true when it came from the cache. A cache that cannot be
//! written is not an error (the result is simply not kept).
bool detect_template_landmarks(FaceTemplate& tmpl, detect::LandmarkBackend backend, const detect::DlibFaceModel* model,
                               const std::string& cache_dir = "");

}  // namespace fx::pipeline
