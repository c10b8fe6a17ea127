// Tests of src/core/geometry/mirror_symmetry.cpp: the plane of mirror symmetry from a guess.
#include "core/geometry/mirror_symmetry.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace fx {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A lumpy sphere mirror-symmetric about x = 0 only: its radius grows with y, with y·z and with x²
// (even in x, odd in y and z), so no other plane through the centre maps it onto itself.
Mesh lumpy_head() {
  Mesh m = test::sphere_mesh(1.0, 4);
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const Eigen::Vector3d p = m.V.row(v).transpose();
    m.V.row(v) = (p * (1.0 + 0.2 * p.y() + 0.15 * p.y() * p.z() + 0.25 * p.x() * p.x())).transpose();
  }
  return m;
}

double degrees_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDeg;
}

TEST(MirrorSymmetry, TheRightPlaneStaysWhereItIs) {
  const Mesh m = lumpy_head();
  const TriangleBvh bvh(m.V, m.F);
  const MirrorPlane p = mirror_symmetry_plane(m.V, bvh, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(),
                                              {.radius = 2.0, .gate = 0.3, .midline = 0.05});
  EXPECT_GT(p.rounds, 0);
  EXPECT_GT(p.pairs, 100);
  EXPECT_LT(degrees_between(p.normal, Eigen::Vector3d::UnitX()), 0.05);
  EXPECT_NEAR(p.offset, 0.0, 1e-3);
}

TEST(MirrorSymmetry, AGuessTurnedAndShiftedOffThePlaneIsBroughtBack) {
  const Mesh m = lumpy_head();
  const TriangleBvh bvh(m.V, m.F);
  const Eigen::Vector3d guess =
      Eigen::AngleAxisd(8 * kDeg, Eigen::Vector3d(0, 1, 1).normalized()) * Eigen::Vector3d::UnitX();
  ASSERT_GT(degrees_between(guess, Eigen::Vector3d::UnitX()), 7.9);
  const MirrorPlane p = mirror_symmetry_plane(m.V, bvh, Eigen::Vector3d(0.06, 0, 0), guess,
                                              {.radius = 2.0, .gate = 0.3, .midline = 0.05, .rounds = 20});
  EXPECT_LT(degrees_between(p.normal, Eigen::Vector3d::UnitX()), 0.5);
  EXPECT_NEAR(p.offset, 0.0, 0.01);
}

TEST(MirrorSymmetry, TheFoundPlaneMovesWithTheSurface) {
  // Equivariance: the same surface turned and moved gives the same plane turned and moved.
  const Mesh m = lumpy_head();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(35 * kDeg, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(5, -2, 1);
  Mesh moved = m;
  moved.V = (m.V * R.transpose()).rowwise() + t.transpose();
  const TriangleBvh bvh(m.V, m.F), moved_bvh(moved.V, moved.F);
  const Eigen::Vector3d guess = Eigen::AngleAxisd(5 * kDeg, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitX();
  const MirrorParams params{.radius = 2.0, .gate = 0.3, .midline = 0.05, .rounds = 20};
  const MirrorPlane a = mirror_symmetry_plane(m.V, bvh, Eigen::Vector3d::Zero(), guess, params);
  const MirrorPlane b = mirror_symmetry_plane(moved.V, moved_bvh, t, R * guess, params);
  EXPECT_LT(degrees_between(b.normal, R * a.normal), 0.2);
  EXPECT_NEAR(b.offset, a.offset + (R * a.normal).dot(t), 0.01);
}

TEST(MirrorSymmetry, TooFewPairsLeaveTheGuess) {
  // A gate no mirrored point can meet: no round runs, the guess comes back.
  const Mesh m = lumpy_head();
  const TriangleBvh bvh(m.V, m.F);
  const Eigen::Vector3d guess = Eigen::Vector3d(1, 0.1, 0).normalized();
  const MirrorPlane p = mirror_symmetry_plane(m.V, bvh, Eigen::Vector3d(0.5, 0, 0), guess, {.radius = 2.0, .gate = 1e-9});
  EXPECT_EQ(p.rounds, 0);
  EXPECT_LT(degrees_between(p.normal, guess), 1e-9);
  EXPECT_NEAR(p.offset, guess.dot(Eigen::Vector3d(0.5, 0, 0)), 1e-12);
}

TEST(MirrorPartners, EachVertexOfASymmetricMeshFindsItsImageWhereverThePlaneLies) {
  // The lumpy head turned and moved, with its plane: every vertex's partner is its reflection,
  // and the partner's partner is the vertex itself.
  Mesh m = lumpy_head();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(35 * kDeg, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(5, -2, 1);
  m.V = (m.V * R.transpose()).rowwise() + t.transpose();
  MirrorPlane plane;
  plane.normal = R * Eigen::Vector3d::UnitX();
  plane.offset = plane.normal.dot(t);
  const std::vector<int> partner = mirror_partners(SurfaceIndex(m.V, m.F), plane, 1e-6);
  ASSERT_EQ(partner.size(), static_cast<std::size_t>(m.V.rows()));
  int on_plane = 0;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    ASSERT_GE(partner[v], 0) << v;
    EXPECT_EQ(partner[partner[v]], v);
    const Eigen::Vector3d p = m.V.row(v).transpose();
    EXPECT_LT((m.V.row(partner[v]).transpose() - plane.reflect(p)).norm(), 1e-9);
    on_plane += partner[v] == v;
  }
  EXPECT_GT(on_plane, 0);               // the midline maps onto itself ...
  EXPECT_LT(on_plane, m.V.rows() / 4);  // ... and only the midline
}

TEST(MirrorPartners, AVertexMovedOffItsImageHasNoPartnerAndNeitherHasItsImage) {
  Mesh m = lumpy_head();
  const MirrorPlane plane;  // x = 0
  int v = 0;                // a vertex well off the plane
  while (std::abs(m.V(v, 0)) < 0.3) ++v;
  const int image = mirror_partners(SurfaceIndex(m.V, m.F), plane, 1e-6)[v];
  ASSERT_GE(image, 0);
  ASSERT_NE(image, v);
  m.V.row(v) += Eigen::RowVector3d(0, 0.01, 0);
  const std::vector<int> partner = mirror_partners(SurfaceIndex(m.V, m.F), plane, 1e-3);
  EXPECT_EQ(partner[v], -1);
  EXPECT_EQ(partner[image], -1);
  // With a tolerance beyond the move they find each other again.
  EXPECT_EQ(mirror_partners(SurfaceIndex(m.V, m.F), plane, 0.02)[v], image);
}

}  // namespace
}  // namespace fx
