// Tests of src/core/geometry/loop_subdivision.cpp: one step of Loop subdivision.
#include "core/geometry/loop_subdivision.h"
#include "core/geometry/measures.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace fx {
namespace {

TEST(LoopSubdivision, ASphereGetsFourTimesTheTrianglesCloserToTheSphereAndKeepsItsOrientation) {
  const Mesh s = test::sphere_mesh(1.0, 1);
  const Subdivision d = loop_subdivide(s.V, s.F);
  ASSERT_EQ(d.F.rows(), 4 * s.F.rows());
  ASSERT_EQ(d.V.rows(), s.V.rows() + 3 * s.F.rows() / 2);  // a closed mesh: one new vertex per edge
  ASSERT_EQ(d.origin.size(), static_cast<std::size_t>(d.V.rows()));
  // Loop's surface of an icosahedron-like sphere lies inside it but is rounder: the spread of
  // the vertices' distances from the centre shrinks.
  auto spread = [](const Eigen::MatrixX3d& V) {
    const Eigen::VectorXd r = V.rowwise().norm();
    return r.maxCoeff() - r.minCoeff();
  };
  const Mesh fine = test::sphere_mesh(1.0, 2);  // the same edge split, projected onto the sphere
  EXPECT_LT(spread(d.V), spread(fine.V) + 0.05);
  EXPECT_LT(spread(d.V), 0.1);
  // Outward stays outward: every triangle's normal points away from the centre.
  const Eigen::MatrixX3d n = face_normals(d.V, d.F);
  for (Eigen::Index t = 0; t < d.F.rows(); ++t) {
    const Eigen::Vector3d c = (d.V.row(d.F(t, 0)) + d.V.row(d.F(t, 1)) + d.V.row(d.F(t, 2))).transpose() / 3;
    EXPECT_GT(n.row(t).dot(c), 0) << t;
  }
  // Output triangle 4t + 1 has the input triangle's corner 1 and the new vertices of its two
  // edges at it.
  for (Eigen::Index t = 0; t < s.F.rows(); ++t) {
    EXPECT_EQ(d.F(4 * t + 1, 1), s.F(t, 1));
    const auto& o = d.origin[d.F(4 * t + 1, 0)];
    EXPECT_TRUE((o[0] == s.F(t, 0) && o[1] == s.F(t, 1)) || (o[0] == s.F(t, 1) && o[1] == s.F(t, 0)));
  }
}

TEST(LoopSubdivision, AFlatOpenGridStaysFlatAndItsBorderStaysOnItsEdges) {
  Mesh g = test::grid_mesh(4);  // the unit square in z = 0
  const Subdivision d = loop_subdivide(g.V, g.F);
  EXPECT_LT(d.V.col(2).cwiseAbs().maxCoeff(), 1e-12);
  // Crease vertices follow the border: those made from the edge x = 0 keep x = 0, and so do the
  // old ones on it, but for the corners, which the border's B-spline rule rounds into the square.
  auto corner = [&](int v) { return (g.V(v, 0) == 0 || g.V(v, 0) == 1) && (g.V(v, 1) == 0 || g.V(v, 1) == 1); };
  for (Eigen::Index v = 0; v < d.V.rows(); ++v) {
    const auto& o = d.origin[v];
    if (g.V(o[0], 0) != 0 || g.V(o[1], 0) != 0) continue;
    if (o[0] == o[1] && corner(o[0])) {
      EXPECT_GT(d.V(v, 0), 0.0) << "corner " << v;
      EXPECT_LT(d.V(v, 0), 0.25) << "corner " << v;
    } else {
      EXPECT_NEAR(d.V(v, 0), 0.0, 1e-12) << v;
    }
  }
}

}  // namespace
}  // namespace fx
