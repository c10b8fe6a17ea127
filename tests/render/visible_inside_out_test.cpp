// Tests of render/visible_inside_out.cpp: inside-out pixels seen from the views around a face.
#include "render/visible_inside_out.h"
#include "core/errors.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx::render {
namespace {

FaceView facing_plus_z(const Eigen::Vector3d& centre, double radius) {
  FaceView f;
  f.direction = -Eigen::Vector3d::UnitZ();  // the camera looks down −z: the face looks out along +z
  f.up = Eigen::Vector3d::UnitY();
  f.center = centre;
  f.radius = radius;
  return f;
}

Eigen::MatrixX3i turned(const Eigen::MatrixX3i& F) {
  Eigen::MatrixX3i out = F;
  out.col(1).swap(out.col(2));
  return out;
}

TEST(VisibleInsideOut, AnOutwardSphereHasNoneAndTheSameSphereTurnedIsAllInsideOut) {
  const Mesh s = test::sphere_mesh(1.0, 3, Eigen::Vector3d(2, -1, 5));
  VisibleInsideOutInput in;
  in.V = &s.V;
  in.F = &s.F;
  in.face = facing_plus_z({2, -1, 5}, 1.0);
  const VisibleInsideOut outward = visible_inside_out(in);
  // Seven views of a disc of radius 1 in an image spanning `span`: about pi / span^2 of each.
  const VisibleInsideOutParams p;
  const double px = static_cast<double>(p.size) * p.size;
  EXPECT_NEAR(static_cast<double>(outward.scored_pixels) / (7 * px), 3.14159 / (p.span * p.span), 0.02);
  EXPECT_EQ(outward.inside_out_pixels, 0);
  EXPECT_EQ(outward.per_10k(), 0);
  const Eigen::MatrixX3i inward = turned(s.F);
  in.F = &inward;
  const VisibleInsideOut turned_out = visible_inside_out(in);
  EXPECT_EQ(turned_out.scored_pixels, outward.scored_pixels);
  // All but the rim, seen within 5° of edge-on (neither facing nor facing away): about 1 %.
  EXPECT_LE(turned_out.inside_out_pixels, turned_out.scored_pixels);
  EXPECT_GT(turned_out.per_10k(), 9700);
}

TEST(VisibleInsideOut, PixelsCountInTheirTrianglesRegionAndOnlyScoredOnesCount) {
  const Mesh s = test::sphere_mesh(1.0, 3, Eigen::Vector3d::Zero());
  // The cap facing the subject's left (+x) turned inside out: region 0; the rest region 1.
  Eigen::MatrixX3i F = s.F;
  std::vector<int> region(static_cast<std::size_t>(F.rows()), 1);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const double x = (s.V.row(F(t, 0)) + s.V.row(F(t, 1)) + s.V.row(F(t, 2))).x() / 3;
    if (x > 0.5) {
      std::swap(F(t, 1), F(t, 2));
      region[static_cast<std::size_t>(t)] = 0;
    }
  }
  VisibleInsideOutInput in;
  in.V = &s.V;
  in.F = &F;
  in.region = &region;
  in.region_count = 2;
  in.face = facing_plus_z(Eigen::Vector3d::Zero(), 1.0);
  VisibleInsideOutParams straight;
  straight.views = {{0, 0}};
  VisibleInsideOutParams from_the_left = straight;
  from_the_left.views = {{60, 0}};  // the camera turned towards the subject's left: it faces the cap
  const VisibleInsideOut front = visible_inside_out(in, straight);
  const VisibleInsideOut side = visible_inside_out(in, from_the_left);
  ASSERT_EQ(side.inside_out_by_region.size(), 2u);
  EXPECT_EQ(side.inside_out_by_region[1], 0);
  EXPECT_EQ(side.inside_out_by_region[0], side.inside_out_pixels);
  EXPECT_GT(side.inside_out_pixels, 3 * front.inside_out_pixels);  // the cap faces the side view
  EXPECT_GT(front.inside_out_pixels, 0);                           // and shows at the front's edge
  // Not scored: the cap's pixels are not counted at all.
  std::vector<char> scored(static_cast<std::size_t>(F.rows()));
  for (std::size_t t = 0; t < scored.size(); ++t) scored[t] = region[t] == 1;
  in.scored = &scored;
  const VisibleInsideOut skin_only = visible_inside_out(in, from_the_left);
  EXPECT_EQ(skin_only.inside_out_pixels, 0);
  // The cap's pixels are those counted inside-out and its rim, seen nearly edge-on.
  EXPECT_LE(skin_only.scored_pixels, side.scored_pixels - side.inside_out_pixels);
  EXPECT_GE(skin_only.scored_pixels, side.scored_pixels - side.inside_out_pixels * 21 / 20);
}

