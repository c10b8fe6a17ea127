// facexfer — image and surface helpers shared by the landmark backends (internal to detect/).
#pragma once

#include "detect/dlib_face_model.h"
#include "detect/face_landmarks.h"
#include "render/offscreen_renderer.h"

#include <Eigen/Core>

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fx::detect::internal {

//! Outer eye corners lie about this many times as far apart as the eye (or socket) centres.
inline constexpr double kOuterPerCentreEyeDistance = 1.45;

//! A point at the edge of an opening (eye corner, lip) may land a pixel inside it and
//! back-project into the socket behind: moves it to the nearest pixel within `radius` px whose
//! depth is within `step` of the nearest surface there (the rim).
Eigen::Vector2d onto_rim(const render::Render& r, const Eigen::Vector2d& p, int radius, double step);

//! Directions on the unit sphere: the 6 axes, then (unless `axes_only`) 12 edge and 8 corner
//! diagonals.
std::vector<Eigen::Vector3d> search_directions(bool axes_only);
//! `count` image-up vectors evenly around `dir`.
std::vector<Eigen::Vector3d> up_vectors(const Eigen::Vector3d& dir, int count);

//! How sure a 2D face detector is that a render shows a face (higher is surer); nullopt: no face.
using ViewScore = std::function<std::optional<double>(const render::Render&)>;

//! A mesh to detect a face on: its renderer and bounding sphere, and, when it has more than
//! `search_triangles`, a vertex-clustered stand-in for the orientation search (whose views are
//! colour only and cost per triangle).
struct DetectionScene {
  //! With `search`, the orientation search renders that mesh (clustered when it has more than
  //! `search_triangles`) instead.
  DetectionScene(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int search_triangles,
                 const SearchMesh* search = nullptr);
  render::OffscreenRenderer renderer;
  Eigen::Vector3d center;  //!< of the bounding box
  double radius;           //!< half the bounding box's diagonal (mesh units, > 0)
  std::unique_ptr<render::OffscreenRenderer> stand_in;
  //! What the mesh's surface looks like (a scan's texture) in the views after the search; null:
  //! shaded geometry. Not owned.
  const render::SurfaceLook* look = nullptr;
  //! Render options of those views: painted by `look` when there is one.
  render::RenderParams painted() const { return {.look = look}; }

  //! The orientation search: renders (colour only, `size` px, framing the bounding sphere) from
  //! the 6 axis directions with 4 image-up vectors each and, when no view scores, from all 26
  //! directions with 8 (those not tried yet); then, with `refine`, turns the best view by up to
  //! 45° of yaw and 30° of pitch while that scores higher (for a score that peaks at the frontal
  //! view, as dlib's does). Appends every view to `views` and returns the best-scoring one (the
  //! first of equals). Throws NoFaceError ("no face found in <what> after N views") when none
  //! scores.
  ViewRecord search(int size, const ViewScore& score, const std::string& what, std::vector<ViewRecord>& views,
                    bool refine) const;
  //! A colour + id render of the mesh itself from `view`, framing the bounding sphere (painted).
  render::Render view(const ViewRecord& view, int size) const;
};

//! Geometric median (Weiszfeld), started from the component-wise median.
Eigen::Vector3d geometric_median(const std::vector<Eigen::Vector3d>& pts);

//! Redraws one eye's six iBUG points (corners `a`, `b`, upper `up1`, `up2`, lower `lo1`, `lo2`)
//! on the rim of the opening into its socket, when a depth pocket of plausible size lies near
//! them (see face_geometry.cpp).
void snap_eye_to_opening(const render::Render& r, FaceDetection2D& d, std::array<int, 6> ids, double depth_step,
                         const LandmarkParams& params);

}  // namespace fx::detect::internal
