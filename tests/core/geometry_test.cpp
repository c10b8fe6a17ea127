#include "core/geometry/adjacency.h"
#include "core/geometry/boundary_loops.h"
#include "core/geometry/bounding_box.h"
#include "core/geometry/measures.h"
#include "core/geometry/triangle_bvh.h"
#include "core/geometry/vertex_clustering.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <numbers>
#include <random>
#include <set>

namespace fx {
namespace {

TEST(Measures, CubeAreasAndNormals) {
  const Mesh c = test::cube_mesh();
  const Eigen::VectorXd A = face_areas(c.V, c.F);
  for (int f = 0; f < 12; ++f) EXPECT_DOUBLE_EQ(A(f), 0.5);
  EXPECT_DOUBLE_EQ(surface_area(c.V, c.F), 6.0);
  const Eigen::MatrixX3d N = face_normals(c.V, c.F);
  EXPECT_TRUE(N.row(0).isApprox(Eigen::RowVector3d(0, 0, -1)));
  EXPECT_TRUE(N.row(2).isApprox(Eigen::RowVector3d(0, 0, 1)));
  // Every face normal points away from the cube centre.
  for (int f = 0; f < 12; ++f) {
    const Eigen::RowVector3d centroid = (c.V.row(c.F(f, 0)) + c.V.row(c.F(f, 1)) + c.V.row(c.F(f, 2))) / 3;
    EXPECT_GT(N.row(f).dot(centroid - Eigen::RowVector3d(0.5, 0.5, 0.5)), 0) << f;
  }
  const Eigen::MatrixX3d VN = vertex_normals(c.V, c.F);
  for (int v = 0; v < 8; ++v) {
    EXPECT_NEAR(VN.row(v).norm(), 1.0, 1e-12);
    EXPECT_GT(VN.row(v).dot(c.V.row(v) - Eigen::RowVector3d(0.5, 0.5, 0.5)), 0);
  }
}

TEST(Measures, SphereAreaApproachesAnalytic) {
  const Mesh s = test::sphere_mesh(2.0, 4);
  EXPECT_NEAR(surface_area(s.V, s.F), 4 * std::numbers::pi * 4.0, 0.01 * 16 * std::numbers::pi);
  const Eigen::MatrixX3d VN = vertex_normals(s.V, s.F);
  for (int v = 0; v < s.vertex_count(); ++v)
    EXPECT_GT(VN.row(v).dot(s.V.row(v).normalized()), 0.999);
}

TEST(Measures, EdgeLengths) {
  const Mesh c = test::cube_mesh();
  const Eigen::MatrixX3d L = edge_lengths(c.V, c.F);
  EXPECT_DOUBLE_EQ(L(0, 0), std::sqrt(2.0));  // 0 -> 2 is a diagonal
  EXPECT_DOUBLE_EQ(L(0, 1), 1.0);
}

TEST(BoundingBox, IgnoresNonFinite) {
  Eigen::MatrixX3d V(3, 3);
  V << 0, -1, 2, std::nan(""), 100, 100, 3, 1, -2;
  const BoundingBox b = bounding_box(V);
  EXPECT_EQ(b.min, Eigen::Vector3d(0, -1, -2));
  EXPECT_EQ(b.max, Eigen::Vector3d(3, 1, 2));
  EXPECT_DOUBLE_EQ(b.diagonal(), std::sqrt(9 + 4 + 16.0));
}

TEST(Adjacency, CubeVertexFacesAndNeighbours) {
  const Mesh c = test::cube_mesh();
  const Adjacency vf = vertex_face_adjacency(c.F, 8);
  int total = 0;
  for (int v = 0; v < 8; ++v) {
    for (int f : vf[v]) EXPECT_TRUE((c.F.row(f).array() == v).any());
    total += static_cast<int>(vf[v].size());
  }
  EXPECT_EQ(total, 36);
  const Adjacency vv = vertex_vertex_adjacency(c.F, 8);
  int edges = 0;
  for (int v = 0; v < 8; ++v) edges += static_cast<int>(vv[v].size());
  EXPECT_EQ(edges, 2 * 18);  // 12 cube edges + 6 face diagonals
  EXPECT_EQ(std::vector<int>(vv[0].begin(), vv[0].end()), (std::vector<int>{1, 2, 3, 4, 5}));
}

TEST(BoundaryLoops, ClosedMeshHasNone) {
  const Mesh s = test::sphere_mesh(1, 2);
  EXPECT_TRUE(boundary_loops(s.F).empty());
  const EdgeTopology t = edge_topology(s.F);
  EXPECT_EQ(t.boundary_edges, 0);
  EXPECT_EQ(t.non_manifold_edges, 0);
  EXPECT_EQ(t.interior_edges, s.triangle_count() * 3 / 2);
}

TEST(BoundaryLoops, GridHasOneLoopAroundIt) {
  const Mesh g = test::grid_mesh(5);
  const auto loops = boundary_loops(g.F);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 20u);
  for (int v : loops[0]) {
    const double x = g.V(v, 0), y = g.V(v, 1);
    EXPECT_TRUE(x == 0 || x == 1 || y == 0 || y == 1);
  }
  EXPECT_EQ(edge_topology(g.F).boundary_edges, 20);
}

TEST(BoundaryLoops, CountsNonManifoldEdges) {
  Eigen::MatrixX3d V(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
  Eigen::MatrixX3i F(3, 3);
  F << 0, 1, 2, 1, 0, 3, 0, 1, 4;  // edge 0-1 used three times
  EXPECT_EQ(edge_topology(F).non_manifold_edges, 1);
}

TEST(TriangleBvh, RayHitsSphereAtAnalyticDistance) {
  const Mesh s = test::sphere_mesh(1.0, 4);
  const TriangleBvh bvh(s.V, s.F);
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const auto hit = bvh.intersect(Eigen::Vector3d::Zero(), d);
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->t, 1.0, 0.01);
    // The hit point is the barycentric combination of the triangle's corners.
    const Eigen::Vector3d p = hit->barycentric(0) * s.V.row(s.F(hit->triangle, 0)).transpose() +
                              hit->barycentric(1) * s.V.row(s.F(hit->triangle, 1)).transpose() +
                              hit->barycentric(2) * s.V.row(s.F(hit->triangle, 2)).transpose();
    EXPECT_NEAR((p - hit->t * d).norm(), 0, 1e-12);
    EXPECT_TRUE(bvh.occluded(Eigen::Vector3d::Zero(), d));
    EXPECT_FALSE(bvh.occluded(Eigen::Vector3d::Zero(), d, 0, 0.9));
    EXPECT_FALSE(bvh.occluded(3 * d, d));  // pointing away, outside
  }
}

