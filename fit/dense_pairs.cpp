#include "fit/dense_pairs.h"

#include "core/deform/project_to_surface.h"
#include "core/deform/rbf_warp.h"
#include "core/geometry/measures.h"

namespace fx::fit {

TargetSurface::TargetSurface(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const SurfaceIndex* given)
    : own(given ? nullptr : std::make_unique<const SurfaceIndex>(V, F)),
      index(given ? *given : *own),
      normals(face_normals(V, F)),
      border(border_triangles(F)) {}

Pairs dense_pairs(const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& N, const std::vector<int>& candidates,
                  const TargetSurface& target, double gate) {
  ProjectionParams p;
  p.max_distance = gate;
  Eigen::MatrixX3d Xs(candidates.size(), 3), Ns(candidates.size(), 3);
  for (std::size_t i = 0; i < candidates.size(); ++i) Xs.row(i) = X.row(candidates[i]), Ns.row(i) = N.row(candidates[i]);
  const std::vector<char> all(candidates.size(), 1);
  const ProjectionResult pr = project_to_surface(Xs, Ns, all, target.index, target.normals, target.border, p);
  Pairs out;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (pr.snapped[i]) out.index.push_back(candidates[i]);
  out.from.resize(out.index.size(), 3);
  out.to.resize(out.index.size(), 3);
  for (std::size_t k = 0, i = 0; i < candidates.size(); ++i)
    if (pr.snapped[i]) out.from.row(k) = Xs.row(i), out.to.row(k) = pr.V.row(i), ++k;
  return out;
}

std::vector<int> spread_on_template(const Eigen::MatrixX3d& TV, const std::vector<int>& ids, int count) {
  Eigen::MatrixX3d P(ids.size(), 3);
  for (std::size_t i = 0; i < ids.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = TV.row(ids[i]);
  std::vector<int> out;
  for (int i : farthest_point_sample(P, count)) out.push_back(ids[i]);
  return out;
}

}  // namespace fx::fit
