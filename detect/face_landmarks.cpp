#include "detect/face_landmarks.h"

#include "core/errors.h"
#include "core/geometry/bounding_box.h"
#include "core/geometry/triangle_bvh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <cstdlib>

namespace fx::detect {

namespace {

using render::Camera;
using render::OffscreenRenderer;
using render::Render;

constexpr double kDeg = std::numbers::pi / 180.0;

struct FaceFrame {
  Eigen::Matrix3d axes;  // left, up, out
  Eigen::Vector3d center;
  double iod;
};

struct ViewPoints {
  Eigen::Matrix<double, 68, 3> xyz;
  std::array<bool, 68> valid{};
};

// A point dlib puts at the edge of an opening (eye corners, lips) may land a pixel inside it and
// back-project into the socket behind, a centimetre deep. Such a point moves to the nearest pixel
// within `radius` px whose depth is within `step` of the nearest surface there: the rim.
Eigen::Vector2d onto_rim(const Render& r, const Eigen::Vector2d& p, int radius, double step) {
  const int px = static_cast<int>(std::floor(p.x())), py = static_cast<int>(std::floor(p.y()));
  if (px < 0 || py < 0 || px >= r.width || py >= r.height) return p;
  float nearest = std::numeric_limits<float>::infinity();
  for (int y = std::max(0, py - radius); y <= std::min(r.height - 1, py + radius); ++y)
    for (int x = std::max(0, px - radius); x <= std::min(r.width - 1, px + radius); ++x) nearest = std::min(nearest, r.depth_at(x, y));
  if (!std::isfinite(nearest) || r.depth_at(px, py) <= nearest + step) return p;
  Eigen::Vector2d best = p;
  double best_d = std::numeric_limits<double>::infinity();
  for (int y = std::max(0, py - radius); y <= std::min(r.height - 1, py + radius); ++y)
    for (int x = std::max(0, px - radius); x <= std::min(r.width - 1, px + radius); ++x) {
      if (r.depth_at(x, y) > nearest + step) continue;
      const Eigen::Vector2d q(x + 0.5, y + 0.5);
      const double d = (q - p).squaredNorm();
      if (d < best_d) best_d = d, best = q;
    }
  return best;
}

ViewPoints back_project_points(const Render& r, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                               const FaceDetection2D& d, int rim_radius = 0, double rim_step = 0) {
  ViewPoints vp;
  for (int k = 0; k < 68; ++k) {
    Eigen::Vector2d p = d.points.row(k).transpose();
    // Only points that sit on the rim of an opening: eye contours, mouth corners, inner lips.
    const bool rim_point = (k >= 36 && k <= 47) || k == 48 || k == 54 || k >= 60;
    if (rim_radius > 0 && rim_point) p = onto_rim(r, p, rim_radius, rim_step);
    const auto sp = render::back_project(r, V, F, p.x(), p.y());
    vp.valid[k] = sp.has_value();
    vp.xyz.row(k) = sp ? Eigen::RowVector3d(sp->position.transpose()) : Eigen::RowVector3d::Zero();
  }
  return vp;
}

std::optional<Eigen::Vector3d> mean_of(const ViewPoints& p, int first, int last) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  int n = 0;
  for (int k = first; k <= last; ++k)
    if (p.valid[k]) s += p.xyz.row(k).transpose(), ++n;
  if (n == 0) return std::nullopt;
  return s / n;
}

// Face frame from back-projected iBUG points: eyes give left-right, eyes-to-mouth gives up.
std::optional<FaceFrame> frame_from_points(const ViewPoints& p) {
  const auto right_eye = mean_of(p, 36, 41), left_eye = mean_of(p, 42, 47), mouth = mean_of(p, 48, 59);
  const auto inner = mean_of(p, 17, 67);
  if (!right_eye || !left_eye || !mouth || !inner) return std::nullopt;
  Eigen::Vector3d left = *left_eye - *right_eye;
  const double eye_distance = left.norm();
  if (eye_distance <= 0) return std::nullopt;
  left /= eye_distance;
  Eigen::Vector3d up = 0.5 * (*left_eye + *right_eye) - *mouth;
  up -= left * left.dot(up);
  if (up.norm() <= 0) return std::nullopt;
  up.normalize();
  FaceFrame f;
  f.axes.col(0) = left;
  f.axes.col(1) = up;
  f.axes.col(2) = left.cross(up);
  f.center = *inner;
  // Outer corners when both are on the surface; else the eye-centre distance scaled by the
  // typical outer/centre ratio of human eyes (≈ 1.45).
  f.iod = (p.valid[36] && p.valid[45]) ? (p.xyz.row(45) - p.xyz.row(36)).norm() : 1.45 * eye_distance;
  return f;
}

Camera face_camera(const FaceFrame& f, double yaw_deg, double pitch_deg, int size, const LandmarkParams& params) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw_deg * kDeg, f.axes.col(1)) *
                             Eigen::AngleAxisd(pitch_deg * kDeg, f.axes.col(0)))
                                .toRotationMatrix();
  return render::frame_sphere(f.center, params.face_radius_iod * f.iod, R * (-f.axes.col(2)), R * f.axes.col(1),
                              {.fill = params.face_fill, .width = size, .height = size});
}

