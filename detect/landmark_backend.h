// facexfer — choosing the automatic landmark backend.
#pragma once

#include "detect/face_landmarks.h"

#include <optional>
#include <string>

namespace fx::detect {

class DlibFaceModel;

enum class LandmarkBackend {
  Dlib,       //!< dlib's 68-point model on renders (default: the more accurate; docs/accuracy.md)
  Geometric,  //!< no learned landmark model: 9 named points from the renders' depth
};

//! The backends' names on the command line and in cache keys.
struct LandmarkBackendName {
  const char* name;
  LandmarkBackend backend;
};
inline constexpr LandmarkBackendName kLandmarkBackendNames[] = {{"dlib", LandmarkBackend::Dlib},
                                                                {"geometric", LandmarkBackend::Geometric}};

//! The backend's name in kLandmarkBackendNames ("unknown" for a value not listed).
const char* to_string(LandmarkBackend b);
//! A name of kLandmarkBackendNames; nullopt otherwise.
std::optional<LandmarkBackend> parse_landmark_backend(const std::string& name);

struct BackendParams {
  //! Meshes with more triangles are detected on a vertex-clustered stand-in of about this many
  //! (a pixel of a 512 px view then still covers several of its triangles) and every point is
  //! moved to the closest point of the mesh itself.
  int max_triangles = 400000;
  //! Meshes with fewer triangles (a low-resolution scan, a mask) are detected on their Loop
  //! subdivision, one to three levels until they reach it (the orientation search on the mesh as
  //! it is), and every point is moved to the closest point of the mesh itself: rendered as they
  //! are, their facets and polygonal outline are not what dlib's detector learned faces from
  //! (docs/experiments.md, "Automatic landmarks on scans": "Low-resolution scans"). Where no face
  //! is found on the subdivision, the mesh as it is is tried.
  int min_triangles = 12000;
};

//! Runs the chosen backend (default parameters) on the mesh (V, F; F indexes rows of V) and
//! returns its result in the mesh's frame and units. `model` is needed for Dlib
//! (InvalidInputError without it); `what` names the mesh in errors. `look`, optional, paints the
//! dlib backend's views (detect_landmarks), carried onto a coarse mesh's subdivision; the
//! geometric backend reads only depth, and a dense mesh detected on its stand-in is drawn shaded. Throws what the backend
//! throws (NoFaceError, RenderError, IoError for a missing cascade).
LandmarkResult detect_landmarks_with(LandmarkBackend backend, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                     const DlibFaceModel* model, const std::string& what, const BackendParams& params = {},
                                     const render::SurfaceLook* look = nullptr, const TriangleBvh* surface = nullptr);

}  // namespace fx::detect
