#include "fit/skin_triangles.h"

#include "core/geometry/measures.h"

namespace fx::fit {

SkinTriangles skin_triangles(const Eigen::MatrixX3d& rest, const Eigen::MatrixX3i& TF, const std::vector<char>& skin) {
  SkinTriangles s{face_normals(rest, TF), std::vector<char>(TF.rows(), 0)};
  for (Eigen::Index t = 0; t < TF.rows(); ++t) s.checked[t] = skin[TF(t, 0)] && skin[TF(t, 1)] && skin[TF(t, 2)];
  return s;
}

}  // namespace fx::fit
