// Tests of src/core/deform/expression_contacts.cpp: contacts an expression makes, kept on a target.
#include "core/deform/expression_contacts.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace fx {
namespace {

// Two lids as flat strips of unit squares (11 columns, 3 rows each): the upper one at y = 1…3,
// the lower one at y = −3…−1 (shifted by 0.25 in x and −0.1 in z, so that each contact pair lies
// in neighbouring cells of the search grid in every axis), their margins (y = ±1) 2 apart. On the
// "blink" the upper margin comes down to 0.1 above the lower one, its middle row half as far, its
// top row and the lower lid stay still. A lash (a strip of two rows, no skin) rides just in front
// of the upper margin and moves with it; a "tooth" (the same strip, no skin), 1 in front of the
// upper lid's middle row, moves on the blink too (as a vertex of ICT's mouth socket does) but
// touches no lid and rides on nothing.
struct Lids {
  static constexpr int kColumns = 11, kRows = 3, kLidVertices = 2 * kColumns * kRows;
  Eigen::MatrixX3d neutral, blink;
  Eigen::MatrixX3i F;
  std::vector<char> skin;
  Lids() : neutral(kLidVertices + 4 * kColumns, 3), F(2 * 2 * (kColumns - 1) * (kRows - 1) + 4 * (kColumns - 1), 3) {
    int t = 0;
    const auto quads = [&](int base, int rows) {
      for (int r = 0; r + 1 < rows; ++r)
        for (int c = 0; c + 1 < kColumns; ++c) {
          const int a = base + r * kColumns + c, b = a + 1, d = a + kColumns, e = d + 1;
          F.row(t++) << a, b, e;
          F.row(t++) << a, e, d;
        }
    };
    for (int lid = 0; lid < 2; ++lid) {
      const int base = lid * kColumns * kRows;
      for (int r = 0; r < kRows; ++r)
        for (int c = 0; c < kColumns; ++c)
          neutral.row(base + r * kColumns + c) << c + (lid == 0 ? 0.0 : 0.25), lid == 0 ? 1 + r : -1 - r,
              lid == 0 ? 0.0 : -0.1;
      quads(base, kRows);
    }
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < kColumns; ++c) neutral.row(lash(r, c)) << c, 1.2 + 0.2 * r, 0.5;
    quads(kLidVertices, 2);
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < kColumns; ++c) neutral.row(tooth(r, c)) << c, 2 + 0.2 * r, 1.0;
    quads(kLidVertices + 2 * kColumns, 2);
    blink = neutral;
    for (int c = 0; c < kColumns; ++c) {
      blink(margin(0, c), 1) -= 1.9, blink(kColumns + c, 1) -= 0.95;
      blink(lash(0, c), 1) -= 1.9, blink(lash(1, c), 1) -= 1.9;
      blink(tooth(0, c), 1) -= 0.5, blink(tooth(1, c), 1) -= 0.5;
    }
    skin.assign(neutral.rows(), 0);
    std::fill(skin.begin(), skin.begin() + kLidVertices, 1);
  }
  static int margin(int lid, int column) { return lid * kColumns * kRows + column; }
  static int lash(int row, int column) { return kLidVertices + row * kColumns + column; }
  static int tooth(int row, int column) { return kLidVertices + (2 + row) * kColumns + column; }
  std::vector<char> lids() const { return skin; }  // the region: both lids
  // The lash lies 0.54 from the upper margin, the tooth 1 from the middle row.
  std::vector<int> anchors() const { return riding_anchors(F, neutral, lids(), skin, 0.6); }
};

constexpr ContactParams kParams{.touching = 0.3, .apart = 1.0, .still = 0.01};

ExpressionTransfer identity_transfer(Eigen::Index rows) {
  return {std::vector<Eigen::Matrix3d>(rows, Eigen::Matrix3d::Identity())};
}

TEST(ExpressionContacts, FindsTheMarginsThatCloseAndNothingElse) {
  const Lids lids;
  const auto pairs = expression_contacts(lids.neutral, lids.blink, lids.lids(), kParams);
  ASSERT_EQ(pairs.size(), static_cast<std::size_t>(Lids::kColumns));
  for (const auto& [i, j] : pairs) {
    EXPECT_LT(i, j);
    // Each upper margin vertex with the lower margin vertex below it.
    EXPECT_LT(i, Lids::kColumns);
    EXPECT_EQ(j, Lids::margin(1, i));
  }
}

TEST(ExpressionContacts, NoneWithoutThresholdsOrWhereTheVerticesWereCloseAlready) {
  const Lids lids;
  EXPECT_TRUE(expression_contacts(lids.neutral, lids.blink, lids.lids(), {}).empty());
  ContactParams far = kParams;
  far.apart = 2.5;  // the margins were only 2 apart: neighbours, not a contact the blink makes
  EXPECT_TRUE(expression_contacts(lids.neutral, lids.blink, lids.lids(), far).empty());
  std::vector<char> none(lids.neutral.rows(), 0);
  EXPECT_TRUE(expression_contacts(lids.neutral, lids.blink, none, kParams).empty());
}

