#include "core/geometry/fit_sphere.h"

#include <Eigen/Dense>

#include <cmath>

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

}  // namespace fx