// Directions on the unit sphere: 6 axes first, then 12 edge and 8 corner diagonals.
std::vector<Eigen::Vector3d> search_directions(bool axes_only) {
  std::vector<Eigen::Vector3d> dirs;
  for (int a = 0; a < 3; ++a)
    for (int s : {1, -1}) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d(a) = s;
      dirs.push_back(d);
    }
  if (axes_only) return dirs;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z) {
        const int nonzero = (x != 0) + (y != 0) + (z != 0);
        if (nonzero >= 2) dirs.push_back(Eigen::Vector3d(x, y, z).normalized());
      }
  return dirs;
}

std::vector<Eigen::Vector3d> up_vectors(const Eigen::Vector3d& dir, int count) {
  const Eigen::Vector3d base = dir.unitOrthogonal();
  std::vector<Eigen::Vector3d> ups;
  for (int i = 0; i < count; ++i) ups.push_back(Eigen::AngleAxisd(2 * std::numbers::pi * i / count, dir) * base);
  return ups;
}

// Geometric median (Weiszfeld), started from the component-wise median.
Eigen::Vector3d geometric_median(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d m;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> c;
    for (const auto& p : pts) c.push_back(p(a));
    std::nth_element(c.begin(), c.begin() + c.size() / 2, c.end());
    m(a) = c[c.size() / 2];
  }
  for (int it = 0; it < 50; ++it) {
    Eigen::Vector3d num = Eigen::Vector3d::Zero();
    double den = 0;
    for (const auto& p : pts) {
      const double w = 1.0 / std::max((p - m).norm(), 1e-12);
      num += w * p;
      den += w;
    }
    const Eigen::Vector3d next = num / den;
    if ((next - m).norm() < 1e-12) break;
    m = next;
  }
  return m;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}


