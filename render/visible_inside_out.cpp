#include "render/visible_inside_out.h"

#include "core/errors.h"
#include "core/geometry/measures.h"
#include "render/offscreen_renderer.h"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <string>

namespace fx::render {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct FaceFrame {
  Eigen::Vector3d left, up, out;  // the subject's left, up, out of the face (right-handed)
};

FaceFrame frame_of(const FaceView& face) {
  FaceFrame f;
  f.out = -face.direction.normalized();
  f.up = (face.up - f.out * f.out.dot(face.up)).normalized();
  f.left = f.up.cross(f.out);
  return f;
}

void check(const VisibleInsideOutInput& in) {
  if (!in.V || !in.F) throw InvalidInputError("visible_inside_out: no mesh");
  const auto nf = static_cast<std::size_t>(in.F->rows());
  const auto sized = [nf](const std::vector<char>* v) { return !v || v->size() == nf; };
  if (!sized(in.opaque) || !sized(in.scored) || (in.region && in.region->size() != nf))
    throw InvalidInputError("visible_inside_out: a per-triangle list does not have one entry per triangle");
  if (in.region)
    for (int r : *in.region)
      if (r < -1 || r >= in.region_count)
        throw InvalidInputError("visible_inside_out: region " + std::to_string(r) + " out of range");
  if (!(in.face.radius > 0)) throw InvalidInputError("visible_inside_out: the face's radius must be positive");
}

}  // namespace

Camera inside_out_camera(const FaceView& face, const ViewAngle& view, const VisibleInsideOutParams& params) {
  // As score_visible.py turns its views: yaw about the face's up, then pitch about its left axis.
  const FaceFrame f = frame_of(face);
  const double y = view.yaw_deg * kDeg, p = view.pitch_deg * kDeg;
  const Eigen::Vector3d towards_viewer =
      std::sin(y) * std::cos(p) * f.left - std::sin(p) * f.up + std::cos(y) * std::cos(p) * f.out;
  const Eigen::Vector3d up = std::sin(y) * std::sin(p) * f.left + std::cos(p) * f.up + std::cos(y) * std::sin(p) * f.out;
  Camera c;
  c.orthographic = true;
  c.width = c.height = params.size;
  const double half = 0.5 * params.span * face.radius;
  c.ortho_height = 2 * half;
  c.target = face.center;
  c.eye = face.center + towards_viewer * 4 * half;
  c.up = up;
  // Everything of a head lies within a few face radii of its centre: nothing in front is clipped.
  c.near_plane = 0.01 * half;
  c.far_plane = 8 * half;
  return c;
}

VisibleInsideOut visible_inside_out(const VisibleInsideOutInput& in, const VisibleInsideOutParams& params) {
  check(in);
  const Eigen::MatrixX3d& V = *in.V;
  const Eigen::MatrixX3i& F = *in.F;
  std::vector<int> drawn;  // renderer triangle → F row
  drawn.reserve(static_cast<std::size_t>(F.rows()));
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    if (!in.opaque || (*in.opaque)[static_cast<std::size_t>(t)]) drawn.push_back(static_cast<int>(t));
  Eigen::MatrixX3i D(static_cast<Eigen::Index>(drawn.size()), 3);
  for (Eigen::Index i = 0; i < D.rows(); ++i) D.row(i) = F.row(drawn[static_cast<std::size_t>(i)]);
  const Eigen::MatrixX3d normal = face_normals(V, D);
  VisibleInsideOut out;
  out.inside_out_by_region.assign(static_cast<std::size_t>(std::max(in.region_count, 0)), 0);
  if (params.per_triangle) out.by_triangle.assign(static_cast<std::size_t>(F.rows()), 0);
  if (D.rows() == 0) return out;
  const OffscreenRenderer renderer(V, D);
  RenderParams ids;
  ids.shaded = false;
  ids.depth = false;
  for (const ViewAngle& view : params.views) {
    const Camera camera = inside_out_camera(in.face, view, params);
    const Eigen::Vector3d towards_viewer = (camera.eye - camera.target).normalized();
    const Render r = renderer.render(camera, ids);
    for (const int i : r.triangle) {
      if (i < 0) continue;
      const auto t = static_cast<std::size_t>(drawn[static_cast<std::size_t>(i)]);
      if (in.scored && !(*in.scored)[t]) continue;
      ++out.scored_pixels;
      if (!faces_away(normal.row(i).transpose(), towards_viewer, params.facing_tolerance_deg)) continue;
      ++out.inside_out_pixels;
      if (params.per_triangle) ++out.by_triangle[t];
      if (in.region && (*in.region)[t] >= 0) ++out.inside_out_by_region[static_cast<std::size_t>((*in.region)[t])];
    }
  }
  return out;
}

}  // namespace fx::render
