#include "detect/face_geometry.h"

#include "core/errors.h"
#include "core/geometry/bounding_box.h"

#include "core/geometry/median.h"
#include "core/geometry/vertex_clustering.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>

namespace fx::detect::internal {

using render::Render;

// A point dlib puts at the edge of an opening (eye corners, lips) may land a pixel inside it and
// back-project into the socket behind, a centimetre deep. Such a point moves to the nearest pixel
// within `radius` px whose depth is within `step` of the nearest surface there: the rim.
Eigen::Vector2d onto_rim(const Render& r, const Eigen::Vector2d& p, int radius, double step) {
  const int px = static_cast<int>(std::floor(p.x())), py = static_cast<int>(std::floor(p.y()));
  if (px < 0 || py < 0 || px >= r.width || py >= r.height) return p;
  float nearest = std::numeric_limits<float>::infinity();
  for (int y = std::max(0, py - radius); y <= std::min(r.height - 1, py + radius); ++y)
    for (int x = std::max(0, px - radius); x <= std::min(r.width - 1, px + radius); ++x)
      nearest = std::min(nearest, r.depth_at(x, y));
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
  ups.reserve(count);
  for (int i = 0; i < count; ++i) ups.push_back(Eigen::AngleAxisd(2 * std::numbers::pi * i / count, dir) * base);
  return ups;
}

namespace {

// A square colour render as from a camera whose up is turned a quarter (+90°) about its view
// direction: the image turned, a pixel centre onto a pixel centre (new row j, column i shows old
// row i, column size − 1 − j), its lights turned with it. `up` is the new camera's.
render::Render quarter_turned(const render::Render& r, const Eigen::Vector3d& up) {
  assert(r.width == r.height && r.rgb.size() == static_cast<std::size_t>(r.width) * r.height * 3);
  render::Render t;
  t.camera = r.camera;
  t.camera.up = up;
  t.width = r.width;
  t.height = r.height;
  t.rgb.resize(r.rgb.size());
  const auto n = static_cast<std::size_t>(r.width);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t c = 0; c < 3; ++c) t.rgb[(j * n + i) * 3 + c] = r.rgb[(i * n + (n - 1 - j)) * 3 + c];
  return t;
}

const ViewRecord* best_of(const std::vector<ViewRecord>& views) {
  const ViewRecord* best = nullptr;
  for (const auto& v : views)
    if (!std::isnan(v.score) && (!best || v.score > best->score)) best = &v;
  return best;
}

}  // namespace

DetectionScene::DetectionScene(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int search_triangles,
                               const SearchMesh* search)
    : renderer(V, F) {
  const BoundingBox box = bounding_box(V);
  center = box.center();
  radius = std::max(box.diagonal() / 2, 1e-12);
  const Eigen::MatrixX3d& SV = search ? *search->V : V;
  const Eigen::MatrixX3i& SF = search ? *search->F : F;
  if (SF.rows() > search_triangles) {
    const ClusteredMesh coarse = cluster_vertices(SV, SF, {.target_triangles = search_triangles});
    stand_in = std::make_unique<render::OffscreenRenderer>(coarse.V, coarse.F);
  } else if (search) {
    stand_in = std::make_unique<render::OffscreenRenderer>(SV, SF);
  }
}

render::Render DetectionScene::view(const ViewRecord& v, int size) const {
  return renderer.render(render::frame_sphere(center, radius, v.view_direction, v.up, {.width = size, .height = size}),
                         painted());
}

