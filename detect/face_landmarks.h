// facexfer — automatic 3D facial landmarks: render, detect in 2D, back-project, fuse views.
#pragma once

#include "core/geometry/triangle_bvh.h"
#include "core/landmarks.h"
#include "detect/dlib_face_model.h"
#include "render/offscreen_renderer.h"

#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace fx::detect {

//! The mesh the orientation search renders instead of the one detected on (its views are colour
//! only; nothing is back-projected from them): the coarse mesh a subdivided one came from.
struct SearchMesh {
  const Eigen::MatrixX3d* V = nullptr;
  const Eigen::MatrixX3i* F = nullptr;
};

//! How a point seen in several views becomes one (LandmarkParams::fusion).
enum class Fusion {
  Median,  //!< geometric median of the surface points each view back-projects
  Rays,    //!< the point nearest to the views' rays, outlier rays dropped
};

struct LandmarkParams {
  int search_size = 256;  //!< px: candidate views of the orientation search
  //! Meshes with more triangles are searched on a vertex-clustered stand-in of about this many
  //! (shaded image only): the search's two dozen renders cost by triangle count, not by pixel.
  int search_proxy_triangles = 40000;
  int final_size = 512;  //!< px: the views that are fused
  //! Framing of the final views: the face sphere's radius in outer inter-ocular distances, and
  //! the fraction of the image height it fills (the face then spans about half the image, as in
  //! the photos dlib's detector was trained on).
  double face_radius_iod = 1.6;
  double face_fill = 0.95;
  //! The views fused, as (yaw, pitch) in degrees around the frontal one (0, 0), which comes first.
  //! Nine views measured no better than these five (docs/experiments.md, "Automatic landmarks on
  //! scans": "Several views, one consensus").
  std::vector<std::pair<double, double>> view_offsets_deg = {{0, 0}, {12, 0}, {-12, 0}, {0, 8}, {0, -8}};
  //! How the views' points become one: the point nearest to their rays (brows, nose, eyes, mouth)
  //! or the geometric median of their surface points. The two measure alike: the detector's
  //! error on these renders is the same from view to view, not noise that views average out.
  Fusion fusion = Fusion::Median;
  //! IOD: with Fusion::Rays, a view whose ray passes farther than this from the others' point is
  //! an outlier and left out.
  double ray_outlier_iod = 0.03;
  int frame_iterations = 2;  //!< frontal re-renders to settle the face frame
  //! Then turn the frame onto the face's plane of left–right mirror symmetry (ICP of the surface
  //! within `symmetry_radius_iod` of the face centre against its mirror image, mirror pairs
  //! within `symmetry_gate_iod`, `symmetry_rounds` rounds): the detector's eye axis moves with its
  //! points from view to view, the plane only with the surface (docs/experiments.md, "The
  //! symmetric face frame"). A plane more than `symmetry_max_turn_deg` away is not trusted.
  bool symmetric_frame = true;
  double symmetry_radius_iod = 1.0;  //!< in IOD
  double symmetry_gate_iod = 0.1;    //!< in IOD
  int symmetry_rounds = 10;
  double symmetry_max_turn_deg = 15;  //!< in degrees
  double min_score = 0.0;             //!< HOG score a view needs to count as a face
  //! A brow, nose, eye or mouth point (iBUG 17–67) back-projected more than this many times the
  //! points' spread (their median distance across the view from their centroid) behind their
  //! median depth is dropped from its view: its pixel shows the inside of the head through a
  //! scanner's hole, or an open eye or mouth socket. Such points tilted the face frame into the
  //! depth (docs/experiments.md, "Points seen through a scan's holes", has the spreads measured
  //! on the face and into openings).
  //! The jaw line (iBUG 0–16), drawn on the outline, is not tested. 0 or less turns it off.
  double hole_depth_spreads = 1.0;
  //! Paint the views after the orientation search with the surface's own look (a scan's texture
  //! or vertex colours) when detect_landmarks is given one; off: always the shaded geometry.
  bool paint = true;
  //! Points whose views disagree by more than this (in inter-ocular distances, median absolute
  //! deviation) are rejected instead of guessed.
  double max_spread_iod = 0.08;
  //! Degrees the frame built from eyes and mouth leans back with the face (its forward axis
  //! points above the head's; the default is the ICT mean face's lean, see
  //! docs/algorithms.md#measured-reasons-for-the-defaults). `face_frame` is reported turned back
  //! by this.
  double frame_pitch_deg = 16;
  bool refine_nose_tip = true;  //!< move the nose tip to the surface extremum along the face axis
  //! Degrees: the eye–mouth frame leans back with the face; the tip is the extremum along its
  //! forward axis tilted down by this much, chosen to point into the range where the template's
  //! tip lies (docs/algorithms.md#measured-reasons-for-the-defaults).
  double nose_axis_tilt_deg = 10;
  //! In IOD.
  double nose_search_iod = 0.15;  //!< search radius around dlib's tip
  //! In IOD.
  double nose_cap_iod = 0.01;  //!< height of the cap averaged at the top (all extrema)
  //! Redraw each eye on the rim of the opening into its socket — a depth pocket at least
  //! `opening_depth_iod` inter-ocular distances behind the lids — when one of plausible size lies
  //! within `corner_search` eye widths of dlib's eye.
  bool snap_eyes = true;
  //! A point that back-projects into an opening (deeper than `opening_depth_iod` behind the
  //! nearest surface within this many pixels) moves to that rim instead. 0 turns it off.
  int rim_radius_px = 4;
  //! IOD behind the nearest surface at which a depth pocket counts as an opening.
  double opening_depth_iod = 0.06;
  //! Neighbouring pocket pixels differ in depth by less than this fraction of the pocket depth.
  double pocket_smoothness = 0.25;
  //! An eye corner is where the pocket is still this fraction of its tallest height.
  double corner_height_fraction = 0.25;
  //! How far beyond dlib's eye the pocket is searched, in eye widths.
  double corner_search = 0.35;
  //! An opening's rim is a silhouette: across at least this share of the pocket's rim the depth
  //! jumps (by more than the pocket's smoothness step) to the lids in front. A scan's eye closed
  //! over by the eyeball also lies deep in its orbit, but its "pocket" only ends where the rising
  //! surface crosses the depth threshold, and snapping to that contour misplaces the corners
  //! (docs/experiments.md, "Eye points on scans", has the measured shares).
  double min_rim_jump_share = 0.5;
};

