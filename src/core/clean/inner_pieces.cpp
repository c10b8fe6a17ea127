#include "core/clean/inner_pieces.h"

#include "core/geometry/bounding_box.h"
#include "core/geometry/measures.h"
#include "core/geometry/sphere_directions.h"
#include "core/geometry/triangle_bvh.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <numeric>

namespace fx {

const char* to_string(PieceFate fate) {
  switch (fate) {
    case PieceFate::Skin: return "skin";
    case PieceFate::Small: return "small";
    case PieceFate::Inside: return "inside";
  }
  return "?";
}

PieceResult classify_pieces(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Components& components,
                            const PieceParams& params) {
  const int n = components.count;
  const Eigen::VectorXd area = face_areas(V, F);
  std::vector<Piece> by_id(n);
  std::vector<std::vector<int>> faces_of(n);
  for (int c = 0; c < n; ++c) by_id[c].component = c;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int c = components.face_component[f];
    Piece& p = by_id[c];
    ++p.triangles;
    p.area += area(f);
    p.centroid += area(f) * (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))).transpose() / 3.0;
    faces_of[c].push_back(static_cast<int>(f));
  }
  // Distinct vertices per component (a vertex may sit on several with ManifoldEdge components).
  std::vector<int> stamp(V.rows(), -1);
  for (int c = 0; c < n; ++c)
    for (int f : faces_of[c])
      for (int k = 0; k < 3; ++k)
        if (stamp[F(f, k)] != c) stamp[F(f, k)] = c, ++by_id[c].vertices;

  PieceResult r;
  r.keep_triangle.assign(F.rows(), false);
  if (n == 0) return r;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return by_id[a].area > by_id[b].area; });
  const int skin = order[0];
  const double skin_area = by_id[skin].area;

  std::unique_ptr<TriangleBvh> skin_bvh;  // built only when some piece needs the openness test
  const std::vector<Eigen::Vector3d> directions = fibonacci_sphere(params.openness_directions);
  const double eps = 1e-9 * bounding_box(V).diagonal();

  for (int c : order) {
    Piece p = by_id[c];
    if (p.area > 0) p.centroid /= p.area;
    p.area_fraction = skin_area > 0 ? p.area / skin_area : 0;
    if (c == skin) {
      p.fate = PieceFate::Skin;
    } else if (p.area_fraction < params.min_skin_area_fraction) {
      p.fate = PieceFate::Small;
    } else {
      if (!skin_bvh) {
        Eigen::MatrixX3i skin_F(faces_of[skin].size(), 3);
        for (std::size_t i = 0; i < faces_of[skin].size(); ++i) skin_F.row(i) = F.row(faces_of[skin][i]);
        skin_bvh = std::make_unique<TriangleBvh>(V, skin_F);
      }
      const auto& fl = faces_of[c];
      const int samples = std::min<int>(params.openness_samples, static_cast<int>(fl.size()));
      int escaped = 0;
      for (int s = 0; s < samples; ++s) {
        const int f = fl[static_cast<std::size_t>(s) * fl.size() / samples];
        const Eigen::Vector3d q = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))).transpose() / 3.0;
        for (const auto& d : directions) escaped += !skin_bvh->occluded(q, d, eps);
      }
      p.openness = static_cast<double>(escaped) / (static_cast<double>(samples) * directions.size());
      p.fate = p.openness >= params.min_openness ? PieceFate::Skin : PieceFate::Inside;
    }
    if (p.fate == PieceFate::Skin)
      for (int f : faces_of[c]) r.keep_triangle[f] = true;
    r.pieces.push_back(p);
  }
  return r;
}

}  // namespace fx
