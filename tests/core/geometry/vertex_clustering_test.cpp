// Tests of src/core/geometry/vertex_clustering.cpp: vertex clustering.
#include "core/geometry/vertex_clustering.h"
#include "core/geometry/adjacency.h"
#include "core/geometry/measures.h"
#include "core/geometry/triangle_bvh.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <numbers>
#include <random>
#include <set>

namespace fx {
namespace {

// A dense sphere (5120 triangles) clustered to about 500: close to that count, every vertex
// within a cell of the sphere, every triangle distinct, nearly all facing outwards (clustering
// may turn a few slivers over: harmless for renders) and the area kept; a target above the
// input's size leaves the mesh as it is (one vertex per cell).
TEST(VertexClustering, CoarseSphereKeepsShapeAndOrientation) {
  const Mesh s = test::sphere_mesh(2.0, 4);
  const ClusteredMesh c = cluster_vertices(s.V, s.F, {.target_triangles = 500});
  EXPECT_GT(c.F.rows(), 250);
  EXPECT_LT(c.F.rows(), 1000);
  for (Eigen::Index v = 0; v < c.V.rows(); ++v) EXPECT_NEAR(c.V.row(v).norm(), 2.0, c.cell);
  std::set<std::array<int, 3>> seen;
  int outward = 0;
  for (Eigen::Index t = 0; t < c.F.rows(); ++t) {
    const Eigen::Vector3d a = c.V.row(c.F(t, 0)), b = c.V.row(c.F(t, 1)), d = c.V.row(c.F(t, 2));
    const Eigen::Vector3d n = (b - a).cross(d - a);
    EXPECT_GT(n.norm(), 0) << t;
    outward += n.dot((a + b + d) / 3) > 0;
    std::array<int, 3> k{c.F(t, 0), c.F(t, 1), c.F(t, 2)};
    std::sort(k.begin(), k.end());
    EXPECT_TRUE(seen.insert(k).second) << t;
  }
  EXPECT_GT(outward, 0.95 * c.F.rows());
  EXPECT_NEAR(surface_area(c.V, c.F), surface_area(s.V, s.F), 0.1 * surface_area(s.V, s.F));
  const ClusteredMesh same = cluster_vertices(s.V, s.F, {.target_triangles = 10 * s.triangle_count()});
  EXPECT_EQ(same.V.rows(), s.V.rows());
  EXPECT_EQ(same.F.rows(), s.F.rows());
}

}  // namespace
}  // namespace fx