struct ViewRecord {
  Eigen::Vector3d view_direction = Eigen::Vector3d::Zero();  //!< camera → face
  //! Image up of the view.
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  double score = 0;    //!< HOG score, NaN when no face
  bool fused = false;  //!< contributed points to the fused landmarks
};

struct LandmarkResult {
  LandmarkSet landmarks;  //!< up to 68 points (named as ibug_name), in the mesh's frame and units
  //! Head frame in mesh coordinates: columns subject's left, up, out of the face (unit); for the
  //! ICT template it is close to its own X, Y, Z.
  Eigen::Matrix3d face_frame = Eigen::Matrix3d::Identity();
  //! Centre of the face sphere, mesh coordinates.
  Eigen::Vector3d face_center = Eigen::Vector3d::Zero();
  double interocular = 0;         //!< outer eye-corner distance, mesh units
  std::vector<ViewRecord> views;  //!< every view tried, in order
  int rejected = 0;               //!< points dropped (holes, disagreement)
  //! The jaw line (iBUG 0–16) of every fused view, as the rays through its pixels (mesh frame):
  //! points of the outline that camera saw, not fixed points of the surface.
  std::vector<OutlinePoint> outline;
  //! The fused views were painted with the surface's look (false: shaded geometry, also when the
  //! detector found no face in the painted views and fell back to it).
  bool painted = false;
  //! With `painted` and a texture: its v coordinate was turned (1 − v) because the detector
  //! trusted the face more that way — the file wrote v down the image.
  bool texture_v_flipped = false;
  render::Render frontal;  //!< the frontal face view (for overlays)
};

//! Finds the 68 iBUG landmarks on a mesh without any hint of its orientation or unit: searches
//! candidate views for the one dlib's face detector trusts most, settles the face frame from the
//! back-projected points, then fuses several views around the frontal one (per-point median;
//! confidence from their agreement). Render only the surface to fit (cleaned skin): hits on
//! inner pieces cannot happen and hits into holes are rejected. Points seen by too few views or
//! whose views disagree (max_spread_iod) are left out. Precondition: F indexes rows of V. `what`
//! names the mesh in errors. `look`, optional, is what the surface looks like (indexed like V and
//! F): the views after the orientation search are painted with it (LandmarkParams::paint), or
//! shaded when no face is found in them. `search`, optional, is what the orientation search
//! renders instead of the mesh (a coarse mesh this one was subdivided from). Throws NoFaceError
//! ("no face found in <what> after N views"), RenderError when rendering fails (or `look` does
//! not fit the mesh). `surface`, optional, is a hierarchy of exactly V and F the caller keeps
//! (built here when null).
LandmarkResult detect_landmarks(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const DlibFaceModel& model,
                                const LandmarkParams& params = {}, const std::string& what = "mesh",
                                const render::SurfaceLook* look = nullptr, const SearchMesh* search = nullptr,
                                const TriangleBvh* surface = nullptr);

//! Pixel positions (x right, y down) of the landmarks' 3D points through `camera`, one row per
//! point in set order.
Eigen::MatrixX2d project_landmarks(const LandmarkSet& set, const render::Camera& camera);

}  // namespace fx::detect
