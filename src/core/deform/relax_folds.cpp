#include "core/deform/relax_folds.h"

#include "core/deform/laplacian.h"
#include "core/geometry/adjacency.h"
#include "core/geometry/measures.h"

#include <Eigen/Geometry>

#include <algorithm>

namespace fx {

namespace {

// Collapsed: the area (|cross|) below this fraction of the longest squared edge.
constexpr double kCollapsedArea = 1e-12;

bool folded_at(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, Eigen::Index t,
               const Eigen::MatrixX3d& reference_normals, double min_dot) {
  const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double scale = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
  const double len = n.norm();
  return len <= kCollapsedArea * scale || n.dot(reference_normals.row(t).transpose()) < min_dot * len;
}

// The local rounds of the relaxation: each round relaxes the region around the folds (their
// vertices and `rings` rings around them) by one Jacobi step and re-tests only the triangles it
// touched (other vertices do not move, so their triangles keep their state).
class LocalRelaxation {
public:
  LocalRelaxation(RelaxResult& r, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                  const Eigen::MatrixX3d& reference_normals, const std::vector<char>& checked,
                  const std::vector<char>& movable, const std::vector<char>& snapped, const SurfaceIndex* target,
                  const RelaxParams& params)
      : r_(r),
        F_(F),
        rest_(rest),
        reference_(reference_normals),
        checked_(checked),
        movable_(movable),
        target_(target),
        params_(params),
        n_(static_cast<int>(r.V.rows())),
        vv_(vertex_vertex_adjacency(F, n_)),
        vf_(vertex_face_adjacency(F, n_)),
        held_(snapped),
        active_(n_, 0),
        face_seen_(F.rows(), 0),
        is_fold_(F.rows(), 0),
        on_triangle_(n_, -1) {}

  const Adjacency& neighbours() const { return vv_; }

  // Runs the rounds from `folds`; returns the folds left.
  std::vector<int> run(std::vector<int> folds) {
    for (int t : folds) is_fold_[t] = 1;
    int rings = 1;
    // Three phases: (0) every snapped vertex held on the target; (1) the corners of the folds
    // still left let off the surface; (2) also the ring around them. Folds the target surface
    // itself forces (closest points out of order along a lid or lip crease) cannot be undone on
    // it. A phase ends when its fold count has not reached a new low for `patience` rounds.
    int phase = 0, best = static_cast<int>(folds.size()), since_best = 0;
    for (int it = 0; it < params_.max_iterations && !folds.empty(); ++it) {
      r_.iterations = it + 1;
      if (it > 0 && it % params_.grow_every == 0) ++rings;
      if (static_cast<int>(folds.size()) < best) {
        best = static_cast<int>(folds.size()), since_best = 0;
      } else if (++since_best >= params_.patience) {
        if (phase == 2) break;
        ++phase;
        best = static_cast<int>(folds.size());
        since_best = 0;
        release(folds, phase == 2);
      }
      select_region(folds, rings);
      step();
      folds = retest(folds);
    }
    return folds;
  }

private:
  // Lets the folds' corners (and with `ring` their neighbours) off the target.
  void release(const std::vector<int>& folds, bool ring) {
    std::vector<int> corners;
    for (int t : folds)
      for (int k = 0; k < 3; ++k) corners.push_back(F_(t, k));
    for (int v : corners) held_[v] = 0;
    if (ring)
      for (int v : corners)
        for (int w : vv_[v]) held_[w] = 0;
  }

  void select_region(const std::vector<int>& folds, int rings) {
    for (int v : region_) active_[v] = 0;
    region_.clear();
    std::vector<int> front;
    for (int t : folds)
      for (int k = 0; k < 3; ++k)
        if (!active_[F_(t, k)]) active_[F_(t, k)] = 1, front.push_back(F_(t, k)), region_.push_back(F_(t, k));
    grow_rings(vv_, std::move(front), rings, [&](int w) {
      if (active_[w]) return false;
      active_[w] = 1;
      region_.push_back(w);
      return true;
    });
  }

  // One region vertex's move: towards its neighbours' centroid plus its Laplacian coordinate in
  // the rest shape; tangential for vertices held on the target (re-projected there), full for
  // free ones, which also irons out folds across the normal.
  Eigen::Vector3d moved(int v) {
    Eigen::Vector3d p = r_.V.row(v).transpose();
    if (!movable_[v] || vv_[v].empty()) return p;
    Eigen::Vector3d c = Eigen::Vector3d::Zero(), rest_c = Eigen::Vector3d::Zero();
    for (int w : vv_[v]) c += r_.V.row(w).transpose(), rest_c += rest_.row(w).transpose();
    c /= static_cast<double>(vv_[v].size());
    rest_c /= static_cast<double>(vv_[v].size());
    c += rest_.row(v).transpose() - rest_c;
    Eigen::Vector3d d = params_.step * (c - p);
    Eigen::Vector3d nv = Eigen::Vector3d::Zero();  // area-weighted, from the incident triangles
    for (int t : vf_[v]) {
      const Eigen::Vector3d a = r_.V.row(F_(t, 0)), b = r_.V.row(F_(t, 1)), cc = r_.V.row(F_(t, 2));
      nv += (b - a).cross(cc - a);
    }
    if (nv.norm() > 0) nv.normalize();
    if (held_[v] && nv.squaredNorm() > 0) d -= nv * nv.dot(d);
    Eigen::Vector3d q = p + d;
    if (held_[v] && target_) {
      const ClosestPoint hit = target_->closest(q, on_triangle_[v]);
      q = hit.point;
      on_triangle_[v] = hit.triangle;
    }
    return q;
  }

