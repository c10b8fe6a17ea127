#include "core/geometry/silhouette.h"

#include <Eigen/Geometry>

namespace fx {

std::vector<int> silhouette_vertices(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Adjacency& vertex_faces,
                                     const Eigen::Vector3d& eye, const std::vector<int>& candidates) {
  // A triangle faces the eye when the eye lies on its outer side (counter-clockwise = outward);
  // only the candidates' triangles are judged.
  std::vector<signed char> facing(F.rows(), 0);  // 0 not judged yet, 1 towards, -1 away
  auto faces_eye = [&](int t) {
    if (facing[t] == 0) {
      const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
      facing[t] = (b - a).cross(c - a).dot(eye - a) > 0 ? 1 : -1;
    }
    return facing[t] > 0;
  };
  std::vector<int> out;
  for (int v : candidates) {
    bool towards = false, away = false;
    for (int t : vertex_faces[v]) (faces_eye(t) ? towards : away) = true;
    if (towards && away) out.push_back(v);
  }
  return out;
}

}  // namespace fx
