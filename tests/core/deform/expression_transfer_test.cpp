// Tests of src/core/deform/expression_transfer.cpp: expression transfer and blendshape interpolation.
#include "core/deform/expression_transfer.h"
#include "core/errors.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

namespace fx {
namespace {

Similarity known_similarity() { return test::make_similarity(2.5, 0.7, {1, 2, -1}, {3, -1, 7}); }

Eigen::MatrixX3d some_motion(int rows) {
  Eigen::MatrixX3d M(rows, 3);
  for (int v = 0; v < rows; ++v) M.row(v) << std::sin(v), std::cos(0.5 * v), 0.1 * v;
  return M;
}

TEST(ExpressionTransfer, SimilarityModeRotatesAndScalesEveryMotion) {
  const Mesh m = test::sphere_mesh(1, 2);
  const Similarity S = known_similarity();
  const ExpressionTransfer t = prepare_expression_transfer(m.V, m.F, S.apply(m.V), S);
  const Eigen::MatrixX3d motion = some_motion(m.vertex_count());
  EXPECT_LT((transfer_motion(t, motion) - S.apply_linear(motion)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ExpressionTransfer, LocalFramesOfARigidCopyAreTheSimilarity) {
  // A fitted neutral that is exactly the similarity-placed template has no local frame change.
  const Mesh m = test::sphere_mesh(1, 2);
  const Similarity S = known_similarity();
  const ExpressionTransfer t = prepare_expression_transfer(m.V, m.F, S.apply(m.V), S, {.mode = TransferMode::LocalFrames});
  const Eigen::MatrixX3d motion = some_motion(m.vertex_count());
  EXPECT_LT((transfer_motion(t, motion) - S.apply_linear(motion)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ExpressionTransfer, LocalFramesFollowALocalRotationAndScale) {
  // Fitted = template scaled by 1.5 and rotated by 30° about z (in the target frame), while the
  // similarity given is the identity: the local frames must recover that rotation and scale.
  const Mesh m = test::sphere_mesh(1, 2);
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::MatrixX3d fitted = 1.5 * (m.V * Rz.transpose());
  const ExpressionTransfer local =
      prepare_expression_transfer(m.V, m.F, fitted, Similarity{}, {.mode = TransferMode::LocalFrames});
  const ExpressionTransfer global = prepare_expression_transfer(m.V, m.F, fitted, Similarity{});
  const Eigen::MatrixX3d motion = some_motion(m.vertex_count());
  const Eigen::MatrixX3d expected = 1.5 * (motion * Rz.transpose());
  EXPECT_LT((transfer_motion(local, motion) - expected).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT((transfer_motion(global, motion) - expected).cwiseAbs().maxCoeff(), 0.1);
}

TEST(ExpressionTransfer, LocalScaleIsClamped) {
  const Mesh m = test::sphere_mesh(1, 1);
  const ExpressionTransfer t = prepare_expression_transfer(m.V, m.F, 10.0 * m.V, Similarity{},
                                                           {.mode = TransferMode::LocalFrames, .max_scale_ratio = 2.0});
  for (const Eigen::Matrix3d& A : t.map) EXPECT_NEAR(A.determinant(), 8.0, 1e-9);  // 2³, not 10³
}

TEST(ExpressionTransfer, MismatchedSizesAreRejected) {
  const Mesh m = test::sphere_mesh(1, 1);
  EXPECT_THROW(prepare_expression_transfer(m.V, m.F, m.V.topRows(3), Similarity{}), InvalidInputError);
  const ExpressionTransfer t = prepare_expression_transfer(m.V, m.F, m.V, Similarity{});
  EXPECT_THROW(transfer_motion(t, m.V.topRows(3)), InvalidInputError);
}

TEST(BlendMotions, IsLinearInTheWeights) {
  const Eigen::MatrixX3d N = some_motion(10), A = some_motion(10) * 2.0, B = Eigen::MatrixX3d::Ones(10, 3);
  EXPECT_EQ(blend_motions(N, {A, B}, {0.0, 0.0}), N);
  EXPECT_LT((blend_motions(N, {A, B}, {0.25, -1.0}) - (N + 0.25 * A - B)).cwiseAbs().maxCoeff(), 1e-15);
}

}  // namespace
}  // namespace fx
