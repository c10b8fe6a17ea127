// facexfer — landmarks without a learned landmark model: OpenCV's Haar face detector finds the
// face and its orientation, then the depth of the renders gives the points (the nose tip is the
// nearest point, the eyes are sockets, the mouth is a crease, the chin ends the face's midline).
// No iBUG 300-W data is involved, so there is no restriction on commercial use.
#pragma once

#include "core/config.h"
#include "detect/face_landmarks.h"

#include <Eigen/Core>

#include <string>

namespace fx::detect {

//! OpenCV's Haar frontal-face cascade (Debian opencv-data; Intel's BSD-licensed training) by
//! default (the FACEXFER_FACE_CASCADE cache variable).
inline constexpr const char* kDefaultFaceCascade = config::kFaceCascade;

struct GeometricParams {
  //! Path of the Haar cascade XML file.
  std::string cascade = kDefaultFaceCascade;
  int search_size = 256;  //!< px: candidate views of the orientation search
  //! Meshes with more triangles are searched on a vertex-clustered stand-in of about this many.
  int search_proxy_triangles = 40000;
  int final_size = 512;  //!< px: the frontal views the points are read from
  int refinements = 2;   //!< frontal re-renders, each framed by the previous points
};

//! The 9 named points (right/left eye outer/inner, nose tip, subnasale, right/left mouth corner,
//! chin) on any mesh without a hint of its orientation or unit, from renders of it alone; the
//! result is in the mesh's frame and units (no confidences; a point that misses the surface is
//! left out and counted in `rejected`). `search`, optional, is what the orientation search renders
//! instead of the mesh (detect_landmarks). Precondition: F indexes rows of V.
//! Throws NoFaceError ("no face found in <what> …": no view scores, no eye sockets, points
//! missing the surface), IoError when the cascade file is missing or unreadable, RenderError.
LandmarkResult detect_landmarks_geometric(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                          const GeometricParams& params = {}, const std::string& what = "mesh",
                                          const SearchMesh* search = nullptr);

}  // namespace fx::detect
