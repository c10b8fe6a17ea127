// Tests of src/core/deform/relax_folds.cpp: fold relaxation.
#include "core/deform/relax_folds.h"
#include "core/deform/similarity.h"
#include "core/geometry/closest_point.h"
#include "core/geometry/measures.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

namespace fx {
namespace {

TEST(Relaxation, RemovesAnInjectedFold) {
  Mesh g = test::grid_mesh(10);
  const Eigen::MatrixX3d rest = g.V;
  const Eigen::MatrixX3d ref = face_normals(rest, g.F);
  Eigen::MatrixX3d V = rest;
  const int v = 5 * 11 + 5;  // an interior vertex, pushed across its neighbours
  V(v, 0) += 0.25;
  V(v, 1) += 0.17;
  const std::vector<char> all_t(g.triangle_count(), 1), all_v(g.vertex_count(), 1);
  ASSERT_GT(folded_triangles(V, g.F, ref, all_t).size(), 0u);
  const SurfaceIndex plane(rest, g.F);
  const RelaxResult r = relax_folds(V, g.F, rest, ref, all_t, all_v, all_v, &plane);
  EXPECT_GT(r.folded_before, 0);
  EXPECT_EQ(r.folded_after, 0);
  EXPECT_LT(std::abs(r.V(v, 2)), 1e-12);  // kept on the target plane
  // Identity: a fold-free mesh is left as it is.
  const RelaxResult none = relax_folds(rest, g.F, rest, ref, all_t, all_v, all_v, &plane);
  EXPECT_EQ(none.iterations, 0);
  EXPECT_EQ(none.V, rest);
}

}  // namespace
}  // namespace fx
