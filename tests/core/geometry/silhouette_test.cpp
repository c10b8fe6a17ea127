// Tests of src/core/geometry/silhouette.cpp: the contour generator seen from a camera.
#include "core/geometry/silhouette.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx {
namespace {

// Seen from (0, 0, 10) the unit sphere turns away on the circle z = 1/10.
TEST(Silhouette, ASpheresContourGeneratorIsTheCircleWhereItsViewRaysGrazeIt) {
  const Mesh s = test::sphere_mesh(1.0, 4);
  const Eigen::Vector3d eye(0, 0, 10);
  const std::vector<int> sil =
      silhouette_vertices(s.V, s.F, vertex_face_adjacency(s.F, s.vertex_count()), eye, test::all_vertex_ids(s));
  ASSERT_GT(sil.size(), 20u);
  for (int v : sil) EXPECT_NEAR(s.V(v, 2), 0.1, 0.06) << v;  // the plane z = 1/10, within a facet
  // Only candidates are judged: none of the lower hemisphere's vertices is on it.
  std::vector<int> lower;
  for (int v = 0; v < s.vertex_count(); ++v)
    if (s.V(v, 2) < -0.2) lower.push_back(v);
  EXPECT_TRUE(silhouette_vertices(s.V, s.F, vertex_face_adjacency(s.F, s.vertex_count()), eye, lower).empty());
}

}  // namespace
}  // namespace fx
