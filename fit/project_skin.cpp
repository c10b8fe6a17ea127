#include "fit/project_skin.h"

#include "core/deform/laplacian.h"
#include "core/geometry/measures.h"

namespace fx::fit {

ProjectionResult project_skin(Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const std::vector<char>& skin,
                              const std::vector<char>& absent, const TargetSurface& target, double iod,
                              const FitParams& params) {
  const ProjectionParams pp = params.projection.in_target_units(iod);
  std::vector<char> movable = skin;  // absent parts are not snapped
  for (std::size_t v = 0; v < movable.size(); ++v) movable[v] = movable[v] && !absent[v];
  ProjectionResult proj =
      project_to_surface(X, vertex_normals(X, TF), movable, target.index, target.normals, target.border, pp);
  const Eigen::Index nv = X.rows();
  Eigen::MatrixX3d delta = Eigen::MatrixX3d::Zero(nv, 3);
  std::vector<char> known(nv, 1);
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (proj.snapped[v])
      delta.row(v) = proj.V.row(v) - X.row(v);
    else if (skin[v])
      known[v] = 0;
  }
  const Eigen::MatrixX3d filled = harmonic_fill(TF, delta, known);
  for (Eigen::Index v = 0; v < nv; ++v)
    if (skin[v]) X.row(v) += filled.row(v);
  return proj;
}

}  // namespace fx::fit
