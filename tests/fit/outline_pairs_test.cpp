// Tests of fit/outline_pairs.cpp: outline points paired with a silhouette (landmark marching).
#include "fit/outline_pairs.h"
#include "core/mesh.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace fx::fit {
namespace {

// Outline points of the unit sphere at the origin as a camera at `eye` sees it: rays grazing it
// at `count` points evenly around its contour (the circle where the view ray is tangent).
std::vector<OutlinePoint> sphere_outline(const Eigen::Vector3d& eye, int count) {
  const double d = eye.norm();
  const Eigen::Vector3d axis = eye / d, u = axis.unitOrthogonal(), v = axis.cross(u);
  // Tangent points: on the plane axis · x = 1/d, radius sqrt(1 − 1/d²).
  const double r = std::sqrt(1 - 1 / (d * d));
  std::vector<OutlinePoint> out;
  for (int k = 0; k < count; ++k) {
    const double a = 2 * std::numbers::pi * k / count;
    const Eigen::Vector3d c = axis / d + r * (std::cos(a) * u + std::sin(a) * v);
    out.push_back({"ibug68_" + std::to_string(k), eye, (c - eye).normalized()});
  }
  return out;
}

// A known contour is recovered: a sphere shifted off the one two cameras saw is moved back by the
// translations its outline pairs ask for, pairing anew after each move (as the fit's ICP does).
TEST(OutlinePairs, AShiftedSpheresSilhouetteIsPulledBackOntoTheSeenOutline) {
  const Mesh s = test::sphere_mesh(1.0, 4);
  std::vector<OutlinePoint> outline = sphere_outline(Eigen::Vector3d(0, 0, 10), 17);
  const std::vector<OutlinePoint> side = sphere_outline(Eigen::Vector3d(10, 0, 0), 17);
  outline.insert(outline.end(), side.begin(), side.end());
  const Eigen::RowVector3d shift(0.08, -0.05, 0.06);
  Eigen::MatrixX3d X = s.V.rowwise() + shift;
  const Adjacency faces = vertex_face_adjacency(s.F, s.vertex_count());
  for (int round = 0; round < 30; ++round) {
    const OutlinePairs p = pair_outline(X, s.F, faces, test::all_vertex_ids(s), outline, {.max_distance = 0.3});
    ASSERT_GE(p.vertex.size(), 30u) << "round " << round;
    X.rowwise() += (p.to - p.from).colwise().mean();
  }
  const Eigen::RowVector3d left = X.colwise().mean();  // the sphere's centre (its vertices are even)
  EXPECT_LT(left.norm(), 0.01) << left;
  // Each pair's vertex now lies on its ray, near the point the ray grazes.
  const OutlinePairs p = pair_outline(X, s.F, faces, test::all_vertex_ids(s), outline, {.max_distance = 0.3});
  for (std::size_t i = 0; i < p.vertex.size(); ++i) EXPECT_LT((p.to.row(i) - p.from.row(i)).norm(), 0.05) << i;
  // In the dead zone the silhouette is on the outline as far as a detector can tell: no pair. A
  // sphere shifted by 0.05 across the side camera's view is pulled only to within it.
  EXPECT_TRUE(pair_outline(X, s.F, faces, test::all_vertex_ids(s), outline, {.max_distance = 0.3, .dead_zone = 0.03})
                  .vertex.empty());
  const Eigen::MatrixX3d moved = X.rowwise() + Eigen::RowVector3d(0, 0.05, 0);
  const OutlinePairs dz =
      pair_outline(moved, s.F, faces, test::all_vertex_ids(s), outline, {.max_distance = 0.3, .dead_zone = 0.03});
  ASSERT_FALSE(dz.vertex.empty());
  for (std::size_t i = 0; i < dz.vertex.size(); ++i) {
    const OutlinePoint& o = outline[dz.point[i]];
    const Eigen::Vector3d to = dz.to.row(i).transpose(), v = to - o.eye;
    EXPECT_NEAR((v - o.direction * o.direction.dot(v)).norm(), 0.03, 1e-9) << i;  // left at the dead zone's edge
  }
  // A point whose ray passes farther than the gate from every silhouette vertex is left out.
  std::vector<OutlinePoint> far = {{"far", Eigen::Vector3d(0, 0, 10), Eigen::Vector3d(0.5, 0, -1).normalized()}};
  EXPECT_TRUE(pair_outline(X, s.F, faces, test::all_vertex_ids(s), far, {.max_distance = 0.3}).vertex.empty());
}

// A crop's border is no outline: the points a detector would draw on it are dropped, those on the
// surface's own outline kept.
TEST(OutlinePairs, OutlinePointsOnACropsBorderAreLeftOut) {
  const Mesh s = test::sphere_mesh(1.0, 4);
  const std::vector<OutlinePoint> outline = sphere_outline(Eigen::Vector3d(0, 0, 10), 12);
  auto crop = [&](double z) {  // the sphere's triangles above the plane z
    std::vector<bool> keep(s.F.rows());
    for (Eigen::Index t = 0; t < s.F.rows(); ++t)
      keep[t] = s.V(s.F(t, 0), 2) > z && s.V(s.F(t, 1), 2) > z && s.V(s.F(t, 2), 2) > z;
    return keep_triangles(s, keep);
  };
  // Cut below its outline (z = 0.1), the sphere still shows it: every point is kept.
  const Mesh low = crop(-0.5);
  EXPECT_EQ(outline_on_target(outline, low.V, low.F, {.max_distance = 0.05}).size(), outline.size());
  // Cut above it, what the camera sees end is the border: rays through the rim's points (the rim
  // at z = 0.4 seen from the camera) pass near no silhouette vertex that is not on the border.
  const Mesh high = crop(0.4);
  std::vector<OutlinePoint> rim;
  const Eigen::Vector3d eye(0, 0, 10);
  for (int k = 0; k < 12; ++k) {
    const double a = 2 * std::numbers::pi * k / 12, r = std::sqrt(1 - 0.16);
    rim.push_back({"rim", eye, (Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.4) - eye).normalized()});
  }
  EXPECT_TRUE(outline_on_target(rim, high.V, high.F, {.max_distance = 0.05}).empty());
}

}  // namespace
}  // namespace fx::fit
