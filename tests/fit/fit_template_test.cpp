// Tests of fit/fit_template.cpp: the whole fit on made-up targets.
#include "fit/fit_template.h"
#include "core/errors.h"
#include "core/geometry/closest_point.h"
#include "core/geometry/measures.h"
#include "fit/refine_similarity.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

namespace fx::fit {
namespace {

Similarity known() { return test::make_similarity(10.0, 0.7, {1, 2, -0.5}, {3, -40, 250}); }

// A template sphere (its "landmarks" a few vertices) fitted onto a differently tessellated,
// scaled, rotated, moved and bulged target: the result lies on the target, keeps the template's
// topology and has no folded triangle.
TEST(FitTemplate, LandsOnADifferentTopologyTargetWithoutFolds) {
  const Mesh tmpl = test::sphere_mesh(1.0, 3);
  Mesh target = test::sphere_mesh(1.0, 4);
  // A smooth bulge (an identity change) then a similarity (pose and unit).
  auto bulge = [](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(p * (1.0 + 0.15 * std::exp(-4 * (p - Eigen::Vector3d(0, 0, 1)).squaredNorm())));
  };
  const Similarity S = known();
  for (int v = 0; v < target.vertex_count(); ++v) target.V.row(v) = S.apply(bulge(target.V.row(v).transpose())).transpose();
  LandmarkSet tl, gl;
  for (int k : {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}) {  // the 12 icosahedron corners, in both meshes
    const Eigen::Vector3d p = tmpl.V.row(k).transpose();
    tl.points.push_back({"p" + std::to_string(k), p, -1, Eigen::Vector3d::Zero(), -1});
    gl.points.push_back({"p" + std::to_string(k), S.apply(bulge(p)), -1, Eigen::Vector3d::Zero(), -1});
  }
  const std::vector<char> skin(tmpl.vertex_count(), 1);
  FitInput in{&tmpl.V, &tmpl.F, &skin, &tl, &target.V, &target.F, &gl};
  const FitResult r = fit_template(in);
  ASSERT_EQ(r.V.rows(), tmpl.V.rows());
  EXPECT_NEAR(r.similarity.scale, S.scale, 0.05 * S.scale);
  EXPECT_EQ(r.folded_after, 0);
  const SurfaceIndex index(target.V, target.F);
  double worst = 0;
  for (int v = 0; v < r.V.rows(); ++v) worst = std::max(worst, index.closest(r.V.row(v).transpose()).distance);
  EXPECT_LT(worst, 1e-6 * S.scale);
  EXPECT_EQ(r.snapped, tmpl.vertex_count());
  // Each vertex lands near where the known deformation takes it (the fit slides a little).
  double err = 0;
  for (int v = 0; v < r.V.rows(); ++v) err += (r.V.row(v).transpose() - S.apply(bulge(tmpl.V.row(v).transpose()))).norm();
  EXPECT_LT(err / r.V.rows(), 0.02 * S.scale);
}

TEST(FitTemplate, NeedsFourLandmarkPairs) {
  const Mesh s = test::sphere_mesh(1.0, 2);
  LandmarkSet a, b;
  for (int k = 0; k < 3; ++k) {
    a.points.push_back({"p" + std::to_string(k), s.V.row(k).transpose(), -1, Eigen::Vector3d::Zero(), -1});
    b.points.push_back(a.points.back());
  }
  const std::vector<char> skin(s.vertex_count(), 1);
  FitInput in{&s.V, &s.F, &skin, &a, &s.V, &s.F, &b};
  EXPECT_THROW(fit_template(in), InvalidInputError);
}

}  // namespace
}  // namespace fx::fit