namespace {

// The candidate views lie 90° apart: a face turned 45° between two of them is seen from three
// quarters, where a 2D detector still finds it but places its points badly. Turns the view about
// the image's up axis (yaw), then its right axis (pitch), keeping each turn that scores higher
// (coordinate ascent): the detector trusts a frontal face most. Not the roll: detectors score
// rolled faces unreliably, and the face frame read from the points corrects the roll anyway.
template <class TryView>
ViewRecord refine_view(ViewRecord best, TryView& try_view, std::vector<ViewRecord>& views) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double yaws[] = {-45, -30, -15, 15, 30, 45}, tilts[] = {-30, -15, 15, 30};
  auto consider = [&](const Eigen::Vector3d& dir, const Eigen::Vector3d& up, ViewRecord& next) {
    try_view(dir, up);
    if (!std::isnan(views.back().score) && views.back().score > next.score) next = views.back();
  };
  for (int axis = 0; axis < 2; ++axis) {
    const ViewRecord from = best;
    const Eigen::Vector3d right = from.view_direction.cross(from.up).normalized();
    for (double a : axis == 0 ? std::span<const double>(yaws) : std::span<const double>(tilts)) {
      const Eigen::AngleAxisd turn(a * kDeg, axis == 0 ? from.up : right);
      consider(turn * from.view_direction, turn * from.up, best);
    }
  }
  return best;
}

}  // namespace

ViewRecord DetectionScene::search(int size, const ViewScore& score, const std::string& what, std::vector<ViewRecord>& views,
                                  bool refine) const {
  const render::OffscreenRenderer& search_renderer = stand_in ? *stand_in : renderer;
  auto try_view = [&](const Eigen::Vector3d& dir, const Eigen::Vector3d& up) {
    const render::Camera cam = render::frame_sphere(center, radius, dir, up, {.width = size, .height = size});
    const auto s = score(search_renderer.render(cam, {.ids = false}));
    views.push_back({dir, up, s ? *s : std::nan(""), false});
  };
  const std::size_t first = views.size();
  // A square view turned a quarter about its direction is the same image turned, but for its
  // lights (they stay with the camera): each direction is rendered for its first up and its
  // image turned to screen the three others; the up that screens best, when it is not the first,
  // is rendered and scored as it is. The others are recorded unscored.
  for (const auto& d : search_directions(true)) {
    const std::vector<Eigen::Vector3d> ups = up_vectors(d, 4);
    auto render_from = [&](const Eigen::Vector3d& up) {
      return search_renderer.render(render::frame_sphere(center, radius, d, up, {.width = size, .height = size}),
                                    {.ids = false});
    };
    render::Render turned = render_from(ups[0]);
    const auto direct = score(turned);
    std::size_t screened_best = 0;
    double screened_score = direct.value_or(-std::numeric_limits<double>::infinity());
    for (std::size_t k = 1; k < ups.size(); ++k) {
      turned = quarter_turned(turned, ups[k]);
      const auto s = score(turned);
      if (s && *s > screened_score) screened_best = k, screened_score = *s;
    }
    for (std::size_t k = 0; k < ups.size(); ++k) {
      double recorded = std::nan("");
      if (k == 0 && direct) recorded = *direct;
      if (k != 0 && k == screened_best)
        if (const auto s = score(render_from(ups[k]))) recorded = *s;
      views.push_back({d, ups[k], recorded, false});
    }
  }
  if (!best_of(views)) {
    const std::size_t first_stage_end = views.size();
    for (const auto& d : search_directions(false))
      for (const auto& u : up_vectors(d, 8)) {
        bool seen = false;
        for (std::size_t i = first; i < first_stage_end; ++i)
          seen = seen || ((views[i].view_direction - d).norm() < 1e-9 && (views[i].up - u).norm() < 1e-9);
        if (!seen) try_view(d, u);
      }
  }
  const ViewRecord* best = best_of(views);
  if (!best) throw NoFaceError("no face found in " + what + " after " + std::to_string(views.size()) + " views");
  return refine ? refine_view(*best, try_view, views) : *best;
}