TEST(ExpressionContacts, AFitLikeTheTemplateIsLeftAsTheTransferMadeIt) {
  const Lids lids;
  const Eigen::MatrixX3d motion = lids.blink - lids.neutral;
  const auto pairs = expression_contacts(lids.neutral, lids.blink, lids.lids(), kParams);
  const Eigen::MatrixX3d kept = keep_contacts(lids.F, lids.neutral, motion, lids.neutral, motion, pairs,
                                              identity_transfer(motion.rows()), lids.lids(), lids.anchors(), kParams);
  EXPECT_LT((kept - motion).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ExpressionContacts, LidsFittedWiderApartStillClose) {
  const Lids lids;
  // The fitted upper lid stands 0.5 higher: the plain transfer leaves the blink 0.6 open.
  Eigen::MatrixX3d fitted = lids.neutral;
  for (int v = 0; v < Lids::kColumns * Lids::kRows; ++v) fitted(v, 1) += 0.5;
  const Eigen::MatrixX3d template_motion = lids.blink - lids.neutral;
  const auto pairs = expression_contacts(lids.neutral, lids.blink, lids.lids(), kParams);
  const Eigen::MatrixX3d kept = keep_contacts(lids.F, fitted, template_motion, lids.neutral, template_motion, pairs,
                                              identity_transfer(fitted.rows()), lids.lids(), lids.anchors(), kParams);
  const Eigen::MatrixX3d closed = fitted + kept;
  for (int c = 0; c < Lids::kColumns; ++c) {
    EXPECT_NEAR(closed(Lids::margin(0, c), 1) - closed(Lids::margin(1, c), 1), 0.1, 1e-9);
    // The upper lid, which moves on the template, closes it; the still lower lid stays.
    EXPECT_LT((closed.row(Lids::margin(1, c)) - fitted.row(Lids::margin(1, c))).norm(), 1e-12);
    const int top = 2 * Lids::kColumns + c;  // still on the template: unchanged
    EXPECT_LT((closed.row(top) - fitted.row(top)).norm(), 1e-12);
    // The middle row takes part of the correction: between the plain transfer and the margin's.
    const int middle = Lids::kColumns + c;
    const double plain = fitted(middle, 1) + template_motion(middle, 1);
    EXPECT_LT(closed(middle, 1), plain - 1e-3);
    EXPECT_GT(closed(middle, 1), plain - 0.5);
    // The lash rides on the margin: it takes the margin's correction.
    for (int r = 0; r < 2; ++r)
      EXPECT_LT((kept.row(Lids::lash(r, c)) - template_motion.row(Lids::lash(r, c)) -
                 (kept.row(Lids::margin(0, c)) - template_motion.row(Lids::margin(0, c))))
                    .norm(),
                1e-12);
  }
}

TEST(ExpressionContacts, PiecesRideOnTheRegionOnlyWhereTheyTouchIt) {
  const Lids lids;
  const std::vector<int> anchors = lids.anchors();
  for (int c = 0; c < Lids::kColumns; ++c) {
    // Each lash vertex on the upper margin vertex nearest it; the tooth on nothing.
    EXPECT_EQ(anchors[Lids::lash(0, c)], Lids::margin(0, c));
    EXPECT_EQ(anchors[Lids::lash(1, c)], Lids::margin(0, c));  // 0.64 from it, 0.78 from the row above
    EXPECT_EQ(anchors[Lids::tooth(0, c)], -1);
    EXPECT_EQ(anchors[Lids::tooth(1, c)], -1);
    EXPECT_EQ(anchors[Lids::margin(0, c)], -1);  // skin rides on nothing
  }
  // Too short a reach: the lash rides on nothing either.
  const std::vector<int> none = riding_anchors(lids.F, lids.neutral, lids.lids(), lids.skin, 0.5);
  EXPECT_TRUE(std::all_of(none.begin(), none.end(), [](int a) { return a < 0; }));

  // Lids fitted wider apart: the correction closes them and the lash follows, the tooth, which
  // moves on the blink, keeps the plain transfer's motion.
  Eigen::MatrixX3d fitted = lids.neutral;
  for (int v = 0; v < Lids::kColumns * Lids::kRows; ++v) fitted(v, 1) += 0.5;
  const Eigen::MatrixX3d template_motion = lids.blink - lids.neutral;
  const auto pairs = expression_contacts(lids.neutral, lids.blink, lids.lids(), kParams);
  const Eigen::MatrixX3d kept = keep_contacts(lids.F, fitted, template_motion, lids.neutral, template_motion, pairs,
                                              identity_transfer(fitted.rows()), lids.lids(), anchors, kParams);
  for (int c = 0; c < Lids::kColumns; ++c) {
    EXPECT_GT((kept.row(Lids::lash(0, c)) - template_motion.row(Lids::lash(0, c))).norm(), 0.4);
    EXPECT_LT((kept.row(Lids::tooth(0, c)) - template_motion.row(Lids::tooth(0, c))).norm(), 1e-12);
  }
}

TEST(ExpressionContacts, TheTemplatesOffsetIsCarriedByTheTransfer) {
  // A target twice the template's size, its upper lid 1 higher than twice the template's: the
  // blink must close to twice the template's gap (0.2).
  const Lids lids;
  Eigen::MatrixX3d fitted = 2 * lids.neutral;
  for (int v = 0; v < Lids::kColumns * Lids::kRows; ++v) fitted(v, 1) += 1.0;
  const Eigen::MatrixX3d template_motion = lids.blink - lids.neutral;
  const ExpressionTransfer twice{std::vector<Eigen::Matrix3d>(fitted.rows(), 2 * Eigen::Matrix3d::Identity())};
  const auto pairs = expression_contacts(lids.neutral, lids.blink, lids.lids(), kParams);
  const Eigen::MatrixX3d kept = keep_contacts(lids.F, fitted, transfer_motion(twice, template_motion), lids.neutral,
                                              template_motion, pairs, twice, lids.lids(), lids.anchors(), kParams);
  const Eigen::MatrixX3d closed = fitted + kept;
  for (int c = 0; c < Lids::kColumns; ++c)
    EXPECT_NEAR(closed(Lids::margin(0, c), 1) - closed(Lids::margin(1, c), 1), 0.2, 1e-9);
}

}  // namespace
}  // namespace fx