TEST(TriangleBvh, ClosestHitAmongSeveral) {
  const Mesh a = test::sphere_mesh(1.0, 2), b = test::sphere_mesh(2.0, 2);
  const Mesh both = test::concatenate(a, b);
  const TriangleBvh bvh(both.V, both.F);
  const auto hit = bvh.intersect(Eigen::Vector3d(0, 0, -5), Eigen::Vector3d(0, 0, 1));
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 3.0, 0.05);
  EXPECT_GE(hit->triangle, a.triangle_count());
}

// Branch and bound must return what testing every triangle returns, also on a mesh whose
// triangles differ in size by orders of magnitude and with a filter and a distance limit.
TEST(TriangleBvh, ClosestPointMatchesBruteForceWithFilterAndLimit) {
  Mesh big = test::sphere_mesh(1.0, 4);
  Mesh coarse = test::sphere_mesh(3.0, 0, Eigen::Vector3d(0.5, 0, 0));  // 20 huge triangles
  const Mesh both = test::concatenate(big, coarse);
  const TriangleBvh bvh(both.V, both.F);
  auto even = [](int t) { return t % 2 == 0; };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-4, 4);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    double all = std::numeric_limits<double>::infinity(), filtered = all;
    int all_t = -1;
    for (int t = 0; t < both.triangle_count(); ++t) {
      const double d = closest_point_on_triangle(q, both.V.row(both.F(t, 0)), both.V.row(both.F(t, 1)), both.V.row(both.F(t, 2))).distance;
      if (d < all) all = d, all_t = t;
      if (even(t)) filtered = std::min(filtered, d);
    }
    const ClosestPoint c = bvh.closest(q);
    EXPECT_NEAR(c.distance, all, 1e-12);
    EXPECT_NEAR(closest_point_on_triangle(q, both.V.row(both.F(c.triangle, 0)), both.V.row(both.F(c.triangle, 1)),
                                          both.V.row(both.F(c.triangle, 2))).distance, all, 1e-12) << all_t;
    EXPECT_NEAR((c.point - q).norm(), c.distance, 1e-12);
    const ClosestPoint f = bvh.closest(q, std::numeric_limits<double>::infinity(), even);
    EXPECT_NEAR(f.distance, filtered, 1e-12);
    EXPECT_TRUE(even(f.triangle));
    // A limit below the nearest distance finds nothing; one above it finds the same point.
    EXPECT_EQ(bvh.closest(q, 0.5 * all).triangle, -1);
    EXPECT_NEAR(bvh.closest(q, 1.01 * all).distance, all, 1e-12);
  }
}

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
