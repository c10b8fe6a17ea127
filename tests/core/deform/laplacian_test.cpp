// Tests of src/core/deform/laplacian.cpp: harmonic fill and Laplacian editing.
#include "core/deform/laplacian.h"
#include "core/deform/similarity.h"
#include "core/geometry/closest_point.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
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

TEST(Laplacian, MoveAndRebuildMovesTheGoalsAndOnlyTheRingsAroundThemAndTheAbsent) {
  const Mesh g = test::grid_mesh(10);  // vertex (i, j) at row j * 11 + i, spacing 0.1
  const int n = g.vertex_count(), centre = 5 * 11 + 5;
  const std::vector<char> skin(n, 1);
  std::vector<char> absent(n, 0);
  absent[1] = 1;  // far from the goal: solved for too, and (rest = the grid) stays where it is
  std::vector<int> moved;
  const Eigen::MatrixX3d out =
      move_and_rebuild(g.F, g.V, g.V, {{centre, Eigen::Vector3d(0.5, 0.5, 0.3)}}, skin, absent, 2, moved);
  EXPECT_EQ(out.row(centre), Eigen::RowVector3d(0.5, 0.5, 0.3));
  EXPECT_NEAR(out(1, 2), 0, 1e-6);
  // The two rings (by edges: a grid square's other diagonal is two) follow the goal up; beyond
  // them nothing moves.
  for (int v = 0; v < n; ++v) {
    const int di = std::abs(v % 11 - 5), dj = std::abs(v / 11 - 5);
    if (std::max(di, dj) >= 3 && v != 1) {
      EXPECT_EQ((out.row(v) - g.V.row(v)).norm(), 0) << v;
    }
    if (v != centre && std::max(di, dj) == 1) {
      EXPECT_GT(out(v, 2), 0.04) << v;
    }
  }
  EXPECT_EQ(moved.front(), centre);
  EXPECT_EQ(std::count(moved.begin(), moved.end(), 1), 0);  // the absent vertex is not reported
  for (int v : moved) EXPECT_LE(std::max(std::abs(v % 11 - 5), std::abs(v / 11 - 5)), 2) << v;
  // No goals: nothing moves.
  EXPECT_EQ((move_and_rebuild(g.F, g.V, g.V, {}, skin, absent, 2, moved) - g.V).norm(), 0);
  EXPECT_TRUE(moved.empty());
}

}  // namespace
}  // namespace fx
