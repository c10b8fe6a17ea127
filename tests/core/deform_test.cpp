#include "core/deform/bilateral_smoothing.h"
#include "core/deform/laplacian.h"
#include "core/deform/project_to_surface.h"
#include "core/deform/rbf_warp.h"
#include "core/deform/relax_folds.h"
#include "core/deform/similarity.h"
#include "core/deform/slide_on_surface.h"
#include "core/errors.h"
#include "core/geometry/closest_point.h"
#include "core/geometry/measures.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

namespace fx {
namespace {

Eigen::MatrixX3d random_points(int n, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::MatrixX3d P(n, 3);
  for (int i = 0; i < n; ++i) P.row(i) << u(rng), u(rng), u(rng);
  return P;
}

Similarity known_similarity() {
  Similarity s;
  s.scale = 0.0137;
  s.R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 0.4).normalized()).toRotationMatrix();
  s.t = Eigen::Vector3d(40, -25, 300);
  return s;
}

TEST(Similarity, UmeyamaRecoversAKnownTransform) {
  const Eigen::MatrixX3d P = random_points(30, 1, 10);
  const Similarity truth = known_similarity();
  const Similarity s = umeyama_similarity(P, truth.apply(P));
  EXPECT_NEAR(s.scale, truth.scale, 1e-12);
  EXPECT_LT((s.R - truth.R).norm(), 1e-9);
  EXPECT_LT((s.t - truth.t).norm(), 1e-9);
  const Similarity id = umeyama_similarity(P, P);
  EXPECT_NEAR(id.scale, 1.0, 1e-12);
  EXPECT_LT((id.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(Similarity, InverseUndoes) {
  const Similarity s = known_similarity();
  const Eigen::MatrixX3d P = random_points(5, 2);
  EXPECT_LT((s.inverse().apply(s.apply(P)) - P).norm(), 1e-9);
}

TEST(Similarity, RejectsTooFewOrCollinearPoints) {
  Eigen::MatrixX3d two(2, 3), line(4, 3);
  two << 0, 0, 0, 1, 0, 0;
  line << 0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0;
  EXPECT_THROW(umeyama_similarity(two, two), InvalidInputError);
  EXPECT_THROW(umeyama_similarity(line, line), InvalidInputError);
}

TEST(Rbf, InterpolatesItsCentresExactlyWithoutRegularisation) {
  const Eigen::MatrixX3d C = random_points(60, 3);
  const Eigen::MatrixX3d D = random_points(60, 4, 0.1);
  for (RbfKernel k : {RbfKernel::Linear, RbfKernel::Cubic, RbfKernel::Gaussian}) {
    const RbfWarp w = fit_rbf(C, D, {.kernel = k, .gaussian_width = 0.8});
    EXPECT_LT((w.displacement(C) - D).cwiseAbs().maxCoeff(), 1e-9) << static_cast<int>(k);
  }
}

TEST(Rbf, ReproducesAnAffineFieldEverywhere) {
  const Eigen::MatrixX3d C = random_points(20, 5);
  Eigen::Matrix3d A;
  A << 0.1, -0.2, 0.05, 0.0, 0.3, 0.1, -0.1, 0.0, 0.2;
  const Eigen::RowVector3d b(0.5, -1, 2);
  const auto field = [&](const Eigen::MatrixX3d& X) -> Eigen::MatrixX3d { return (X * A).rowwise() + b; };
  const RbfWarp w = fit_rbf(C, field(C));
  const Eigen::MatrixX3d X = random_points(50, 6, 3.0);
  EXPECT_LT((w.displacement(X) - field(X)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Rbf, RegularisationSmoothsAndStaysSolvable) {
  const Eigen::MatrixX3d C = random_points(80, 7);
  const Eigen::MatrixX3d D = random_points(80, 8, 0.1);
  double previous = 0;
  for (double lambda : {0.01, 0.1, 0.5, 2.0}) {
    const RbfWarp w = fit_rbf(C, D, {.regularization = lambda});
    ASSERT_TRUE(w.weights.allFinite());
    const double residual = (w.displacement(C) - D).norm();
    EXPECT_GT(residual, previous) << lambda;  // more smoothing, less fidelity: monotone
    EXPECT_LT(residual, D.norm() * 1.0001);
    previous = residual;
  }
}

TEST(Rbf, FarthestPointSampleSpreads) {
  const Mesh g = test::grid_mesh(20);
  const auto s = farthest_point_sample(g.V, 4);
  ASSERT_EQ(s.size(), 4u);
  // From corner 0 the farthest point is the opposite corner.
  EXPECT_EQ(g.V.row(s[1]), Eigen::RowVector3d(1, 1, 0));
  std::vector<int> sorted = s;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end());
}

TEST(ClosestPoint, MatchesBruteForce) {
  const Mesh s = test::sphere_mesh(2.0, 3, Eigen::Vector3d(1, 0, -1));
  const SurfaceIndex index(s.V, s.F);
  const Eigen::MatrixX3d Q = random_points(100, 9, 4.0);
  for (int i = 0; i < Q.rows(); ++i) {
    const Eigen::Vector3d q = Q.row(i).transpose();
    double best = std::numeric_limits<double>::infinity();
    for (int t = 0; t < s.triangle_count(); ++t)
      best = std::min(best, closest_point_on_triangle(q, s.V.row(s.F(t, 0)), s.V.row(s.F(t, 1)), s.V.row(s.F(t, 2))).distance);
    const ClosestPoint c = index.closest(q);
    EXPECT_NEAR(c.distance, best, 1e-12);
    EXPECT_NEAR((c.point - q).norm(), c.distance, 1e-12);
    EXPECT_NEAR(c.barycentric.sum(), 1.0, 1e-12);
    EXPECT_GE(c.barycentric.minCoeff(), -1e-12);
  }
}

TEST(ClosestPoint, AHintNeverChangesTheAnswer) {
  // Any hint — the right triangle, a neighbour, one across the sphere, none, out of range —
  // gives exactly the unhinted closest point (same triangle, same point).
  const Mesh s = test::sphere_mesh(2.0, 3, Eigen::Vector3d(1, 0, -1));
  const SurfaceIndex index(s.V, s.F);
  const Eigen::MatrixX3d Q = random_points(200, 11, 4.0);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> any(0, s.triangle_count() - 1);
  for (int i = 0; i < Q.rows(); ++i) {
    const Eigen::Vector3d q = Q.row(i).transpose();
    const ClosestPoint exact = index.closest(q);
    for (const int hint : {exact.triangle, any(rng), any(rng), -1, s.triangle_count()}) {
      const ClosestPoint c = index.closest(q, hint);
      EXPECT_EQ(c.triangle, exact.triangle) << "hint " << hint;
      EXPECT_LT((c.point - exact.point).norm(), 1e-12);
    }
  }
}

TEST(Projection, PointsOnTheSurfaceStayPut) {
  const Mesh s = test::sphere_mesh(1.0, 3);
  const SurfaceIndex index(s.V, s.F);
  const Eigen::MatrixX3d FN = face_normals(s.V, s.F);
  Eigen::MatrixX3d P(s.triangle_count(), 3), N(s.triangle_count(), 3);
  for (int t = 0; t < s.triangle_count(); ++t) {
    P.row(t) = 0.2 * s.V.row(s.F(t, 0)) + 0.3 * s.V.row(s.F(t, 1)) + 0.5 * s.V.row(s.F(t, 2));
    N.row(t) = FN.row(t);
  }
  const ProjectionResult r = project_to_surface(P, N, std::vector<char>(P.rows(), 1), index, FN,
                                                border_triangles(s.F), {.max_distance = 0.1});
  EXPECT_EQ(r.snapped_count, P.rows());
  EXPECT_LT((r.V - P).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Projection, NormalCompatibilityPicksTheMatchingSide) {
  // Two plates 0.2 apart, facing each other like lips: a point just above the lower plate whose
  // normal points down (an upper-lip vertex) must go to the upper plate, not the nearer one.
  Mesh lower = test::grid_mesh(4), upper = test::grid_mesh(4);
  upper.V.col(2).setConstant(0.2);
  upper.F.col(1).swap(upper.F.col(2));  // facing down
  upper.polygons = {};
  lower.polygons = {};
  const Mesh both = test::concatenate(lower, upper);
  const SurfaceIndex index(both.V, both.F);
  const Eigen::MatrixX3d FN = face_normals(both.V, both.F);
  Eigen::MatrixX3d P(1, 3), N(1, 3);
  P << 0.5, 0.5, 0.05;
  N << 0, 0, -1;
  const auto border = border_triangles(both.F);
  const ProjectionResult r = project_to_surface(P, N, {1}, index, FN, border, {.max_distance = 0.5, .reject_border = false});
  ASSERT_EQ(r.snapped_count, 1);
  EXPECT_NEAR(r.V(0, 2), 0.2, 1e-12);
  // Out of reach: not snapped.
  const ProjectionResult far = project_to_surface(P, N, {1}, index, FN, border, {.max_distance = 0.1, .reject_border = false});
  EXPECT_EQ(far.snapped_count, 0);
}

TEST(Projection, NoSnapBesideABorderButNearestVertexModeSnapsToVertices) {
  const Mesh g = test::grid_mesh(4);
  const SurfaceIndex index(g.V, g.F);
  const Eigen::MatrixX3d FN = face_normals(g.V, g.F);
  Eigen::MatrixX3d P(2, 3), N(2, 3);
  P << 1.3, 0.5, 0.0,  // beside the border: a cropped target has nothing there
      0.41, 0.43, 0.1;
  N << 0, 0, 1, 0, 0, 1;
  const auto border = border_triangles(g.F);
  const ProjectionResult r = project_to_surface(P, N, {1, 1}, index, FN, border, {.max_distance = 1.0});
  EXPECT_FALSE(r.snapped[0]);
  EXPECT_TRUE(r.snapped[1]);
  EXPECT_NEAR(r.V(1, 2), 0.0, 1e-12);
  const ProjectionResult v = project_to_surface(P, N, {0, 1}, index, FN, border,
                                                {.mode = ProjectionMode::NearestVertex, .max_distance = 1.0});
  EXPECT_EQ(v.V.row(1), Eigen::RowVector3d(0.5, 0.5, 0.0));
}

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

// A unit grid (n = 10) on the plane z = 0: its interior shuffled within the plane (as closest-point
// projection bunches vertices), the border fixed. Sliding restores the rest spacing and keeps every
// vertex on the plane; a mesh already at its rest spacing does not move.
TEST(SlideOnSurface, RestoresTheRestSpacingOnAPlane) {
  const Mesh g = test::grid_mesh(10);
  const Eigen::MatrixX3d rest = g.V;
  const SurfaceIndex plane(rest, g.F);
  std::vector<char> interior(g.vertex_count(), 0);
  Eigen::MatrixX3d V = rest;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  for (int v = 0; v < g.vertex_count(); ++v) {
    const double x = rest(v, 0), y = rest(v, 1);
    if (x > 1e-9 && y > 1e-9 && x < 1 - 1e-9 && y < 1 - 1e-9) interior[v] = 1, V(v, 0) += u(rng), V(v, 1) += u(rng);
  }
  const SlideResult r = slide_on_surface(V, g.F, rest, interior, plane, {.rounds = 20, .damping = 0.0});
  EXPECT_GT(r.energy_before, 0);
  EXPECT_LT(r.energy_after, 1e-6 * r.energy_before);
  EXPECT_LT((r.V - rest).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT(r.V.col(2).cwiseAbs().maxCoeff(), 1e-12);
  const SlideResult still = slide_on_surface(rest, g.F, rest, interior, plane);
  EXPECT_LT((still.V - rest).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(still.energy_after, 1e-20);
}

// On a curved target the slide keeps vertices on the surface and lowers the displacement's
// energy: a sphere's vertices rotated about the z axis by an angle growing with z (a twist)
// slide back towards an even, untwisted placement (the poles' caps fixed).
TEST(SlideOnSurface, LowersTheEnergyAndStaysOnASphere) {
  const Mesh s = test::sphere_mesh(2.0, 3);
  const SurfaceIndex sphere(s.V, s.F);
  Eigen::MatrixX3d V = s.V;
  std::vector<char> movable(s.vertex_count(), 0);
  for (int v = 0; v < s.vertex_count(); ++v) {
    const double z = s.V(v, 2);
    if (std::abs(z) > 1.5) continue;
    movable[v] = 1;
    V.row(v) = (Eigen::AngleAxisd(0.15 * z, Eigen::Vector3d::UnitZ()) * s.V.row(v).transpose()).transpose();
    V.row(v) = sphere.closest(V.row(v).transpose()).point.transpose();
  }
  const SlideResult r = slide_on_surface(V, s.F, s.V, movable, sphere);
  EXPECT_LT(r.energy_after, 0.2 * r.energy_before);
  for (int v = 0; v < s.vertex_count(); ++v) EXPECT_LT(sphere.closest(r.V.row(v).transpose()).distance, 1e-12);
  EXPECT_LT((r.V - s.V).rowwise().norm().mean(), 0.5 * (V - s.V).rowwise().norm().mean());
}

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

TEST(BilateralSmoothing, DenoisesButKeepsAsharpCrease) {
  // A roof: two planes meeting at 90 degrees along x = 0.5, finely triangulated, with noise.
  Mesh g = test::grid_mesh(24);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.004);
  Eigen::MatrixX3d clean = g.V;
  for (int v = 0; v < g.vertex_count(); ++v) clean(v, 2) = 0.5 - std::abs(g.V(v, 0) - 0.5);
  Eigen::MatrixX3d noisy = clean;
  for (int v = 0; v < g.vertex_count(); ++v) noisy(v, 2) += noise(rng);
  const std::vector<char> movable(g.vertex_count(), 1);
  const Eigen::MatrixX3d smooth = bilateral_normal_smoothing(noisy, g.F, movable);
  auto plane_error = [&](const Eigen::MatrixX3d& X) {
    double e = 0;
    for (int v = 0; v < g.vertex_count(); ++v) e += std::abs(X(v, 2) - (0.5 - std::abs(X(v, 0) - 0.5)));
    return e / g.vertex_count();
  };
  EXPECT_LT(plane_error(smooth), 0.5 * plane_error(noisy));
  // Crease kept: the ridge line stays at the apex height (an isotropic smoother rounds it off).
  double ridge = 0;
  int n = 0;
  for (int v = 0; v < g.vertex_count(); ++v)
    if (std::abs(g.V(v, 0) - 0.5) < 1e-9 && g.V(v, 1) > 0.1 && g.V(v, 1) < 0.9) ridge += smooth(v, 2), ++n;
  EXPECT_NEAR(ridge / n, 0.5, 0.004);
  // A clean roof stays (the 90° crease's range weight, exp(-8), lets only a trace leak across).
  EXPECT_LT((bilateral_normal_smoothing(clean, g.F, movable) - clean).cwiseAbs().maxCoeff(), 1e-4);
  // Nothing movable, nothing moves.
  EXPECT_EQ(bilateral_normal_smoothing(noisy, g.F, std::vector<char>(g.vertex_count(), 0)), noisy);
}

}  // namespace
}  // namespace fx