// Geometric median (Weiszfeld), started from the component-wise median.
Eigen::Vector3d geometric_median(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d m;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> c;
    c.reserve(pts.size());
    for (const auto& p : pts) c.push_back(p(a));
    m(a) = median(std::move(c));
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

namespace {

// The eye's region of interest in the image: a box around the centre `c` of dlib's six points,
// `half_u` along the eye's axis `u` and `half_v` across it (v points down in the image), with a
// mask of the pixels deeper than the lids by more than a step (the opening).
class EyeWindow {
public:
  EyeWindow(const Render& r, const Eigen::Vector2d& c, const Eigen::Vector2d& u, double half_u, double half_v)
      : r_(r), c_(c), u_(u), v_(-u.y(), u.x()), half_u_(half_u), half_v_(half_v) {
    x0 = std::max(0, static_cast<int>(c.x() - half_u - half_v));
    x1 = std::min(r.width - 1, static_cast<int>(c.x() + half_u + half_v));
    y0 = std::max(0, static_cast<int>(c.y() - half_u - half_v));
    y1 = std::min(r.height - 1, static_cast<int>(c.y() + half_u + half_v));
    width_ = x1 - x0 + 1;
    deep_.assign(static_cast<std::size_t>(width_) * (y1 - y0 + 1), 0);
  }

  bool inside(int x, int y) const {
    const Eigen::Vector2d q(x + 0.5, y + 0.5);
    return std::abs((q - c_).dot(u_)) <= half_u_ && std::abs((q - c_).dot(v_)) <= half_v_;
  }
  bool in_box(int x, int y) const { return x >= x0 && y >= y0 && x <= x1 && y <= y1; }
  // The front of the window (lids, brow and cheek): the first quartile of its depths; NaN with
  // too few surface pixels to tell.
  double front_depth() const {
    std::vector<double> depths;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (inside(x, y) && std::isfinite(r_.depth_at(x, y))) depths.push_back(r_.depth_at(x, y));
    if (depths.size() < kMinWindowPixels) return std::nan("");
    const std::size_t quartile = depths.size() / 4;
    return nth_smallest(std::move(depths), quartile);
  }
  void mark_deep(double threshold) {
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) deep(x, y) = inside(x, y) && r_.depth_at(x, y) > threshold;
  }
  char& deep(int x, int y) { return deep_[pixel(x, y)]; }
  bool is_deep(int x, int y) const { return in_box(x, y) && deep_[pixel(x, y)]; }

  // The pocket: grown from the deepest pixel near the eye centre (within `reach`) over deep
  // pixels whose depth changes by at most `smooth` (the socket floor); the lids rise by a jump,
  // which stops the growth. The seed shows a surface: an opening into a socket shows its floor,
  // while background (a scan's hole where the scanner saw neither lids nor eyeball) is no
  // opening, and growth never crosses between the two (their depths differ by infinity). Empty
  // when no such deep pixel is near.
  std::vector<std::pair<int, int>> pocket(double reach, double smooth) {
    int sx = -1, sy = -1;
    double deepest = -std::numeric_limits<double>::infinity();
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (deep(x, y) && std::isfinite(r_.depth_at(x, y)) && (Eigen::Vector2d(x + 0.5, y + 0.5) - c_).norm() < reach &&
            r_.depth_at(x, y) > deepest)
          deepest = r_.depth_at(x, y), sx = x, sy = y;
    std::vector<std::pair<int, int>> region;
    if (sx < 0) return region;
    std::vector<char> mark(deep_.size(), 0);
    auto marked = [&](int x, int y) -> char& { return mark[pixel(x, y)]; };
    std::vector<std::pair<int, int>> stack{{sx, sy}};
    marked(sx, sy) = 1;
    while (!stack.empty()) {
      const auto [x, y] = stack.back();
      stack.pop_back();
      region.emplace_back(x, y);
      for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int nx = x + dx, ny = y + dy;
        if (!in_box(nx, ny) || marked(nx, ny) || !deep(nx, ny)) continue;
        if (std::abs(r_.depth_at(nx, ny) - r_.depth_at(x, y)) > smooth) continue;
        marked(nx, ny) = 1, stack.emplace_back(nx, ny);
      }
    }
    return region;
  }

  // The share of the pocket's rim (pairs of a pocket pixel and a 4-neighbour outside it with a
  // surface) across which the depth jumps by more than `jump` towards the viewer. An opening's
  // rim is a silhouette: the lids stand in front of the socket floor. A closed-over eye (a scan's
  // eyeball, a lid) has a pocket too when it sits deep in its orbit, but its edge is only where
  // the rising surface crosses the depth threshold: no jump.
  double rim_jump_share(const std::vector<std::pair<int, int>>& region, double jump) const {
    std::vector<char> in(deep_.size(), 0);
    for (const auto& [x, y] : region) in[pixel(x, y)] = 1;
    int rim = 0, jumps = 0;
    for (const auto& [x, y] : region)
      for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int nx = x + dx, ny = y + dy;
        if (!in_box(nx, ny) || in[pixel(nx, ny)]) continue;
        const double d = r_.depth_at(nx, ny);
        if (!std::isfinite(d)) continue;
        ++rim;
        jumps += r_.depth_at(x, y) - d > jump;
      }
    return rim == 0 ? 0.0 : static_cast<double>(jumps) / rim;
  }

  const Eigen::Vector2d& centre() const { return c_; }
  const Eigen::Vector2d& axis() const { return u_; }
  const Eigen::Vector2d& across() const { return v_; }
  int x0, x1, y0, y1;

