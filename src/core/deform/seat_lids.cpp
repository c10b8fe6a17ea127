#include "core/deform/seat_lids.h"

#include "core/deform/laplacian.h"
#include "core/geometry/adjacency.h"
#include "core/geometry/edge_path.h"
#include "core/geometry/median.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <optional>

namespace fx {

namespace {

// The front-most surface point along −axis through `p` (rays start `start` in front of it).
std::optional<Eigen::Vector3d> surface_along(const TriangleBvh& bvh, const Eigen::Vector3d& p, const Eigen::Vector3d& axis,
                                             double start) {
  const Eigen::Vector3d origin = p + start * axis;
  const auto hit = bvh.intersect(origin, -axis, 0, 4 * start);
  if (!hit) return std::nullopt;
  return origin - hit->t * axis;
}

// The template's inner pieces (vertices not in `skin`) as fitted: each vertex's piece, and a
// hierarchy over their triangles.
struct InnerPieces {
  std::vector<std::vector<int>> pieces;
  std::vector<int> piece_of;
  Eigen::MatrixX3i F;
  TriangleBvh bvh;
  InnerPieces(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& all_F, const Adjacency& vv, const std::vector<char>& skin)
      : F(inner_triangles(all_F, skin)), bvh(V, F) {
    std::vector<char> inner(skin.size(), 0);
    for (std::size_t v = 0; v < skin.size(); ++v) inner[v] = !skin[v];
    pieces = marked_pieces(vv, inner);
    piece_of.assign(skin.size(), -1);
    for (std::size_t k = 0; k < pieces.size(); ++k)
      for (int v : pieces[k]) piece_of[v] = static_cast<int>(k);
  }
  static Eigen::MatrixX3i inner_triangles(const Eigen::MatrixX3i& all_F, const std::vector<char>& skin) {
    std::vector<Eigen::Index> kept;
    for (Eigen::Index t = 0; t < all_F.rows(); ++t)
      if (!skin[all_F(t, 0)] && !skin[all_F(t, 1)] && !skin[all_F(t, 2)]) kept.push_back(t);
    Eigen::MatrixX3i out(static_cast<Eigen::Index>(kept.size()), 3);
    for (std::size_t i = 0; i < kept.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = all_F.row(kept[i]);
    return out;
  }
};

// 1. The margin loop through the six points on the rest shape (the fitted loop may be crumpled
// where the slide let it wander), its centre, and its axis out of the face.
struct Fissure {
  std::vector<int> loop;
  Eigen::Vector3d center = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::Zero();
  //! A vertex's offset from the centre across the axis (in the loop's plane).
  Eigen::Vector3d in_plane(const Eigen::MatrixX3d& rest, int v) const {
    const Eigen::Vector3d d = rest.row(v).transpose() - center;
    return d - d.dot(axis) * axis;
  }
};

// The margin's closed edge path through the six points, each vertex once; empty when none.
std::vector<int> margin_loop(const Eigen::MatrixX3d& rest, const Adjacency& vv, const std::array<int, 6>& p) {
  std::vector<int> loop = edge_path_through(rest, vv, {p[0], p[1], p[2], p[3], p[4], p[5], p[0]});
  if (loop.size() < 7) return {};
  loop.pop_back();  // the first corner again
  return loop;
}

std::optional<Fissure> fissure_of(std::vector<int> margin, const Eigen::MatrixX3d& rest, const std::array<int, 6>& p,
                                  const SurfaceIndex& target, const LidSeatParams& params) {
  Fissure f;
  f.loop = std::move(margin);
  const std::vector<int>& loop = f.loop;
  // The axis: the loop's area vector.
  for (int v : loop) f.center += rest.row(v).transpose();
  f.center /= static_cast<double>(loop.size());
  for (std::size_t i = 0; i < loop.size(); ++i)
    f.axis += (rest.row(loop[i]).transpose() - f.center).cross(rest.row(loop[(i + 1) % loop.size()]).transpose() - f.center);
  if (f.axis.norm() == 0) return std::nullopt;
  f.axis.normalize();
  // Out of the face: the way from which rays near the centre meet the target's front (several
  // votes: one ray may meet a lash or a hole).
  const TriangleBvh& bvh = target.bvh();
  const auto front_hits = [&](const Eigen::Vector3d& a) {
    int n_front = 0;
    for (int k = -1; k < 6; ++k) {
      const Eigen::Vector3d o =
          k < 0 ? f.center : Eigen::Vector3d(f.center + 0.25 * (rest.row(p[k]).transpose() - f.center));
      const auto hit = bvh.intersect(o + params.ray_start * a, -a, 0, 4 * params.ray_start);
      if (!hit) continue;
      const Eigen::Vector3i t = target.F().row(hit->triangle);
      const Eigen::Vector3d x0 = target.V().row(t(0)), x1 = target.V().row(t(1)), x2 = target.V().row(t(2));
      n_front += (x1 - x0).cross(x2 - x0).dot(a) > 0;
    }
    return n_front;
  };
  const int forward = front_hits(f.axis), backward = front_hits(-f.axis);
  if (forward == 0 && backward == 0) return std::nullopt;
  if (backward > forward) f.axis = -f.axis;
  return f;
}

// 2. The target's surface seen through the inner half of the loop, and the sphere through it:
// an eyeball, or an open socket (too deep, too small, too rough: not closed over).
struct SeenEye {
  std::vector<Eigen::Vector3d> origins;
  std::vector<std::optional<Eigen::Vector3d>> seen;  //!< per origin: the surface along −axis
  Sphere sphere;
  bool closed_over = false;
};

SeenEye eyeball_sphere(const Fissure& f, const Eigen::MatrixX3d& rest, const TriangleBvh& bvh, const LidSeatParams& params) {
  SeenEye e;
  std::vector<Eigen::Vector3d> eyeball;
  for (int v : f.loop)
    for (const double s : {0.0, 0.25, 0.5}) e.origins.push_back(f.center + s * f.in_plane(rest, v));
  double recess = 0;
  for (const Eigen::Vector3d& o : e.origins) {
    e.seen.push_back(surface_along(bvh, o, f.axis, params.ray_start));
    if (e.seen.back()) eyeball.push_back(*e.seen.back()), recess -= (*e.seen.back() - f.center).dot(f.axis);
  }
  e.sphere = fit_sphere(eyeball);
  e.closed_over =
      !(2 * eyeball.size() < e.origins.size() || recess > params.max_recess * static_cast<double>(eyeball.size()) ||
        e.sphere.radius < params.min_radius || e.sphere.rms > params.max_rms);
  return e;
}

// 3. Each margin vertex to the crease on its side: walking out from the centre along the target's
// surface towards it, where the surface first rises `rise` in front of the sphere (the lid rising
// from the eyeball; outside a convex eyeball, inside the hollow a photogrammetry scan may close
// the eye with). Per loop vertex: the crease's distance as a fraction of the vertex's own, −1
// where none was found. Tried and not kept: the valley where the surface, having sunk, rises
// again, and the profile's sharpest bend (docs/algorithms.md).
std::vector<double> crease_fractions(const Fissure& f, const Eigen::MatrixX3d& rest, const Sphere& sphere,
                                     const TriangleBvh& bvh, const LidSeatParams& params) {
  const double side = (sphere.center - f.center).dot(f.axis) < 0 ? 1.0 : -1.0;
  const auto in_front = [&](const Eigen::Vector3d& q) { return side * ((q - sphere.center).norm() - sphere.radius); };
  const double rise = std::max(params.rise, 3 * sphere.rms);
  std::vector<double> fraction(f.loop.size(), -1);
  for (std::size_t i = 0; i < f.loop.size(); ++i) {
    const Eigen::Vector3d d = f.in_plane(rest, f.loop[i]);
    const double reach = d.norm();
    if (reach == 0) continue;
    double inside = -1;
    int missed = 0;  // a scan's small hole is stepped over; three steps in a row end the walk
    for (double t = 0; t <= 1.6 * reach && missed < 3; t += params.step) {
      const auto q = surface_along(bvh, f.center + t * d / reach, f.axis, params.ray_start);
      missed = q ? 0 : missed + 1;
      if (!q) continue;
      if (in_front(*q) > rise) {
        if (inside >= 0) fraction[i] = (inside + 0.5 * params.step) / reach;
        break;
      }
      inside = t;
    }
  }
  return fraction;
}

// 4. The crease fractions median-filtered along the loop (a scan's noise, a lash's bump), each
// margin vertex's goal the surface point there; not in the inner corner's sector
// (LidSeatParams::corner_sector_deg around `inner_corner`, −1: none known).
struct CreaseGoals {
  std::vector<std::pair<int, Eigen::Vector3d>> goals;
  std::size_t eligible = 0;  //!< loop vertices outside the inner corner's sector
};

CreaseGoals crease_goals(const Fissure& f, const Eigen::MatrixX3d& rest, const std::vector<double>& fraction,
                         int inner_corner, const TriangleBvh& bvh, const LidSeatParams& params) {
  constexpr int kHalfWindow = 3;
  CreaseGoals out;
  const std::size_t m = f.loop.size();
  const Eigen::Vector3d inner_dir =
      inner_corner < 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(f.in_plane(rest, inner_corner).normalized());
  const double corner_cos = std::cos(params.corner_sector_deg * std::acos(-1.0) / 180);
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::Vector3d dir = f.in_plane(rest, f.loop[i]).normalized();
    if (inner_corner >= 0 && dir.dot(inner_dir) > corner_cos) continue;
    ++out.eligible;
    std::vector<double> window;
    for (int k = -kHalfWindow; k <= kHalfWindow; ++k) {
      const double x = fraction[(i + m + static_cast<std::size_t>(k + static_cast<int>(m))) % m];
      if (x >= 0) window.push_back(x);
    }
    if (2 * window.size() <= static_cast<std::size_t>(kHalfWindow)) continue;
    const double x = median(std::move(window));
    if (const auto q = surface_along(bvh, f.center + x * f.in_plane(rest, f.loop[i]), f.axis, params.ray_start))
      out.goals.emplace_back(f.loop[i], *q);
  }
  return out;
}

// 5. The template's eyeball onto the target's: the inner pieces the rays pass through on the fit
// (the eyeball and the shells on it, within the ray's first 2 · ray_start) move along the axis
// by the median gap between the front one and the target's surface. Nullopt without a gap.
struct EyeballShift {
  std::vector<int> moving;
  double shift = 0;
};

std::optional<EyeballShift> eyeball_shift(const InnerPieces& inner, const SeenEye& eye, const Fissure& f,
                                          const LidSeatParams& params) {
  const auto& [pieces, piece_of, inner_F, inner_bvh] = inner;
  std::vector<int> hits(pieces.size(), 0);
  std::vector<double> gaps;
  std::vector<std::pair<int, double>> fronts;  // (piece, gap) of each ray's first inner hit
  for (std::size_t i = 0; i < eye.origins.size(); ++i) {
    const Eigen::Vector3d o = eye.origins[i] + params.ray_start * f.axis;
    std::vector<int> met;
    double t_min = 0;
    for (int layer = 0; layer < 4; ++layer) {
      const auto hit = inner_bvh.intersect(o, -f.axis, t_min, 2 * params.ray_start);
      if (!hit) break;
      const int k = piece_of[inner_F(hit->triangle, 0)];
      if (std::find(met.begin(), met.end(), k) == met.end()) met.push_back(k), ++hits[k];
      if (layer == 0 && eye.seen[i]) fronts.emplace_back(k, (*eye.seen[i] - (o - hit->t * f.axis)).dot(f.axis));
      t_min = hit->t + 1e-9 * params.ray_start;
    }
  }
  const auto moves = [&](int k) { return 3 * hits[k] >= static_cast<int>(eye.origins.size()); };
  for (const auto& [k, gap] : fronts)
    if (moves(k)) gaps.push_back(gap);
  EyeballShift out;
  for (std::size_t k = 0; k < pieces.size(); ++k)
    if (moves(static_cast<int>(k))) out.moving.insert(out.moving.end(), pieces[k].begin(), pieces[k].end());
  if (gaps.empty()) return std::nullopt;
  out.shift = median(std::move(gaps));
  return out;
}

// The inner corner of eye `p`: the one nearer the eyes' midpoint (−1 with one eye: none known).
int inner_corner_of(const std::array<int, 6>& p, const Eigen::MatrixX3d& rest, const Eigen::Vector3d& eyes_mid,
                    std::size_t eye_count) {
  if (eye_count < 2) return -1;
  return (rest.row(p[0]).transpose() - eyes_mid).norm() < (rest.row(p[3]).transpose() - eyes_mid).norm() ? p[0] : p[3];
}

}  // namespace

LidSeating seat_lids(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                     const std::vector<char>& skin, const std::vector<char>& absent,
                     const std::vector<std::array<int, 6>>& eyes, const SurfaceIndex& target, const LidSeatParams& params) {
  LidSeating r{V, std::vector<EyeSeat>(eyes.size()), {}};
  const auto n = static_cast<int>(V.rows());
  const Adjacency vv = vertex_vertex_adjacency(F, n);
  const TriangleBvh& bvh = target.bvh();
  std::optional<InnerPieces> inner;  // built for the first eye seated: most targets have none
  std::vector<std::pair<int, Eigen::Vector3d>> goals;
  std::vector<std::pair<std::vector<int>, Eigen::Vector3d>> piece_moves;
  Eigen::Vector3d eyes_mid = Eigen::Vector3d::Zero();
  for (const auto& eye : eyes)
    for (int v : eye) eyes_mid += rest.row(v).transpose() / static_cast<double>(6 * eyes.size());
  for (std::size_t e = 0; e < eyes.size(); ++e) {
    EyeSeat& seat = r.eyes[e];
    std::vector<int> loop = margin_loop(rest, vv, eyes[e]);
    if (loop.empty()) continue;
    seat.margin_vertices = static_cast<int>(loop.size());
    const std::optional<Fissure> fissure = fissure_of(std::move(loop), rest, eyes[e], target, params);
    if (!fissure) continue;
    const SeenEye eye = eyeball_sphere(*fissure, rest, bvh, params);
    seat.center = eye.sphere.center, seat.radius = eye.sphere.radius, seat.rms = eye.sphere.rms;
    if (!eye.closed_over) continue;
    const std::vector<double> fraction = crease_fractions(*fissure, rest, eye.sphere, bvh, params);
    const CreaseGoals crease =
        crease_goals(*fissure, rest, fraction, inner_corner_of(eyes[e], rest, eyes_mid, eyes.size()), bvh, params);
    if (crease.eligible == 0 || 2 * crease.goals.size() < crease.eligible) continue;  // no crease around most of it
    seat.seated = true;
    goals.insert(goals.end(), crease.goals.begin(), crease.goals.end());
    if (!inner) inner.emplace(V, F, vv, skin);
    if (std::optional<EyeballShift> shift = eyeball_shift(*inner, eye, *fissure, params)) {
      seat.eyeball_shift = shift->shift;
      piece_moves.emplace_back(std::move(shift->moving), shift->shift * fissure->axis);
    }
  }
  if (!goals.empty()) r.V = move_and_rebuild(F, V, rest, goals, skin, absent, params.rings, r.moved);
  for (const auto& [vertices, shift] : piece_moves)
    for (int v : vertices) r.V.row(v) += shift.transpose();
  return r;
}

}  // namespace fx
