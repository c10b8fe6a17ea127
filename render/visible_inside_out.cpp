#include "render/visible_inside_out.h"

#include "core/errors.h"
#include "core/geometry/measures.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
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

// The front-most of triangles `D` (rows of F) per pixel of an orthographic camera: a z-buffer of
// triangle ids (index into D, −1 for none), as the renderer's id image but on the CPU. At 256 px
// a head's 50k triangles cover one or two pixels each, so setting each up costs more than filling
// it: OSMesa's llvmpipe took 15 ms a view for this, the loop below about 1. Pixel centres at
// (i + 0.5, j + 0.5); a pixel is a triangle's when its centre lies inside or on an edge.
// With `baseline` (the ids of a drawing of D from this camera) and `moving` (per row of D: a
// corner moved since), only the box around what a moving triangle covers now or covered then is
// drawn again; everywhere else the front-most triangle is the baseline's, as no triangle there
// changed. The result is the same as a whole drawing.
std::vector<int> triangle_ids(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& D, const Camera& camera,
                              const std::vector<int>* baseline = nullptr, const std::vector<char>* moving = nullptr) {
  const int w = camera.width, h = camera.height;
  const Eigen::Matrix3d a = camera.axes();
  const double top = camera.ortho_height / 2, right = top * w / h;
  struct Projected {
    double x, y, z;  // pixel x, pixel y (down), depth along the view
  };
  std::vector<Projected> P(static_cast<std::size_t>(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d c = a.transpose() * (V.row(v).transpose() - camera.eye);
    P[static_cast<std::size_t>(v)] = {(c.x() / right + 1) * 0.5 * w, (1 - c.y() / top) * 0.5 * h, c.z()};
  }
  // The pixels drawn: all, or with a baseline the box around the moving triangles.
  int left = 0, top_row = 0, right_col = w - 1, bottom = h - 1;
  std::vector<int> ids(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), -1);
  if (baseline && moving) {
    ids = *baseline;
    left = w, top_row = h, right_col = -1, bottom = -1;
    auto take = [&](int x0, int x1, int y0, int y1) {
      left = std::min(left, std::max(0, x0)), right_col = std::max(right_col, std::min(w - 1, x1));
      top_row = std::min(top_row, std::max(0, y0)), bottom = std::max(bottom, std::min(h - 1, y1));
    };
    for (std::size_t i = 0; i < ids.size(); ++i)
      if (ids[i] >= 0 && (*moving)[static_cast<std::size_t>(ids[i])]) {
        const int x = static_cast<int>(i % static_cast<std::size_t>(w)),
                  y = static_cast<int>(i / static_cast<std::size_t>(w));
        take(x, x, y, y);
      }
    for (Eigen::Index t = 0; t < D.rows(); ++t) {
      if (!(*moving)[static_cast<std::size_t>(t)]) continue;
      const Projected& p0 = P[static_cast<std::size_t>(D(t, 0))];
      const Projected& p1 = P[static_cast<std::size_t>(D(t, 1))];
      const Projected& p2 = P[static_cast<std::size_t>(D(t, 2))];
      take(static_cast<int>(std::floor(std::min(p0.x, std::min(p1.x, p2.x)))),
           static_cast<int>(std::ceil(std::max(p0.x, std::max(p1.x, p2.x)))),
           static_cast<int>(std::floor(std::min(p0.y, std::min(p1.y, p2.y)))),
           static_cast<int>(std::ceil(std::max(p0.y, std::max(p1.y, p2.y)))));
    }
    if (left > right_col || top_row > bottom) return ids;  // nothing moved in view
    for (int y = top_row; y <= bottom; ++y)
      std::fill_n(ids.begin() + static_cast<long>(y) * w + left, right_col - left + 1, -1);
  }
  std::vector<double> depth(ids.size(), std::numeric_limits<double>::infinity());
  for (Eigen::Index t = 0; t < D.rows(); ++t) {
    const Projected& p0 = P[static_cast<std::size_t>(D(t, 0))];
    const Projected& p1 = P[static_cast<std::size_t>(D(t, 1))];
    const Projected& p2 = P[static_cast<std::size_t>(D(t, 2))];
    const int x0 = std::max(left, static_cast<int>(std::ceil(std::min(p0.x, std::min(p1.x, p2.x)) - 0.5)));
    const int x1 = std::min(right_col, static_cast<int>(std::floor(std::max(p0.x, std::max(p1.x, p2.x)) - 0.5)));
    if (x0 > x1) continue;  // no pixel centre in its box (small, or off what is drawn)
    const int y0 = std::max(top_row, static_cast<int>(std::ceil(std::min(p0.y, std::min(p1.y, p2.y)) - 0.5)));
    const int y1 = std::min(bottom, static_cast<int>(std::floor(std::max(p0.y, std::max(p1.y, p2.y)) - 0.5)));
    if (y0 > y1) continue;
    const double area = (p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y);
    if (!(std::abs(area) > 1e-12)) continue;  // edge-on or collapsed: covers no pixel centre
    // Along a row the barycentrics and the depth are linear in x: each row's span is where all
    // three are ≥ 0, found at once rather than pixel by pixel.
    const double inv = 1 / area;
    const double a1 = (p2.y - p0.y) * inv, a2 = -(p1.y - p0.y) * inv, a0 = -(a1 + a2);
    const double az = a0 * p0.z + a1 * p1.z + a2 * p2.z;
    const std::array<double, 3> slope = {a0, a1, a2};
    std::array<double, 3> inverse_slope{};
    for (int k = 0; k < 3; ++k) inverse_slope[k] = slope[k] != 0 ? 1 / slope[k] : 0;
    for (int y = y0; y <= y1; ++y) {
      const double py = y + 0.5;
      const double b1 = (-p0.x * (p2.y - p0.y) - (p2.x - p0.x) * (py - p0.y)) * inv;
      const double b2 = ((p1.x - p0.x) * (py - p0.y) + p0.x * (p1.y - p0.y)) * inv;
      const double b0 = 1 - b1 - b2;
      double lo = x0 + 0.5, hi = x1 + 0.5;
      bool empty = false;
      const std::array<double, 3> offset = {b0, b1, b2};
      for (int k = 0; k < 3; ++k) {
        if (slope[k] > 0)
          lo = std::max(lo, -offset[k] * inverse_slope[k]);
        else if (slope[k] < 0)
          hi = std::min(hi, -offset[k] * inverse_slope[k]);
        else if (offset[k] < 0)
          empty = true;
      }
      if (empty || lo > hi) continue;
      const double bz = b0 * p0.z + b1 * p1.z + b2 * p2.z;
      const int from = std::max(x0, static_cast<int>(std::ceil(lo - 0.5)));
      const int to = std::min(x1, static_cast<int>(std::floor(hi - 0.5)));
      const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
      for (int x = from; x <= to; ++x) {
        const double z = az * (x + 0.5) + bz;
        const std::size_t i = row + static_cast<std::size_t>(x);
        if (z < camera.near_plane || z > camera.far_plane || z >= depth[i]) continue;
        depth[i] = z;
        ids[i] = static_cast<int>(t);
      }
    }
  }
  return ids;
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
  if (in.moved && in.moved->size() != static_cast<std::size_t>(in.V->rows()))
    throw InvalidInputError("visible_inside_out: the moved list does not have one entry per vertex");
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
  // Per drawn triangle: counted (scored), and its F row; per view: whether it faces away.
  std::vector<char> counted(drawn.size());
  for (std::size_t i = 0; i < drawn.size(); ++i) counted[i] = !in.scored || (*in.scored)[static_cast<std::size_t>(drawn[i])];
  std::vector<char> away(drawn.size());
  // faces_away's rule, its sine taken once (per triangle it cost as much as the drawing's setup).
  const double away_below = -std::sin(params.facing_tolerance_deg * kDeg);
  // With a baseline drawing: the drawn triangles with a moved corner, and F rows → drawn index.
  const bool incremental = in.baseline_ids && in.moved;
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
  std::size_t view_index = 0;
  for (const ViewAngle& view : params.views) {
    const Camera camera = inside_out_camera(in.face, view, params);
    const Eigen::Vector3d towards_viewer = (camera.eye - camera.target).normalized();
    for (std::size_t i = 0; i < drawn.size(); ++i)
      away[i] = normal.row(static_cast<Eigen::Index>(i)).dot(towards_viewer) < away_below;
    std::vector<int> baseline;
    if (incremental) {
      baseline = (*in.baseline_ids)[view_index];
      for (int& i : baseline) i = i >= 0 ? drawn_of[static_cast<std::size_t>(i)] : -1;
    }
    const std::vector<int> seen = incremental ? triangle_ids(V, D, camera, &baseline, &moving) : triangle_ids(V, D, camera);
    ++view_index;
    if (params.keep_ids) {
      std::vector<int>& kept = out.ids.emplace_back(seen);
      for (int& i : kept) i = i >= 0 ? drawn[static_cast<std::size_t>(i)] : -1;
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