TEST(VisibleInsideOut, AnInsideOutPieceBehindOpaqueSkinDoesNotShowBehindASeeThroughShellItDoes) {
  const Mesh outer = test::sphere_mesh(1.0, 3, Eigen::Vector3d::Zero());
  const Mesh inner = test::sphere_mesh(0.5, 3, Eigen::Vector3d::Zero());
  Eigen::MatrixX3d V(outer.V.rows() + inner.V.rows(), 3);
  V << outer.V, inner.V;
  Eigen::MatrixX3i F(outer.F.rows() + inner.F.rows(), 3);
  F << outer.F, turned(inner.F).array() + static_cast<int>(outer.V.rows());
  std::vector<char> opaque(static_cast<std::size_t>(F.rows()), 1);
  VisibleInsideOutInput in;
  in.V = &V;
  in.F = &F;
  in.opaque = &opaque;
  in.face = facing_plus_z(Eigen::Vector3d::Zero(), 1.0);
  EXPECT_EQ(visible_inside_out(in).inside_out_pixels, 0);
  for (Eigen::Index t = 0; t < outer.F.rows(); ++t) opaque[static_cast<std::size_t>(t)] = 0;  // a shell
  const VisibleInsideOut seen = visible_inside_out(in);
  EXPECT_GT(seen.inside_out_pixels, 0);
  EXPECT_GT(seen.per_10k(), 9700);  // only the inner piece is drawn (its rim is edge-on)
}

TEST(VisibleInsideOut, ViewsAreTurnedInTheFacesOwnFrame) {
  FaceView face = facing_plus_z(Eigen::Vector3d(1, 2, 3), 2.0);
  const Camera front = inside_out_camera(face, {0, 0});
  EXPECT_TRUE((front.eye - front.target).normalized().isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  const Camera left = inside_out_camera(face, {90, 0});  // the subject's left is +x here (up × out)
  EXPECT_TRUE((left.eye - left.target).normalized().isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  const Camera below = inside_out_camera(face, {0, 90});
  EXPECT_TRUE((below.eye - below.target).normalized().isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_DOUBLE_EQ(front.ortho_height, VisibleInsideOutParams{}.span * 2.0);
  // The same face turned: the views turn with it.
  face.direction = -Eigen::Vector3d::UnitX();
  const Camera turned_front = inside_out_camera(face, {0, 0});
  EXPECT_TRUE((turned_front.eye - turned_front.target).normalized().isApprox(Eigen::Vector3d::UnitX(), 1e-12));
}

// A drawing against a baseline redraws only around what moved, and must equal a whole drawing:
// a sphere and a second one behind it, a patch of the front one mirrored sideways (its
// back faces bared).
TEST(VisibleInsideOut, DrawingOnlyWhatMovedEqualsDrawingItAll) {
  const Mesh a = test::sphere_mesh(1.0, 4, Eigen::Vector3d::Zero());
  const Mesh b = test::sphere_mesh(0.5, 3, Eigen::Vector3d(0.3, 0.2, -1.2));
  const Mesh s = test::concatenate(a, b);
  VisibleInsideOutInput in;
  in.F = &s.F;
  in.face = facing_plus_z({0, 0, 0}, 1.0);
  VisibleInsideOutParams p;
  p.per_triangle = true;
  p.keep_ids = true;
  in.V = &s.V;
  const VisibleInsideOut before = visible_inside_out(in, p);
  ASSERT_EQ(before.ids.size(), p.views.size());
  Eigen::MatrixX3d V = s.V;
  std::vector<char> moved(static_cast<std::size_t>(V.rows()), 0);
  for (Eigen::Index v = 0; v < a.V.rows(); ++v)
    if ((V.row(v) - Eigen::RowVector3d(0.2, 0.3, 1)).norm() < 0.45) {
      V(v, 0) = 0.4 - V(v, 0);  // mirrored across x = 0.2: its triangles now face into the sphere
      moved[static_cast<std::size_t>(v)] = 1;
    }
  in.V = &V;
  const VisibleInsideOut whole = visible_inside_out(in, p);
  in.baseline = &before;
  in.moved = &moved;
  const VisibleInsideOut part = visible_inside_out(in, p);
  long n_moved = 0;
  for (char m : moved) n_moved += m;
  ASSERT_GT(whole.inside_out_pixels, 100) << n_moved << " moved, scored " << whole.scored_pixels << " before "
                                          << before.inside_out_pixels;
  EXPECT_EQ(part.inside_out_pixels, whole.inside_out_pixels);
  EXPECT_EQ(part.scored_pixels, whole.scored_pixels);
  EXPECT_EQ(part.by_triangle, whole.by_triangle);
  EXPECT_EQ(part.ids, whole.ids);
  // Nothing moved: the baseline itself.
  const std::vector<char> still(moved.size(), 0);
  in.V = &s.V;
  in.moved = &still;
  EXPECT_EQ(visible_inside_out(in, p).ids, before.ids);
  std::vector<char> short_list(3, 0);
  in.moved = &short_list;
  EXPECT_THROW(visible_inside_out(in, p), InvalidInputError);
}

TEST(VisibleInsideOut, BadInputIsRefused) {
  const Mesh s = test::sphere_mesh(1.0, 1, Eigen::Vector3d::Zero());
  VisibleInsideOutInput in;
  in.face = facing_plus_z(Eigen::Vector3d::Zero(), 1.0);
  EXPECT_THROW(visible_inside_out(in), InvalidInputError);  // no mesh
  in.V = &s.V;
  in.F = &s.F;
  const std::vector<char> short_list(3, 1);
  in.scored = &short_list;
  EXPECT_THROW(visible_inside_out(in), InvalidInputError);
  in.scored = nullptr;
  const std::vector<int> region(static_cast<std::size_t>(s.F.rows()), 2);
  in.region = &region;
  in.region_count = 2;
  EXPECT_THROW(visible_inside_out(in), InvalidInputError);
  in.region = nullptr;
  in.face.radius = 0;
  EXPECT_THROW(visible_inside_out(in), InvalidInputError);
}

}  // namespace
}  // namespace fx::render
