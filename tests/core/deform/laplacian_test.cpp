// Tests of src/core/deform/laplacian.cpp: harmonic fill and Laplacian editing.
#include "core/deform/laplacian.h"
#include "core/deform/similarity.h"
#include "core/geometry/closest_point.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

namespace fx {
namespace {

TEST(Laplacian, HarmonicFillReproducesALinearField) {
  const Mesh g = test::grid_mesh(8);
  Eigen::MatrixX3d values(g.vertex_count(), 3);
  std::vector<char> known(g.vertex_count(), 0);
  for (int v = 0; v < g.vertex_count(); ++v) {
    const double x = g.V(v, 0), y = g.V(v, 1);
    values.row(v) << 2 * x - y, 0.5 * y, 1.0;
    known[v] = x == 0 || x == 1 || y == 0 || y == 1;
  }
  Eigen::MatrixX3d guess = values;
  for (int v = 0; v < g.vertex_count(); ++v)
    if (!known[v]) guess.row(v).setZero();
  EXPECT_LT((harmonic_fill(g.F, guess, known) - values).cwiseAbs().maxCoeff(), 1e-6);  // 1e-8 diagonal shift
}

TEST(Laplacian, EditRebuildsTheRestShapeInsideAFixedBorder) {
  const Mesh g = test::grid_mesh(10);
  Eigen::MatrixX3d rest = g.V;
  for (int v = 0; v < g.vertex_count(); ++v) rest(v, 2) = 0.2 * std::sin(3 * g.V(v, 0)) * std::cos(2 * g.V(v, 1));
  std::vector<char> known(g.vertex_count(), 0);
  Eigen::MatrixX3d values = g.V;  // flat start
  for (int v = 0; v < g.vertex_count(); ++v) {
    const double x = g.V(v, 0), y = g.V(v, 1);
    known[v] = x == 0 || x == 1 || y == 0 || y == 1;
    if (known[v]) values.row(v) = rest.row(v);
  }
  EXPECT_LT((laplacian_edit(g.F, values, known, rest) - rest).cwiseAbs().maxCoeff(), 1e-6);
  // A translated rest gives the same shape (Laplacian coordinates ignore translation).
  const Eigen::MatrixX3d moved = rest.rowwise() + Eigen::RowVector3d(5, -2, 1);
  EXPECT_LT((laplacian_edit(g.F, values, known, moved) - rest).cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace
}  // namespace fx