private:
  static constexpr std::size_t kMinWindowPixels = 32;
  // Index of pixel (x, y) of the box in the box's masks.
  std::size_t pixel(int x, int y) const { return static_cast<std::size_t>(y - y0) * width_ + (x - x0); }
  const Render& r_;
  Eigen::Vector2d c_, u_, v_;
  double half_u_, half_v_;
  int width_ = 0;
  std::vector<char> deep_;
};

// The pocket's outline: its extent along the eye's axis, its ends and lid points on the rim.
class PocketOutline {
public:
  PocketOutline(const EyeWindow& w, const std::vector<std::pair<int, int>>& region) : w_(w), region_(region) {
    tmin = std::numeric_limits<double>::infinity(), tmax = -tmin;
    for (const auto& [x, y] : region) {
      const double t = along(x, y);
      tmin = std::min(tmin, t), tmax = std::max(tmax, t);
    }
  }
  double width() const { return tmax - tmin; }

  // The pocket tapers into a slit at each end; the lids meet where it is still `fraction` of
  // its full height (the slit's tail would put the corner a few pixels too far out). Returns the
  // two ends' positions along the axis.
  std::pair<double, double> corners(double fraction) const {
    const int bins = static_cast<int>(std::ceil(width())) + 1;
    std::vector<double> lo(bins, std::numeric_limits<double>::infinity()),
        hi(bins, -std::numeric_limits<double>::infinity());
    for (const auto& [x, y] : region_) {
      const int bin = std::clamp(static_cast<int>(along(x, y) - tmin), 0, bins - 1);
      lo[bin] = std::min(lo[bin], across(x, y));
      hi[bin] = std::max(hi[bin], across(x, y));
    }
    double tallest = 0;
    for (int i = 0; i < bins; ++i) tallest = std::max(tallest, hi[i] - lo[i]);
    int first = 0, last = bins - 1;
    while (first < last && hi[first] - lo[first] < fraction * tallest) ++first;
    while (last > first && hi[last] - lo[last] < fraction * tallest) --last;
    return {tmin + first, tmin + last};
  }
  // A corner: the mean of the pocket pixels within a pixel of `t_end`, then out to the rim.
  Eigen::Vector2d end_point(double t_end, double sign) const {
    Eigen::Vector2d s = Eigen::Vector2d::Zero();
    int n = 0;
    for (const auto& [x, y] : region_)
      if (std::abs(along(x, y) - t_end) <= 1.0) s += Eigen::Vector2d(x + 0.5, y + 0.5), ++n;
    return rim(s / n, sign * w_.axis());
  }
  // A lid point: the pocket's extreme along ±v in the column at fraction f from the first end.
  Eigen::Vector2d lid_point(double f, double sign) const {
    const double t = tmin + f * width();
    std::optional<Eigen::Vector2d> e;
    double ext = -std::numeric_limits<double>::infinity();
    for (const auto& [x, y] : region_) {
      if (std::abs(along(x, y) - t) > 0.75) continue;
      const double h = sign * across(x, y);
      if (h > ext) ext = h, e = Eigen::Vector2d(x + 0.5, y + 0.5);
    }
    return e ? rim(*e, sign * w_.across()) : Eigen::Vector2d(w_.centre() + w_.axis() * t);
  }
  double tmin = 0, tmax = 0;

private:
  double along(int x, int y) const { return (Eigen::Vector2d(x + 0.5, y + 0.5) - w_.centre()).dot(w_.axis()); }
  double across(int x, int y) const { return (Eigen::Vector2d(x + 0.5, y + 0.5) - w_.centre()).dot(w_.across()); }
  // From a pocket pixel, step along `dir` until the deep mask ends.
  Eigen::Vector2d rim(Eigen::Vector2d q, const Eigen::Vector2d& dir) const {
    for (int step = 0; step < 6; ++step) {
      Eigen::Vector2d n = q + dir;
      if (!w_.is_deep(static_cast<int>(std::floor(n.x())), static_cast<int>(std::floor(n.y())))) return n;
      q = n;
    }
    return q;
  }
  const EyeWindow& w_;
  const std::vector<std::pair<int, int>>& region_;
};

}  // namespace