// Where the eye is an opening into a socket (eyeballs removed, or never modelled), the eye's
// outline is the rim of a pocket that the depth image shows far behind the lids. On untextured
// renders dlib draws the eye a few millimetres high, on the upper-lid fold; the pocket's rim is
// where the lids really meet. Replaces the six points of one eye (corners `a`, `b`, upper lid
// `up1`, `up2`, lower lid `lo1`, `lo2`, each pair ordered from a to b) by the pocket's ends and
// its upper/lower rim at 1/3 and 2/3 of the way. Leaves them when no pocket of plausible size is
// found near dlib's eye (eyes closed, eyeballs in place).
void snap_eye_to_opening(const Render& r, FaceDetection2D& d, std::array<int, 6> ids, double depth_step,
                         const LandmarkParams& params) {
  const auto [a, up1, up2, b, lo2, lo1] = ids;
  const Eigen::Vector2d pa = d.points.row(a).transpose(), pb = d.points.row(b).transpose();
  const double w = (pb - pa).norm();
  if (w < 6) return;
  const Eigen::Vector2d u = (pb - pa) / w, v(-u.y(), u.x());  // v points down in the image
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int k : ids) c += d.points.row(k).transpose();
  c /= 6;
  const double half_u = (0.5 + params.corner_search) * w, half_v = 0.7 * w;
  const int x0 = std::max(0, static_cast<int>(c.x() - half_u - half_v)), x1 = std::min(r.width - 1, static_cast<int>(c.x() + half_u + half_v));
  const int y0 = std::max(0, static_cast<int>(c.y() - half_u - half_v)), y1 = std::min(r.height - 1, static_cast<int>(c.y() + half_u + half_v));
  const int W = x1 - x0 + 1, H = y1 - y0 + 1;
  auto in_roi = [&](int x, int y) {
    const Eigen::Vector2d q(x + 0.5, y + 0.5);
    return std::abs((q - c).dot(u)) <= half_u && std::abs((q - c).dot(v)) <= half_v;
  };
  std::vector<double> depths;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (in_roi(x, y) && std::isfinite(r.depth_at(x, y))) depths.push_back(r.depth_at(x, y));
  if (depths.size() < 32) return;
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 4, depths.end());
  const double reference = depths[depths.size() / 4];  // lids, brow and cheek: the front of the ROI
  std::vector<char> deep(static_cast<std::size_t>(W) * H, 0);
  auto at = [&](std::vector<char>& m, int x, int y) -> char& { return m[static_cast<std::size_t>(y - y0) * W + (x - x0)]; };
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) at(deep, x, y) = in_roi(x, y) && r.depth_at(x, y) > reference + depth_step;
  // The pocket: grown from the deepest pixel near dlib's eye centre over deep pixels whose depth
  // changes smoothly (the socket floor); the lids rise by a jump, which stops the growth.
  int sx = -1, sy = -1;
  double deepest = -std::numeric_limits<double>::infinity();
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (at(deep, x, y) && (Eigen::Vector2d(x + 0.5, y + 0.5) - c).norm() < 0.4 * w && r.depth_at(x, y) > deepest)
        deepest = r.depth_at(x, y), sx = x, sy = y;
  if (sx < 0) return;
  const double smooth = params.pocket_smoothness * depth_step;
  std::vector<char> mark(deep.size(), 0);
  std::vector<std::pair<int, int>> stack{{sx, sy}}, region;
  at(mark, sx, sy) = 1;
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    stack.pop_back();
    region.emplace_back(x, y);
    for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const int nx = x + dx, ny = y + dy;
      if (nx < x0 || ny < y0 || nx > x1 || ny > y1 || at(mark, nx, ny) || !at(deep, nx, ny)) continue;
      if (std::abs(r.depth_at(nx, ny) - r.depth_at(x, y)) > smooth) continue;
      at(mark, nx, ny) = 1, stack.emplace_back(nx, ny);
    }
  }
  double tmin = std::numeric_limits<double>::infinity(), tmax = -tmin;
  for (const auto& [x, y] : region) {
    const double t = (Eigen::Vector2d(x + 0.5, y + 0.5) - c).dot(u);
    tmin = std::min(tmin, t), tmax = std::max(tmax, t);
  }
  const double width = tmax - tmin;
  if (region.size() < 12 || width < 0.5 * w || width > 1.8 * w) return;
  // Rim point: from a pocket pixel, step along `dir` until the raw deep mask ends.
  auto rim = [&](Eigen::Vector2d q, const Eigen::Vector2d& dir) {
    for (int step = 0; step < 6; ++step) {
      const Eigen::Vector2d n = q + dir;
      const int nx = static_cast<int>(std::floor(n.x())), ny = static_cast<int>(std::floor(n.y()));
      if (nx < x0 || ny < y0 || nx > x1 || ny > y1 || !at(deep, nx, ny)) return n;
      q = n;
    }
    return q;
  };
  // Corners: mean of the pocket pixels within a pixel of each end, then out to the rim.
  auto end_point = [&](double t_end, double sign) {
    Eigen::Vector2d s = Eigen::Vector2d::Zero();
    int n = 0;
    for (const auto& [x, y] : region) {
      const Eigen::Vector2d q(x + 0.5, y + 0.5);
      if (std::abs((q - c).dot(u) - t_end) <= 1.0) s += q, ++n;
    }
    return rim(s / n, sign * u);
  };
  // Lid points: the pocket's extreme along ±v in the column at fraction f from corner a.
  auto lid_point = [&](double f, double sign) {
    const double t = tmin + f * width;
    std::optional<Eigen::Vector2d> e;
    double ext = -std::numeric_limits<double>::infinity();
    for (const auto& [x, y] : region) {
      const Eigen::Vector2d q(x + 0.5, y + 0.5);
      if (std::abs((q - c).dot(u) - t) > 0.75) continue;
      const double h = sign * (q - c).dot(v);
      if (h > ext) ext = h, e = q;
    }
    return e ? rim(*e, sign * v) : Eigen::Vector2d(c + u * t);
  };
  if (std::getenv("FX_DEBUG")) {
    for (int yy = static_cast<int>(c.y()) - 20; yy <= static_cast<int>(c.y()) + 20; yy += 2) std::fprintf(stderr, "%.1f ", r.depth_at(static_cast<int>(c.x()), yy));
    std::fprintf(stderr, "\n");
    for (int xx = static_cast<int>(c.x()) - 40; xx <= static_cast<int>(c.x()) + 40; xx += 3) std::fprintf(stderr, "%.1f ", r.depth_at(xx, static_cast<int>(c.y()) + 4));
    std::fprintf(stderr, "\n");
    const Eigen::Vector2d ea = end_point(tmin, -1), eb = end_point(tmax, +1);
    std::fprintf(stderr, "eye %d: w=%.1f region=%zu width=%.1f ref=%.2f a(%.1f,%.1f)->(%.1f,%.1f) b(%.1f,%.1f)->(%.1f,%.1f)\n", a, w, region.size(), width, reference, pa.x(), pa.y(), ea.x(), ea.y(), pb.x(), pb.y(), eb.x(), eb.y());
  }
  // The pocket tapers into a slit at each end; the lids meet where it is still a fraction of its
  // full height (the slit's tail would put the corner a few pixels too far out).
  const int bins = static_cast<int>(std::ceil(width)) + 1;
  std::vector<double> lo(bins, std::numeric_limits<double>::infinity()), hi(bins, -std::numeric_limits<double>::infinity());
  for (const auto& [x, y] : region) {
    const Eigen::Vector2d q(x + 0.5, y + 0.5);
    const int bin = std::clamp(static_cast<int>((q - c).dot(u) - tmin), 0, bins - 1);
    lo[bin] = std::min(lo[bin], (q - c).dot(v));
    hi[bin] = std::max(hi[bin], (q - c).dot(v));
  }
  double tallest = 0;
  for (int i = 0; i < bins; ++i) tallest = std::max(tallest, hi[i] - lo[i]);
  int first = 0, last = bins - 1;
  while (first < last && hi[first] - lo[first] < params.corner_height_fraction * tallest) ++first;
  while (last > first && hi[last] - lo[last] < params.corner_height_fraction * tallest) --last;
  d.points.row(a) = end_point(tmin + first, -1).transpose();
  d.points.row(b) = end_point(tmin + last, +1).transpose();
  d.points.row(up1) = lid_point(1.0 / 3, -1).transpose();
  d.points.row(up2) = lid_point(2.0 / 3, -1).transpose();
  d.points.row(lo1) = lid_point(1.0 / 3, +1).transpose();
  d.points.row(lo2) = lid_point(2.0 / 3, +1).transpose();
}
}  // namespace

