#include "core/clean/orient_faces.h"

#include "core/geometry/adjacency.h"
#include "core/geometry/bounding_box.h"
#include "core/geometry/measures.h"
#include "core/geometry/sphere_directions.h"
#include "core/geometry/triangle_bvh.h"

#include <Eigen/Geometry>

#include <memory>
#include <queue>

namespace fx {

namespace {

// Triangles whose winding is to be reversed so that each agrees with its neighbours: a
// breadth-first walk over the manifold edges of each piece to orient, then, per piece, the
// smaller part (by area) is the one turned.
std::vector<char> consistency_flips(const Eigen::MatrixX3i& F, const Components& components, const std::vector<char>& orient,
                                    const std::vector<ManifoldEdge>& edges, const Eigen::VectorXd& area) {
  const Eigen::Index nf = F.rows();
  std::vector<std::vector<std::pair<int, bool>>> across(nf);  // neighbour, same direction
  for (const ManifoldEdge& e : edges)
    across[e.t].emplace_back(e.u, e.same_direction), across[e.u].emplace_back(e.t, e.same_direction);
  std::vector<char> flip(nf, 0), seen(nf, 0);
  std::vector<double> flipped_area(components.count, 0.0), total_area(components.count, 0.0);
  for (Eigen::Index seed = 0; seed < nf; ++seed) {
    if (seen[seed] || !orient[components.face_component[seed]]) continue;
    std::queue<int> queue;
    queue.push(static_cast<int>(seed));
    seen[seed] = 1;
    while (!queue.empty()) {
      const int t = queue.front();
      queue.pop();
      for (const auto& [u, same] : across[t]) {
        if (seen[u]) continue;
        seen[u] = 1;
        flip[u] = flip[t] != same;  // a neighbour running the same way must turn (unless t did)
        queue.push(u);
      }
    }
  }
  for (Eigen::Index t = 0; t < nf; ++t) {
    const int c = components.face_component[t];
    total_area[c] += area(t);
    if (flip[t]) flipped_area[c] += area(t);
  }
  for (Eigen::Index t = 0; t < nf; ++t) {
    const int c = components.face_component[t];
    if (orient[c] && flipped_area[c] > 0.5 * total_area[c]) flip[t] = !flip[t];
  }
  return flip;
}

void reverse(Eigen::MatrixX3i& F, Eigen::Index t) { std::swap(F(t, 1), F(t, 2)); }

// Six times the signed volume enclosed by the triangles `faces` (positive when wound outward).
double signed_volume6(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const std::vector<int>& faces) {
  double sum = 0;
  for (int t : faces) sum += V.row(F(t, 0)).dot(V.row(F(t, 1)).cross(V.row(F(t, 2))));
  return sum;
}

// Of the rays leaving sample triangles of `faces` on their front (normal) side, and of those on
// their back side, the fraction that escape the mesh: front minus back.
double front_escape_advantage(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const std::vector<int>& faces,
                              const TriangleBvh& bvh, const std::vector<Eigen::Vector3d>& directions, int samples,
                              double eps) {
  const int n = std::min<int>(samples, static_cast<int>(faces.size()));
  int front = 0, front_escaped = 0, back = 0, back_escaped = 0;
  for (int s = 0; s < n; ++s) {
    const int t = faces[static_cast<std::size_t>(s) * faces.size() / n];
    const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
    const Eigen::Vector3d normal = (b - a).cross(c - a);
    if (normal.squaredNorm() == 0) continue;
    const Eigen::Vector3d q = (a + b + c) / 3.0;
    for (const Eigen::Vector3d& d : directions) {
      const bool escaped = !bvh.occluded(q, d, eps);
      if (d.dot(normal) > 0)
        ++front, front_escaped += escaped;
      else
        ++back, back_escaped += escaped;
    }
  }
  return (front ? static_cast<double>(front_escaped) / front : 0) - (back ? static_cast<double>(back_escaped) / back : 0);
}

}  // namespace

OrientResult orient_outward(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Components& components,
                            const std::vector<char>& orient, const OrientParams& params) {
  OrientResult r;
  Eigen::MatrixX3i oriented = F;
  const std::vector<ManifoldEdge> edges = manifold_edges(F);
  const Eigen::VectorXd area = face_areas(V, F);
  r.turned = consistency_flips(F, components, orient, edges, area);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    if (r.turned[t]) reverse(oriented, t), ++r.turned_for_consistency;

  // Outward, piece by piece: closed pieces (every edge manifold) by their volume, open ones by rays.
  std::vector<std::vector<int>> faces_of(components.count);
  for (Eigen::Index t = 0; t < F.rows(); ++t) faces_of[components.face_component[t]].push_back(static_cast<int>(t));
  std::vector<int> manifold_count(components.count, 0);
  for (const ManifoldEdge& e : edges) ++manifold_count[components.face_component[e.t]];
  std::unique_ptr<TriangleBvh> bvh;  // of the whole mesh, built when an open piece needs it
  const std::vector<Eigen::Vector3d> directions = fibonacci_sphere(params.directions);
  const double eps = 1e-9 * bounding_box(V).diagonal();
  for (int c = 0; c < components.count; ++c) {
    if (!orient[c] || faces_of[c].empty()) continue;
    const bool closed = 2 * static_cast<std::size_t>(manifold_count[c]) == 3 * faces_of[c].size();
    bool inward = false;
    if (closed) {
      inward = signed_volume6(V, oriented, faces_of[c]) < 0;
    } else {
      if (!bvh) bvh = std::make_unique<TriangleBvh>(V, oriented, params.threads);
      inward = front_escape_advantage(V, oriented, faces_of[c], *bvh, directions, params.samples, eps) < 0;
    }
    if (!inward) continue;
    for (int t : faces_of[c]) reverse(oriented, t), r.turned[t] = !r.turned[t];
    r.turned_outward += static_cast<int>(faces_of[c].size());
    ++r.pieces_turned_outward;
  }
  // The same edges in the oriented triangles: an edge's two triangles run alike when they did
  // before and neither or both were turned, or when they did not and exactly one was.
  for (const ManifoldEdge& e : edges)
    if (e.same_direction == (r.turned[e.t] == r.turned[e.u]) && orient[components.face_component[e.t]])
      ++r.inconsistent_edges;
  return r;
}

}  // namespace fx
