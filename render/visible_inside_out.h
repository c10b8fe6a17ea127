// facexfer — what a viewer sees of a mesh turned inside out: skin pixels, drawn from several views
// around a face, where the surface in front faces away from the viewer.
#pragma once

#include "render/camera.h"
#include "render/zbuffer.h"

#include <Eigen/Core>

#include <cmath>
#include <numbers>
#include <vector>

namespace fx::render {

//! A view around the face: yaw turns the camera towards the subject's left (+) or right (−),
//! pitch raises it below the face (+) or above it (−), both in degrees from straight in front.
struct ViewAngle {
  double yaw_deg = 0;
  double pitch_deg = 0;
};

struct VisibleInsideOutParams {
  //! The seven views of ../shared/tools/score_visible.py: in front, both sides, from below (where
  //! nostrils show), from above, from below-left and below-right.
  std::vector<ViewAngle> views = {{0, 0}, {35, 0}, {-35, 0}, {0, 30}, {0, -20}, {25, 25}, {-25, 25}};
  //! Orthographic images of this many pixels square, spanning `span` × FaceView::radius around its
  //! centre. 2.2 × 1.05 inter-ocular distances frame the face to the ears as score_visible.py
  //! does (2.2 × the face's half width), not the neck's open end below it; at 256 px a pixel is
  //! then about 0.9 mm on a person, and a nostril's wall pressed inside-out covers tens of them.
  int size = 256;
  double span = 2.2;
  //! A pixel is inside-out when its triangle's normal points more than this beyond 90° away from
  //! the viewer (degrees): grazing triangles seen edge-on are neither.
  double facing_tolerance_deg = 5;
  //! Also count the inside-out pixels per triangle (VisibleInsideOut::by_triangle).
  bool per_triangle = false;
  //! Keep each view's triangle ids (VisibleInsideOut::ids), as a later drawing's baseline.
  bool keep_ids = false;
};

struct VisibleInsideOut;

//! What to draw and what to count. V and F must outlive the call.
struct VisibleInsideOutInput {
  const Eigen::MatrixX3d* V = nullptr;
  const Eigen::MatrixX3i* F = nullptr;  //!< wound outward (counter-clockwise seen from outside)
  //! Per triangle: drawn, i.e. it hides what lies behind it (null: all). See-through shells are not.
  const std::vector<char>* opaque = nullptr;
  //! Per triangle: its pixels are counted (null: all drawn ones), e.g. the skin.
  const std::vector<char>* scored = nullptr;
  //! Per triangle: which region its pixels count in, 0 ≤ region < region_count, or −1 for none
  //! (null: no regions).
  const std::vector<int>* region = nullptr;
  int region_count = 0;
  //! The face's front: its direction (camera → face), image up, centre and radius (> 0).
  FaceView face;
  //! Optional, both or neither: a drawing (with VisibleInsideOutParams::keep_ids) of the same F
  //! with the same face and params, whose vertices stood where V's do except where `moved` (per
  //! vertex) is set; the others within half a pixel (kStillMargin) of where they stood. Only the
  //! 16 px tiles that a moved vertex's triangles cover now, or were in front in then, are drawn
  //! again, from the triangles that meet them: the result is the same as a whole drawing, for an
  //! expression that moves part of a face at a fraction of the cost.
  const VisibleInsideOut* baseline = nullptr;
  const std::vector<char>* moved = nullptr;
};

//! Pixels: how far a vertex a later drawing treats as still (not VisibleInsideOutInput::moved)
//! may stand from where it stood in the baseline.
constexpr double kStillMargin = 0.5;

struct VisibleInsideOut {
  long inside_out_pixels = 0;  //!< scored pixels whose surface faces away from the viewer, all views
  long scored_pixels = 0;      //!< scored pixels, all views
  //! inside_out_pixels by VisibleInsideOutInput::region (region_count entries).
  std::vector<long> inside_out_by_region;
  //! With VisibleInsideOutParams::per_triangle, per F row: its inside-out pixels; else empty.
  std::vector<int> by_triangle;
  //! With VisibleInsideOutParams::keep_ids, per view, per pixel (row by row from the top): the F
  //! row in front, −1 for none.
  std::vector<std::vector<int>> ids;
  //! With keep_ids, per view: which triangles meet each tile (what a later drawing against this
  //! one draws again where something moved).
  std::vector<TriangleTiles> tiles;
  //! inside_out_pixels per 10,000 scored pixels (0 when none is scored).
  double per_10k() const { return scored_pixels > 0 ? 1e4 * static_cast<double>(inside_out_pixels) / scored_pixels : 0; }
};

//! Draws the opaque triangles from each of params.views (orthographic triangle-id z-buffers, on
//! the CPU: a head's triangles cover a pixel or two each at this size, and OSMesa spent 15 times
//! as long setting them up) and counts, over the scored pixels, those whose front-most triangle faces away from the
//! viewer: the dark patches of a render with back faces shaded, such as a template's nostril walls
//! pressed inside-out onto a scan. Views are placed in the face's own frame, so every head is seen
//! from the same places on itself. Throws InvalidInputError when V or F is null, a per-triangle
//! vector has the wrong size, a region is out of range or the face radius is not positive.
VisibleInsideOut visible_inside_out(const VisibleInsideOutInput& in, const VisibleInsideOutParams& params = {});

//! The rule a pixel is inside-out by: its triangle's unit `normal` points more than
//! `tolerance_deg` beyond edge-on away from `to_viewer` (a unit vector towards the viewer). A zero
//! normal (a collapsed triangle) faces neither way.
inline bool faces_away(const Eigen::Vector3d& normal, const Eigen::Vector3d& to_viewer, double tolerance_deg) {
  return normal.dot(to_viewer) < -std::sin(tolerance_deg * std::numbers::pi / 180.0);
}

//! The orthographic camera of one view (as visible_inside_out places it), for pictures of the same.
Camera inside_out_camera(const FaceView& face, const ViewAngle& view, const VisibleInsideOutParams& params = {});

}  // namespace fx::render