  // Jacobi step: every move from the positions of the previous round.
  void step() {
    moves_.resize(region_.size());
    for (std::size_t i = 0; i < region_.size(); ++i) moves_[i] = moved(region_[i]);
    for (std::size_t i = 0; i < region_.size(); ++i) r_.V.row(region_[i]) = moves_[i].transpose();
  }

  // The folds after a step: the triangles it touched re-tested, the others as they were.
  std::vector<int> retest(const std::vector<int>& folds) {
    std::vector<int> touched;
    for (int v : region_)
      for (int t : vf_[v])
        if (!face_seen_[t]) face_seen_[t] = 1, touched.push_back(t);
    for (int t : touched)
      is_fold_[t] = checked_[t] && folded_at(r_.V, F_, t, reference_, params_.min_dot), face_seen_[t] = 0;
    std::vector<int> still;
    for (int t : folds)
      if (is_fold_[t]) still.push_back(t), face_seen_[t] = 1;
    for (int t : touched)
      if (is_fold_[t] && !face_seen_[t]) still.push_back(t), face_seen_[t] = 1;
    for (int t : still) face_seen_[t] = 0;
    std::sort(still.begin(), still.end());
    return still;
  }

  RelaxResult& r_;
  const Eigen::MatrixX3i& F_;
  const Eigen::MatrixX3d& rest_;
  const Eigen::MatrixX3d& reference_;
  const std::vector<char>& checked_;
  const std::vector<char>& movable_;
  const SurfaceIndex* target_;
  const RelaxParams& params_;
  const int n_;
  const Adjacency vv_, vf_;
  std::vector<char> held_;  // vertices kept on the target
  std::vector<char> active_, face_seen_, is_fold_;
  std::vector<int> on_triangle_;  // each held vertex's last closest triangle: the search's hint
  std::vector<int> region_;
  std::vector<Eigen::Vector3d> moves_;
};

// What the local rounds could not undo: growing regions around the folds (1, 2, … rings of
// movable vertices) rebuilt in the rest shape's local form with one sparse solve each (their
// border stays where it is).
std::vector<int> solve_rings(Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Adjacency& vv,
                             const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& reference_normals,
                             const std::vector<char>& checked, const std::vector<char>& movable, std::vector<int> folds,
                             const RelaxParams& params) {
  for (int ring = 1; ring <= params.solve_rings && !folds.empty(); ++ring) {
    std::vector<char> known(V.rows(), 1);
    std::vector<int> corners;
    for (int t : folds)
      for (int k = 0; k < 3; ++k)
        if (movable[F(t, k)] && known[F(t, k)]) known[F(t, k)] = 0, corners.push_back(F(t, k));
    grow_rings(vv, std::move(corners), ring, [&](int w) {
      if (!movable[w] || !known[w]) return false;
      known[w] = 0;
      return true;
    });
    V = laplacian_edit(F, V, known, rest);
    folds = folded_triangles(V, F, reference_normals, checked, params.min_dot);
  }
  return folds;
}

}  // namespace

std::vector<int> folded_triangles(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                  const Eigen::MatrixX3d& reference_normals, const std::vector<char>& checked,
                                  double min_dot) {
  std::vector<int> out;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    if (checked[t] && folded_at(V, F, t, reference_normals, min_dot)) out.push_back(static_cast<int>(t));
  return out;
}

RelaxResult relax_folds(const Eigen::MatrixX3d& V0, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                        const Eigen::MatrixX3d& reference_normals, const std::vector<char>& checked,
                        const std::vector<char>& movable, const std::vector<char>& snapped, const SurfaceIndex* target,
                        const RelaxParams& params) {
  RelaxResult r;
  r.V = V0;
  r.folded_before = static_cast<int>(folded_triangles(r.V, F, reference_normals, checked).size());
  LocalRelaxation local(r, F, rest, reference_normals, checked, movable, snapped, target, params);
  std::vector<int> folds = local.run(folded_triangles(r.V, F, reference_normals, checked, params.min_dot));
  solve_rings(r.V, F, local.neighbours(), rest, reference_normals, checked, movable, std::move(folds), params);
  r.folded_after = static_cast<int>(folded_triangles(r.V, F, reference_normals, checked).size());
  return r;
}

}  // namespace fx
