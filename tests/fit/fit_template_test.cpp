// Tests of fit/fit_template.cpp: the whole fit on made-up targets.
#include "fit/fit_template.h"
#include "core/errors.h"
#include "core/geometry/adjacency.h"
#include "core/geometry/closest_point.h"
#include "core/geometry/measures.h"
#include "core/geometry/mirror_symmetry.h"
#include "fit/refine_similarity.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <numbers>
#include <random>

namespace fx::fit {
namespace {

Similarity known() { return test::make_similarity(10.0, 0.7, {1, 2, -0.5}, {3, -40, 250}); }

// A template sphere and a finer-tessellated target sphere placed by `pose`, with the 12
// icosahedron corners as landmarks on both (the target's placed by `landmark_pose`).
struct SphereCase {
  Mesh tmpl = test::sphere_mesh(1.0, 3), target = test::sphere_mesh(1.0, 4);
  LandmarkSet tl, gl;
  SphereCase(const Similarity& pose, const Similarity& landmark_pose) {
    for (int v = 0; v < target.vertex_count(); ++v)
      target.V.row(v) = pose.apply(Eigen::Vector3d(target.V.row(v).transpose())).transpose();
    for (int k = 0; k < 12; ++k) {
      const Eigen::Vector3d p = tmpl.V.row(k).transpose();
      tl.points.push_back({"p" + std::to_string(k), p, -1, Eigen::Vector3d::Zero(), -1});
      gl.points.push_back({"p" + std::to_string(k), landmark_pose.apply(p), -1, Eigen::Vector3d::Zero(), -1});
    }
  }
};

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

// Up to the projection the fit does not depend on the target's pose: the same target turned by
// exactly 90° (its coordinates permuted, no rounding) gives the same warped and projected
// template, turned; and a rounding error's worth in a template landmark changes nothing beyond
// rounding. (The real-data counterpart, where rounding once decided the dense warp's samples, is
// ScanRealData.ARoundingErrorInATemplateLandmarkLeavesTheWarpedSkinWhereItWas.)
TEST(FitTemplate, WarpAndProjectionDoNotDependOnTheTargetsPose) {
  const Mesh tmpl = test::grid_mesh(24);
  Mesh target = test::grid_mesh(37);
  auto bulge = [](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(p.x(), p.y(), p.z() + 0.2 * std::exp(-8 * (p - Eigen::Vector3d(0.6, 0.4, 0)).squaredNorm()));
  };
  const Similarity S = known();
  for (int v = 0; v < target.vertex_count(); ++v) target.V.row(v) = S.apply(bulge(target.V.row(v).transpose())).transpose();
  const auto quarter_turn = [](const Eigen::Vector3d& p) { return Eigen::Vector3d(-p.y(), p.x(), p.z()); };
  Mesh turned = target;
  for (int v = 0; v < turned.vertex_count(); ++v) turned.V.row(v) = quarter_turn(target.V.row(v).transpose()).transpose();
  LandmarkSet tl, gl, gl_turned;
  for (int k : {0, 24, 300, 312, 624, 600, 130, 494, 162, 462}) {
    const Eigen::Vector3d p = tmpl.V.row(k).transpose();
    tl.points.push_back({"p" + std::to_string(k), p, -1, Eigen::Vector3d::Zero(), -1});
    gl.points.push_back({"p" + std::to_string(k), S.apply(bulge(p)), -1, Eigen::Vector3d::Zero(), -1});
    gl_turned.points.push_back({"p" + std::to_string(k), quarter_turn(S.apply(bulge(p))), -1, Eigen::Vector3d::Zero(), -1});
  }
  const std::vector<char> skin(tmpl.vertex_count(), 1);
  FitParams params;  // the stages up to the projection: the slide and what follows it left out
  params.warps.rbf_levels = {40, 120};
  params.slide = params.relax = params.smooth = params.tuck.enabled = false;
  const FitResult a = fit_template({&tmpl.V, &tmpl.F, &skin, &tl, &target.V, &target.F, &gl}, params);
  const FitResult b = fit_template({&tmpl.V, &tmpl.F, &skin, &tl, &turned.V, &turned.F, &gl_turned}, params);
  ASSERT_EQ(a.V.rows(), b.V.rows());
  ASSERT_GT(a.snapped, 9 * tmpl.vertex_count() / 10);
  EXPECT_EQ(a.snapped, b.snapped);
  double worst = 0;
  for (int v = 0; v < a.V.rows(); ++v)
    worst = std::max(worst, (quarter_turn(a.V.row(v).transpose()) - b.V.row(v).transpose()).norm());
  EXPECT_LT(worst, 1e-9 * S.scale);
  // A template landmark moved by a rounding error's worth changes the fit by as little.
  LandmarkSet nudged = tl;
  nudged.points[2].xyz.x() += 4e-15;
  const FitResult c = fit_template({&tmpl.V, &tmpl.F, &skin, &nudged, &target.V, &target.F, &gl}, params);
  double moved = 0;
  for (int v = 0; v < a.V.rows(); ++v) moved = std::max(moved, (a.V.row(v) - c.V.row(v)).norm());
  EXPECT_LT(moved, 1e-9 * S.scale);
}

// A target the scanner saw more of on one side: a head a little wider than the template (another
// identity) with its right cap cut away. Point-to-point ICP pairs the template with the left side only and
// pulls it there; with mirrored pairs (FitInput::mirror) both sides weigh alike and the template
// stays on the target's plane of symmetry.
TEST(FitTemplate, MirroredIcpPairsKeepTheTemplateOnTheTargetsPlaneOfSymmetry) {
  const Mesh tmpl = test::sphere_mesh(1.0, 3);  // symmetric about x = 0
  const Mesh whole = test::sphere_mesh(1.0, 4);
  Mesh target = whole;
  std::vector<Eigen::Vector3i> kept;
  for (Eigen::Index f = 0; f < whole.F.rows(); ++f)
    if (whole.V(whole.F(f, 0), 0) < 0.6 && whole.V(whole.F(f, 1), 0) < 0.6 && whole.V(whole.F(f, 2), 0) < 0.6)
      kept.push_back(whole.F.row(f).transpose());
  target.F.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t k = 0; k < kept.size(); ++k) target.F.row(static_cast<Eigen::Index>(k)) = kept[k].transpose();
  const Eigen::Vector3d wider(1.06, 1.0, 1.0);
  const Similarity S = known();
  for (int v = 0; v < target.vertex_count(); ++v)
    target.V.row(v) = S.apply(Eigen::Vector3d(target.V.row(v).transpose().cwiseProduct(wider))).transpose();
  // Landmarks: the icosahedron's corners that the target has on both sides (symmetric pairs, as
  // a detector finds them), so that only the dense pairs could pull the template aside.
  LandmarkSet tl, gl;
  for (int k = 0; k < 12; ++k) {
    const Eigen::Vector3d p = tmpl.V.row(k).transpose();
    if (std::abs(p.x()) > 0.6) continue;
    tl.points.push_back({"p" + std::to_string(k), p, -1, Eigen::Vector3d::Zero(), -1});
    gl.points.push_back(
        {"p" + std::to_string(k), S.apply(Eigen::Vector3d(p.cwiseProduct(wider))), -1, Eigen::Vector3d::Zero(), -1});
  }
  const std::vector<char> skin(tmpl.vertex_count(), 1);
  MirrorPlane plane;  // x = 0
  const std::vector<int> mirror = mirror_partners(SurfaceIndex(tmpl.V, tmpl.F), plane, 1e-9);
  FitParams params;  // the similarity is what is judged
  params.warps.rbf_levels = {40};
  params.slide = params.relax = params.smooth = params.tuck.enabled = params.warps.landmark_rbf = false;
  FitInput in{&tmpl.V, &tmpl.F, &skin, &tl, &target.V, &target.F, &gl};
  in.mirror = &mirror;
  // How far the template's plane x = 0 ends from the target's, in the target's own frame:
  // the turn of its normal (degrees) and the shift of the template's centre across it.
  auto off_plane = [&](const Similarity& fitted) {
    const Eigen::Vector3d normal = (S.R.transpose() * fitted.R * Eigen::Vector3d::UnitX()).normalized();
    const Eigen::Vector3d centre = S.R.transpose() * (fitted.t - S.t) / S.scale;
    return std::pair{std::acos(std::min(1.0, std::abs(normal.x()))) * 180 / std::numbers::pi, std::abs(centre.x())};
  };
  const auto [turn, shift] = off_plane(fit_template(in, params).similarity);
  params.similarity.mirror_pairs = false;
  const double shift_one_sided = off_plane(fit_template(in, params).similarity).second;
  EXPECT_LT(turn, 0.05);
  EXPECT_LT(shift, 1e-3);
  // The case is one where the bias shows: without mirrored pairs the template leaves the plane.
  EXPECT_GT(shift_one_sided, 20 * shift + 0.005);
}

// Hidden parts the target lacks (FitInput::hidden; without hidden_skin_exposure the template's
// own exposure counts as 0, so a target surface that is in the open closes them over): a cap of
// the sphere and a patch of a vertex's ring. The cap's fringe (the ring around it) goes with it;
// the patch is too small (under 16 vertices) to take its fringe.
TEST(FitTemplate, AnAbsentPartTakesItsFringeButASmallOneDoesNot) {
  SphereCase c(known(), known());
  const Mesh& tmpl = c.tmpl;
  const int n = tmpl.vertex_count();
  const Adjacency vv = vertex_vertex_adjacency(tmpl.F, n);
  std::vector<char> hidden(n, 0), fringe(n, 0), cap(n, 0), patch(n, 0);
  int pole = 0;  // the vertex nearest (−1, 0, 0), far from the cap
  for (int v = 0; v < n; ++v) {
    cap[v] = tmpl.V(v, 2) > 0.8;
    if (tmpl.V(v, 0) < tmpl.V(pole, 0)) pole = v;
  }
  patch[pole] = 1;
  for (int w : vv[pole]) patch[w] = 1;
  for (int v = 0; v < n; ++v) hidden[v] = cap[v] || patch[v];
  for (int v = 0; v < n; ++v)
    for (int w : vv[v])
      if (hidden[w] && !hidden[v]) fringe[v] = 1;
  const int cap_size = static_cast<int>(std::count(cap.begin(), cap.end(), 1));
  const int patch_size = static_cast<int>(std::count(patch.begin(), patch.end(), 1));
  ASSERT_GE(cap_size, 16);
  ASSERT_LT(patch_size, 16);
  const std::vector<char> skin(n, 1);
  FitParams params;
  params.warps.rbf_levels = {40};
  params.slide = params.relax = params.smooth = params.tuck.enabled = false;
  FitInput in{&tmpl.V, &tmpl.F, &skin, &c.tl, &c.target.V, &c.target.F, &c.gl};
  in.hidden = &hidden;
  in.hidden_fringe = &fringe;
  const FitResult r = fit_template(in, params);
  ASSERT_EQ(r.absent.size(), static_cast<std::size_t>(n));
  // The patch is too small to test (AbsentPartParams::min_tested): kept in the template's shape like
  // an absent part, counted apart.
  EXPECT_EQ(r.absent_parts, 1);
  EXPECT_EQ(r.untested_parts, 1);
  EXPECT_EQ(r.untested_vertices, patch_size);
  int fringe_of_cap = 0, fringe_of_cap_absent = 0, fringe_of_patch_absent = 0;
  for (int v = 0; v < n; ++v) {
    if (hidden[v]) {
      EXPECT_TRUE(r.absent[v]) << v;
    }
    if (!fringe[v]) continue;
    const bool by_cap = std::any_of(vv[v].begin(), vv[v].end(), [&](int w) { return cap[w] != 0; });
    fringe_of_cap += by_cap;
    fringe_of_cap_absent += by_cap && r.absent[v];
    fringe_of_patch_absent += !by_cap && r.absent[v];
  }
  EXPECT_GT(fringe_of_cap, 0);
  EXPECT_EQ(fringe_of_cap_absent, fringe_of_cap);
  EXPECT_EQ(fringe_of_patch_absent, 0);
  EXPECT_EQ(r.absent_vertices, cap_size + fringe_of_cap);
  // Without a fringe only the parts themselves are absent.
  in.hidden_fringe = nullptr;
  EXPECT_EQ(fit_template(in, params).absent_vertices, cap_size);
  // Tested whatever its size (min_tested 0), the patch is judged absent and still takes no
  // fringe.
  in.hidden_fringe = &fringe;
  FitParams test_all = params;
  test_all.absent_parts.min_tested = 0;
  const FitResult all = fit_template(in, test_all);
  EXPECT_EQ(all.absent_parts, 2);
  EXPECT_EQ(all.untested_parts, 0);
  EXPECT_EQ(all.absent_vertices, cap_size + patch_size + fringe_of_cap);
  // Nor does the lips' part (one touching FitInput::inner_lip) take it: a scan's lips are seen
  // up to where they meet.
  in.hidden_fringe = &fringe;
  std::vector<int> lip;
  for (int v = 0; v < n && lip.size() < 8; ++v)
    if (cap[v]) lip.push_back(v);
  in.inner_lip = &lip;
  params.lips.enabled = false;  // the fringe alone, not what closing the lips moves
  const FitResult at_lips = fit_template(in, params);
  EXPECT_EQ(at_lips.absent_parts, 1);
  EXPECT_EQ(at_lips.absent_vertices, cap_size);
}

// Landmarks that put the template 6 % too large (and no ICP to mend it): the dense warp lays the
// template on the target, and the rest shape the slide restores is placed where the warp put
// the template, at the true scale, not at the landmarks' (WarpStageParams::place_rest_on_dense_warp).
TEST(FitTemplate, TheRestShapeIsPlacedWhereTheDenseWarpPutTheTemplate) {
  const Similarity S = known();
  Similarity too_large = S;
  too_large.scale *= 1.06;
  SphereCase c(S, too_large);
  const Mesh& tmpl = c.tmpl;
  const std::vector<char> skin(tmpl.vertex_count(), 1);
  FitParams params;
  params.similarity.icp_rounds = 0;
  params.warps.landmark_rbf = false;
  params.warps.rest_from_landmark_warp = true;
  params.warps.rbf_levels = {40, 120};
  FitInput in{&tmpl.V, &tmpl.F, &skin, &c.tl, &c.target.V, &c.target.F, &c.gl};
  const FitResult placed = fit_template(in, params);
  EXPECT_NEAR(placed.similarity.scale, too_large.scale, 1e-6 * S.scale);
  EXPECT_NEAR(placed.rest_similarity.scale, S.scale, 0.005 * S.scale);
  EXPECT_LT((placed.rest_similarity.t - S.t).norm(), 0.005 * S.scale);
  params.warps.place_rest_on_dense_warp = false;
  const FitResult kept = fit_template(in, params);
  EXPECT_EQ(kept.rest_similarity.scale, kept.similarity.scale);
  EXPECT_NEAR(kept.rest_similarity.scale, too_large.scale, 1e-6 * S.scale);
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