// Where the eye is an opening into a socket (eyeballs removed, or never modelled), the eye's
// outline is the rim of a pocket that the depth image shows far behind the lids. On untextured
// renders dlib draws the eye a few millimetres high, on the upper-lid fold; the pocket's rim is
// where the lids really meet. Replaces the six points of one eye (corners `a`, `b`, upper lid
// `up1`, `up2`, lower lid `lo1`, `lo2`, each pair ordered from a to b) by the pocket's ends and
// its upper/lower rim at 1/3 and 2/3 of the way. Leaves them when no pocket of plausible size is
// found near dlib's eye (a hole showing background is none: see EyeWindow::pocket), or when its
// rim is not a silhouette (LandmarkParams::min_rim_jump_share: an eye closed over, a scanned eyeball
// deep in its orbit).
void snap_eye_to_opening(const Render& r, FaceDetection2D& d, std::array<int, 6> ids, double depth_step,
                         const LandmarkParams& params) {
  const auto [a, up1, up2, b, lo2, lo1] = ids;
  const Eigen::Vector2d pa = d.points.row(a).transpose(), pb = d.points.row(b).transpose();
  const double w = (pb - pa).norm();
  if (w < 6) return;  // px: too small an eye to read
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int k : ids) c += d.points.row(k).transpose();
  c /= 6;
  EyeWindow window(r, c, (pb - pa) / w, (0.5 + params.corner_search) * w, 0.7 * w);
  const double front = window.front_depth();
  if (std::isnan(front)) return;
  window.mark_deep(front + depth_step);
  const std::vector<std::pair<int, int>> region = window.pocket(0.4 * w, params.pocket_smoothness * depth_step);
  if (region.empty()) return;
  const PocketOutline outline(window, region);
  if (region.size() < 12 || outline.width() < 0.5 * w || outline.width() > 1.8 * w) return;  // not an eye's opening
  if (window.rim_jump_share(region, params.pocket_smoothness * depth_step) < params.min_rim_jump_share)
    return;  // closed over
  const auto [first, last] = outline.corners(params.corner_height_fraction);
  d.points.row(a) = outline.end_point(first, -1).transpose();
  d.points.row(b) = outline.end_point(last, +1).transpose();
  d.points.row(up1) = outline.lid_point(1.0 / 3, -1).transpose();
  d.points.row(up2) = outline.lid_point(2.0 / 3, -1).transpose();
  d.points.row(lo1) = outline.lid_point(1.0 / 3, +1).transpose();
  d.points.row(lo2) = outline.lid_point(2.0 / 3, +1).transpose();
}

}  // namespace fx::detect::internal
