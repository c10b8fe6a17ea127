#include "core/deform/seat_lids.h"

#include "core/deform/laplacian.h"
#include "core/geometry/adjacency.h"
#include "core/geometry/edge_path.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <optional>

namespace fx {

Sphere fit_sphere(const std::vector<Eigen::Vector3d>& points) {
  Sphere s;
  if (points.size() < 4) return s;
  Eigen::MatrixX4d A(points.size(), 4);
  Eigen::VectorXd b(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    A.row(i) << 2 * points[i].transpose(), 1.0;
    b(i) = points[i].squaredNorm();
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixX4d> qr(A);
  if (qr.rank() < 4) return s;
  const Eigen::Vector4d x = qr.solve(b);
  const double r2 = x(3) + x.head<3>().squaredNorm();
  if (!(r2 > 0)) return s;
  s.center = x.head<3>();
  s.radius = std::sqrt(r2);
  double sum = 0;
  for (const Eigen::Vector3d& p : points) sum += std::pow((p - s.center).norm() - s.radius, 2);
  s.rms = std::sqrt(sum / static_cast<double>(points.size()));
  return s;
}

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
    const auto& p = eyes[e];
    EyeSeat& seat = r.eyes[e];
    std::vector<int> loop = edge_path_through(rest, vv, {p[0], p[1], p[2], p[3], p[4], p[5], p[0]});
    if (loop.size() < 7) continue;
    loop.pop_back();  // the first corner again
    seat.margin_vertices = static_cast<int>(loop.size());
    // The fissure: the loop's centre on the rest shape (the fitted loop may be crumpled where
    // the slide let it wander), and its axis out of the face (the loop's area vector).
    Eigen::Vector3d center = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::Zero();
    for (int v : loop) center += rest.row(v).transpose();
    center /= static_cast<double>(loop.size());
    for (std::size_t i = 0; i < loop.size(); ++i)
      axis += (rest.row(loop[i]).transpose() - center).cross(rest.row(loop[(i + 1) % loop.size()]).transpose() - center);
    if (axis.norm() == 0) continue;
    axis.normalize();
    // Out of the face: the way from which rays near the centre meet the target's front (several
    // votes: one ray may meet a lash or a hole).
    const auto front_hits = [&](const Eigen::Vector3d& a) {
      int n_front = 0;
      for (int k = -1; k < 6; ++k) {
        const Eigen::Vector3d o = k < 0 ? center : Eigen::Vector3d(center + 0.25 * (rest.row(p[k]).transpose() - center));
        const auto hit = bvh.intersect(o + params.ray_start * a, -a, 0, 4 * params.ray_start);
        if (!hit) continue;
        const Eigen::Vector3i f = target.F().row(hit->triangle);
        const Eigen::Vector3d x0 = target.V().row(f(0)), x1 = target.V().row(f(1)), x2 = target.V().row(f(2));
        n_front += (x1 - x0).cross(x2 - x0).dot(a) > 0;
      }
      return n_front;
    };
    const int forward = front_hits(axis), backward = front_hits(-axis);
    if (forward == 0 && backward == 0) continue;
    if (backward > forward) axis = -axis;
    const auto in_plane = [&](int v) {
      const Eigen::Vector3d d = rest.row(v).transpose() - center;
      return Eigen::Vector3d(d - d.dot(axis) * axis);
    };
    // The target's surface seen through the inner half of the loop: an eyeball or an open socket.
    std::vector<Eigen::Vector3d> origins, eyeball;
    for (int v : loop)
      for (const double s : {0.0, 0.25, 0.5}) origins.push_back(center + s * in_plane(v));
    std::vector<std::optional<Eigen::Vector3d>> seen;
    double recess = 0;
    for (const Eigen::Vector3d& o : origins) {
      seen.push_back(surface_along(bvh, o, axis, params.ray_start));
      if (seen.back()) eyeball.push_back(*seen.back()), recess -= (*seen.back() - center).dot(axis);
    }
    const Sphere sphere = fit_sphere(eyeball);
    seat.center = sphere.center, seat.radius = sphere.radius, seat.rms = sphere.rms;
    if (2 * eyeball.size() < origins.size() || recess > params.max_recess * static_cast<double>(eyeball.size()) ||
        sphere.radius < params.min_radius || sphere.rms > params.max_rms)
      continue;
    // How far a point stands in front of the sphere (outside a convex eyeball, inside the hollow
    // a photogrammetry scan may close the eye with).
    const double side = (sphere.center - center).dot(axis) < 0 ? 1.0 : -1.0;
    const auto in_front = [&](const Eigen::Vector3d& q) { return side * ((q - sphere.center).norm() - sphere.radius); };
    // Each margin vertex to the crease on its side: walking out from the centre along the
    // target's surface towards it, where the surface first rises `rise` in front of the sphere
    // (the lid rising from the eyeball). The crease's distance, as a fraction of the vertex's own,
    // is median-filtered along the loop (a scan's noise, a lash's bump). Tried and not kept: the
    // valley where the surface, having sunk, rises again, and the profile's sharpest bend
    // (docs/algorithms.md).
    const double rise = std::max(params.rise, 3 * sphere.rms);
    const std::size_t m = loop.size();
    std::vector<double> fraction(m, -1);
    for (std::size_t i = 0; i < m; ++i) {
      const Eigen::Vector3d d = in_plane(loop[i]);
      const double reach = d.norm();
      if (reach == 0) continue;
      double inside = -1;
      int missed = 0;  // a scan's small hole is stepped over; three steps in a row end the walk
      for (double t = 0; t <= 1.6 * reach && missed < 3; t += params.step) {
        const auto q = surface_along(bvh, center + t * d / reach, axis, params.ray_start);
        missed = q ? 0 : missed + 1;
        if (!q) continue;
        if (in_front(*q) > rise) {
          if (inside >= 0) fraction[i] = (inside + 0.5 * params.step) / reach;
          break;
        }
        inside = t;
      }
    }
    std::vector<std::pair<int, Eigen::Vector3d>> eye_goals;
    constexpr int kHalfWindow = 3;
    // The inner corner: the one nearer the eyes' midpoint (with one eye, none is known).
    const int inner_corner =
        eyes.size() < 2
            ? -1
            : ((rest.row(p[0]).transpose() - eyes_mid).norm() < (rest.row(p[3]).transpose() - eyes_mid).norm() ? p[0]
                                                                                                               : p[3]);
    const Eigen::Vector3d inner_dir =
        inner_corner < 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(in_plane(inner_corner).normalized());
    const double corner_cos = std::cos(params.corner_sector_deg * std::acos(-1.0) / 180);
    std::size_t eligible = 0;
    for (std::size_t i = 0; i < m; ++i) {
      const Eigen::Vector3d dir = in_plane(loop[i]).normalized();
      if (inner_corner >= 0 && dir.dot(inner_dir) > corner_cos) continue;
      ++eligible;
      std::vector<double> window;
      for (int k = -kHalfWindow; k <= kHalfWindow; ++k) {
        const double f = fraction[(i + m + static_cast<std::size_t>(k + static_cast<int>(m))) % m];
        if (f >= 0) window.push_back(f);
      }
      if (2 * window.size() <= static_cast<std::size_t>(kHalfWindow)) continue;
      std::nth_element(window.begin(), window.begin() + static_cast<std::ptrdiff_t>(window.size() / 2), window.end());
      const double f = window[window.size() / 2];
      if (const auto q = surface_along(bvh, center + f * in_plane(loop[i]), axis, params.ray_start))
        eye_goals.emplace_back(loop[i], *q);
    }
    if (eligible == 0 || 2 * eye_goals.size() < eligible) continue;  // no crease around most of the loop
    seat.seated = true;
    goals.insert(goals.end(), eye_goals.begin(), eye_goals.end());
    // The template's eyeball onto the target's: the inner pieces the rays pass through on the fit
    // (the eyeball and the shells on it, within the ray's first 2 · ray_start) move along the
    // axis by the median gap between the front one and the target's surface.
    if (!inner) inner.emplace(V, F, vv, skin);
    const auto& [pieces, piece_of, inner_F, inner_bvh] = *inner;
    std::vector<int> hits(pieces.size(), 0);
    std::vector<double> gaps;
    std::vector<std::pair<int, double>> fronts;  // (piece, gap) of each ray's first inner hit
    for (std::size_t i = 0; i < origins.size(); ++i) {
      const Eigen::Vector3d o = origins[i] + params.ray_start * axis;
      std::vector<int> met;
      double t_min = 0;
      for (int layer = 0; layer < 4; ++layer) {
        const auto hit = inner_bvh.intersect(o, -axis, t_min, 2 * params.ray_start);
        if (!hit) break;
        const int k = piece_of[inner_F(hit->triangle, 0)];
        if (std::find(met.begin(), met.end(), k) == met.end()) met.push_back(k), ++hits[k];
        if (layer == 0 && seen[i]) fronts.emplace_back(k, (*seen[i] - (o - hit->t * axis)).dot(axis));
        t_min = hit->t + 1e-9 * params.ray_start;
      }
    }
    const auto moves = [&](int k) { return 3 * hits[k] >= static_cast<int>(origins.size()); };
    for (const auto& [k, gap] : fronts)
      if (moves(k)) gaps.push_back(gap);
    std::vector<int> moving;
    for (std::size_t k = 0; k < pieces.size(); ++k)
      if (moves(static_cast<int>(k))) moving.insert(moving.end(), pieces[k].begin(), pieces[k].end());
    if (gaps.empty()) continue;
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
    seat.eyeball_shift = gaps[gaps.size() / 2];
    piece_moves.emplace_back(std::move(moving), seat.eyeball_shift * axis);
  }
  if (!goals.empty()) r.V = move_and_rebuild(F, V, rest, goals, skin, absent, params.rings, r.moved);
  for (const auto& [vertices, shift] : piece_moves)
    for (int v : vertices) r.V.row(v) += shift.transpose();
  return r;
}

}  // namespace fx