Eigen::MatrixX2d project_landmarks(const LandmarkSet& set, const Camera& camera) {
  Eigen::MatrixX2d P(set.points.size(), 2);
  for (std::size_t i = 0; i < set.points.size(); ++i) P.row(i) = camera.project(set.points[i].xyz).head<2>().transpose();
  return P;
}

LandmarkResult detect_landmarks(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const DlibFaceModel& model,
                                const LandmarkParams& params, const std::string& what) {
  LandmarkResult result;
  const OffscreenRenderer renderer(V, F);
  const BoundingBox box = bounding_box(V);
  const double radius = std::max(box.diagonal() / 2, 1e-12);

  // 1. Orientation: the candidate view the face detector trusts most.
  auto try_view = [&](const Eigen::Vector3d& dir, const Eigen::Vector3d& up) {
    const Camera cam = render::frame_sphere(box.center(), radius, dir, up,
                                            {.width = params.search_size, .height = params.search_size});
    const Render r = renderer.render(cam);
    const auto score = model.face_score(r.rgb.data(), r.width, r.height, params.min_score);
    result.views.push_back({dir, up, score ? *score : std::nan(""), false});
  };
  for (const auto& d : search_directions(true))
    for (const auto& u : up_vectors(d, 4)) try_view(d, u);
  auto best_view = [&]() {
    const ViewRecord* best = nullptr;
    for (const auto& v : result.views)
      if (!std::isnan(v.score) && (!best || v.score > best->score)) best = &v;
    return best;
  };
  if (!best_view()) {
    const std::size_t first_stage = result.views.size();
    for (const auto& d : search_directions(false))
      for (const auto& u : up_vectors(d, 8)) {
        bool seen = false;
        for (std::size_t i = 0; i < first_stage; ++i)
          seen = seen || ((result.views[i].view_direction - d).norm() < 1e-9 && (result.views[i].up - u).norm() < 1e-9);
        if (!seen) try_view(d, u);
      }
  }
  const ViewRecord* best = best_view();
  if (!best)
    throw NoFaceError("no face found in " + what + " after " + std::to_string(result.views.size()) + " views");

  // 2. Face frame from the best view, then settled by frontal re-renders.
  std::optional<FaceFrame> frame;
  {
    const Camera cam = render::frame_sphere(box.center(), radius, best->view_direction, best->up,
                                            {.width = params.final_size, .height = params.final_size});
    const Render r = renderer.render(cam);
    if (const auto det = model.detect(r.rgb.data(), r.width, r.height, params.min_score - 0.5))
      frame = frame_from_points(back_project_points(r, V, F, *det));
  }
  if (!frame)
    throw NoFaceError("no face found in " + what + " after " + std::to_string(result.views.size()) +
                      " views (a face was seen but its landmarks miss the surface)");
  for (int it = 0; it < params.frame_iterations; ++it) {
    const Camera cam = face_camera(*frame, 0, 0, params.final_size, params);
    const Render r = renderer.render(cam);
    result.views.push_back({cam.axes().col(2), cam.axes().col(1), std::nan(""), false});
    const auto det = model.detect(r.rgb.data(), r.width, r.height, params.min_score - 0.5);
    if (!det) break;
    result.views.back().score = det->score;
    if (const auto next = frame_from_points(back_project_points(r, V, F, *det))) frame = next;
  }

  // 3. Views around the frontal one; per-point geometric median of their back-projections.
  const std::array<std::pair<double, double>, 5> offsets = {
      std::pair{0.0, 0.0}, {params.yaw_offset_deg, 0.0}, {-params.yaw_offset_deg, 0.0},
      {0.0, params.pitch_offset_deg}, {0.0, -params.pitch_offset_deg}};
  std::array<std::vector<Eigen::Vector3d>, 68> samples;
  for (const auto& [yaw, pitch] : offsets) {
    const Camera cam = face_camera(*frame, yaw, pitch, params.final_size, params);
    Render r = renderer.render(cam);
    result.views.push_back({cam.axes().col(2), cam.axes().col(1), std::nan(""), false});
    auto det = model.detect(r.rgb.data(), r.width, r.height, params.min_score - 0.5);
    if (det && params.snap_eyes) {
      const double step = params.opening_depth_iod * frame->iod;
      snap_eye_to_opening(r, *det, {36, 37, 38, 39, 40, 41}, step, params);
      snap_eye_to_opening(r, *det, {42, 43, 44, 45, 46, 47}, step, params);
    }
    if (yaw == 0 && pitch == 0) result.frontal = std::move(r);
    if (!det) continue;
    const Render& used = (yaw == 0 && pitch == 0) ? result.frontal : r;
    result.views.back().score = det->score;
    result.views.back().fused = true;
    const ViewPoints vp = back_project_points(used, V, F, *det, params.rim_radius_px, params.opening_depth_iod * frame->iod);
    for (int k = 0; k < 68; ++k)
      if (vp.valid[k]) samples[k].push_back(vp.xyz.row(k).transpose());
  }
  int fused_views = 0;
  for (const auto& v : result.views) fused_views += v.fused;
  if (fused_views == 0)
    throw NoFaceError("no face found in " + what + " after " + std::to_string(result.views.size()) +
                      " views (lost in the frontal views)");

  // Report the head's frame: the eye–mouth frame leans back with the face.
  const Eigen::Matrix3d lean = Eigen::AngleAxisd(params.frame_pitch_deg * kDeg, frame->axes.col(0)).toRotationMatrix();
  result.face_frame = lean * frame->axes;
  result.face_center = frame->center;
  result.interocular = frame->iod;
  const Eigen::Vector3d out = frame->axes.col(2);
  const TriangleBvh bvh(V, F);
  const int min_views = fused_views >= 3 ? 2 : 1;
  // Puts `l` on the surface where a ray from a quarter inter-ocular distance above `p` down
  // `axis` first meets it; false (l unchanged) when it meets nothing within half that distance.
  auto drop_onto_surface = [&](Landmark& l, const Eigen::Vector3d& p, const Eigen::Vector3d& axis) {
    const Eigen::Vector3d origin = p + axis * (0.25 * frame->iod);
    const auto hit = bvh.intersect(origin, -axis, 0, 0.5 * frame->iod);
    if (!hit) return false;
    l.xyz = origin - axis * hit->t;
    l.triangle = hit->triangle;
    l.barycentric = hit->barycentric;
    return true;
  };
  for (int k = 0; k < 68; ++k) {
    if (static_cast<int>(samples[k].size()) < min_views) {
      ++result.rejected;
      continue;
    }
    const Eigen::Vector3d m = geometric_median(samples[k]);
    std::vector<double> d;
    for (const auto& p : samples[k]) d.push_back((p - m).norm());
    const double spread = median(d);
    if (spread > params.max_spread_iod * frame->iod) {
      ++result.rejected;
      continue;
    }
    Landmark l;
    l.name = ibug_name(k);
    l.confidence = std::exp(-spread / (0.02 * frame->iod));
    // Back onto the surface along the face axis (the median of surface points is a hair off it).
    if (!drop_onto_surface(l, m, out)) {
      // Silhouette points (jaw line) seen edge-on: keep the nearest view sample, on the surface.
      l.xyz = *std::min_element(samples[k].begin(), samples[k].end(), [&](const auto& a, const auto& b) {
        return (a - m).norm() < (b - m).norm();
      });
    }
    result.landmarks.points.push_back(std::move(l));
  }

  // 4. Points that are extrema of the surface: the centroid of the cap of vertices within
  //    `nose_cap_iod` of the top along `axis`, near the detected point (and, with a band, near
  //    the face's mid-plane), put back on the surface. Robust to scan noise. (The chin as the
  //    mid-line extremum 45° between down and forward was tried: 4.0 mm mean against dlib's 3.6 —
  //    the head frame is not known well enough for so steep a surface.)
  auto snap_to_extremum = [&](Landmark& l, const Eigen::Vector3d& axis, double search_iod, double band_iod) {
    const double r2 = std::pow(search_iod * frame->iod, 2);
    const Eigen::Vector3d left = frame->axes.col(0);
    std::vector<int> near;
    double top = -std::numeric_limits<double>::infinity();
    for (int v = 0; v < V.rows(); ++v) {
      const Eigen::Vector3d p = V.row(v).transpose();
      if ((p - l.xyz).squaredNorm() > r2) continue;
      if (band_iod > 0 && std::abs((p - l.xyz).dot(left)) > band_iod * frame->iod) continue;
      near.push_back(v);
      top = std::max(top, p.dot(axis));
    }
    Eigen::Vector3d cap = Eigen::Vector3d::Zero();
    int n = 0;
    for (int v : near)
      if (V.row(v).dot(axis) >= top - params.nose_cap_iod * frame->iod) cap += V.row(v).transpose(), ++n;
    if (n == 0) return;
    cap /= n;
    drop_onto_surface(l, cap, axis);
  };
  for (Landmark& l : result.landmarks.points) {
    if (l.name == "nose_tip" && params.refine_nose_tip)
      snap_to_extremum(l, Eigen::AngleAxisd(params.nose_axis_tilt_deg * kDeg, frame->axes.col(0)) * out,
                       params.nose_search_iod, 0.0);
  }
  return result;
}

}  // namespace fx::detect
