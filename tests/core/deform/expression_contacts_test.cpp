// Tests of src/core/deform/expression_contacts.cpp: contacts an expression makes, kept on a target.
#include "core/deform/expression_contacts.h"

#include <gtest/gtest.h>

#include <vector>

namespace fx {
namespace {

// Two lids as flat strips of unit squares (11 columns, 3 rows each): the upper one at y = 1…3,
// the lower one at y = −3…−1, their margins (y = ±1) 2 apart. On the "blink" the upper margin
// comes down to 0.1 above the lower one, its middle row half as far, its top row and the lower
// lid stay still.
struct Lids {
  static constexpr int kColumns = 11, kRows = 3;
  Eigen::MatrixX3d neutral, blink;
  Eigen::MatrixX3i F;
  Lids() : neutral(2 * kColumns * kRows, 3), F(2 * 2 * (kColumns - 1) * (kRows - 1), 3) {
    int t = 0;
    for (int lid = 0; lid < 2; ++lid) {
      const int base = lid * kColumns * kRows;
      for (int r = 0; r < kRows; ++r)
        for (int c = 0; c < kColumns; ++c) neutral.row(base + r * kColumns + c) << c, lid == 0 ? 1 + r : -1 - r, 0;
      for (int r = 0; r + 1 < kRows; ++r)
        for (int c = 0; c + 1 < kColumns; ++c) {
          const int a = base + r * kColumns + c, b = a + 1, d = a + kColumns, e = d + 1;
          F.row(t++) << a, b, e;
          F.row(t++) << a, e, d;
        }
    }
    blink = neutral;
    for (int c = 0; c < kColumns; ++c) blink(margin(0, c), 1) -= 1.9, blink(kColumns + c, 1) -= 0.95;
  }
  static int margin(int lid, int column) { return lid * kColumns * kRows + column; }
  std::vector<char> all() const { return std::vector<char>(neutral.rows(), 1); }
};

constexpr ContactParams kParams{.touching = 0.3, .apart = 1.0, .still = 0.01};

ExpressionTransfer identity_transfer(Eigen::Index rows) {
  return {std::vector<Eigen::Matrix3d>(rows, Eigen::Matrix3d::Identity())};
}

TEST(ExpressionContacts, FindsTheMarginsThatCloseAndNothingElse) {
  const Lids lids;
  const auto pairs = expression_contacts(lids.neutral, lids.blink, lids.all(), kParams);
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
  EXPECT_TRUE(expression_contacts(lids.neutral, lids.blink, lids.all(), {}).empty());
  ContactParams far = kParams;
  far.apart = 2.5;  // the margins were only 2 apart: neighbours, not a contact the blink makes
  EXPECT_TRUE(expression_contacts(lids.neutral, lids.blink, lids.all(), far).empty());
  std::vector<char> none(lids.neutral.rows(), 0);
  EXPECT_TRUE(expression_contacts(lids.neutral, lids.blink, none, kParams).empty());
}

TEST(ExpressionContacts, AFitLikeTheTemplateIsLeftAsTheTransferMadeIt) {
  const Lids lids;
  const Eigen::MatrixX3d motion = lids.blink - lids.neutral;
  const auto pairs = expression_contacts(lids.neutral, lids.blink, lids.all(), kParams);
  const Eigen::MatrixX3d kept =
      keep_contacts(lids.F, lids.neutral, motion, lids.neutral, motion, pairs, identity_transfer(motion.rows()), kParams);
  EXPECT_LT((kept - motion).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ExpressionContacts, LidsFittedWiderApartStillClose) {
  const Lids lids;
  // The fitted upper lid stands 0.5 higher: the plain transfer leaves the blink 0.6 open.
  Eigen::MatrixX3d fitted = lids.neutral;
  for (int v = 0; v < Lids::kColumns * Lids::kRows; ++v) fitted(v, 1) += 0.5;
  const Eigen::MatrixX3d template_motion = lids.blink - lids.neutral;
  const auto pairs = expression_contacts(lids.neutral, lids.blink, lids.all(), kParams);
  const Eigen::MatrixX3d kept = keep_contacts(lids.F, fitted, template_motion, lids.neutral, template_motion, pairs,
                                              identity_transfer(fitted.rows()), kParams);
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
  }
}

}  // namespace
}  // namespace fx
