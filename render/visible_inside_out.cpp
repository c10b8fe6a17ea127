#include "render/visible_inside_out.h"

#include "render/zbuffer.h"

#include "core/errors.h"
#include "core/geometry/measures.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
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

void check(const VisibleInsideOutInput& in, std::size_t nviews) {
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
  if (in.moved && in.moved->size() != static_cast<std::size_t>(in.V->rows()))
    throw InvalidInputError("visible_inside_out: the moved list does not have one entry per vertex");
  if (in.baseline && (in.baseline->ids.size() != nviews || in.baseline->tiles.size() != nviews))
    throw InvalidInputError("visible_inside_out: the baseline was not drawn with keep_ids from these views");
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
  check(in, params.views.size());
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
  // Per drawn triangle: counted (scored), and its F row; per view: whether it faces away.
  std::vector<char> counted(drawn.size());
  for (std::size_t i = 0; i < drawn.size(); ++i) counted[i] = !in.scored || (*in.scored)[static_cast<std::size_t>(drawn[i])];
  std::vector<char> away(drawn.size());
  // faces_away's rule, its sine taken once (per triangle it cost as much as the drawing's setup).
  const double away_below = -std::sin(params.facing_tolerance_deg * kDeg);
  // With a baseline drawing: the drawn triangles with a moved corner, and F rows → drawn index.
  const bool incremental = in.baseline && in.moved;
  std::vector<char> moving;
  std::vector<int> drawn_of(static_cast<std::size_t>(F.rows()), -1);
  if (incremental) {
    moving.resize(drawn.size());
    for (std::size_t i = 0; i < drawn.size(); ++i) {
      drawn_of[static_cast<std::size_t>(drawn[i])] = static_cast<int>(i);
      for (int k = 0; k < 3; ++k)
        moving[i] = moving[i] || (*in.moved)[static_cast<std::size_t>(D(static_cast<Eigen::Index>(i), k))];
    }
  }
  auto to_drawn = [&](std::vector<int> rows) {
    for (int& i : rows) i = i >= 0 ? drawn_of[static_cast<std::size_t>(i)] : -1;
    return rows;
  };
  auto to_rows = [&](std::vector<int> indices) {
    for (int& i : indices) i = i >= 0 ? drawn[static_cast<std::size_t>(i)] : -1;
    return indices;
  };
  std::vector<int> all_rows(drawn.size());
  if (params.keep_ids) std::iota(all_rows.begin(), all_rows.end(), 0);
  std::size_t view_index = 0;
  for (const ViewAngle& view : params.views) {
    const Camera camera = inside_out_camera(in.face, view, params);
    const Eigen::Vector3d towards_viewer = (camera.eye - camera.target).normalized();
    for (std::size_t i = 0; i < drawn.size(); ++i)
      away[i] = normal.row(static_cast<Eigen::Index>(i)).dot(towards_viewer) < away_below;
    const std::vector<ScreenVertex> P = project_vertices(V, camera);
    std::vector<int> seen;
    if (incremental) {
      TriangleTiles bins = in.baseline->tiles[view_index];
      bins.triangles = to_drawn(std::move(bins.triangles));
      seen = redraw_moving(P, D, camera, to_drawn(in.baseline->ids[view_index]), bins, moving);
    } else {
      seen = draw_zbuffer(P, D, camera).ids;
    }
    ++view_index;
    if (params.keep_ids) {
      out.ids.push_back(to_rows(seen));
      TriangleTiles& kept = out.tiles.emplace_back(bin_triangles(P, D, all_rows, kStillMargin, camera.width, camera.height));
      kept.triangles = to_rows(std::move(kept.triangles));
    }
    for (const int i : seen) {
      if (i < 0 || !counted[static_cast<std::size_t>(i)]) continue;
      ++out.scored_pixels;
      if (!away[static_cast<std::size_t>(i)]) continue;
      const auto t = static_cast<std::size_t>(drawn[static_cast<std::size_t>(i)]);
      ++out.inside_out_pixels;
      if (params.per_triangle) ++out.by_triangle[t];
      if (in.region && (*in.region)[t] >= 0) ++out.inside_out_by_region[static_cast<std::size_t>((*in.region)[t])];
    }
  }
  return out;
}

}  // namespace fx::render
