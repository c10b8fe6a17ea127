// Tests of src/core/io/weights_csv.cpp: animation weights files and expression sweeps.
#include "core/io/weights_csv.h"
#include "core/errors.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

namespace fx {
namespace {

TEST(WeightsCsv, ReadsFramesAndFillsUnnamedWeightsWithZero) {
  test::TempDir dir;
  test::write_text(dir.file("w.csv"), "frame,name,weight\n0,smile,0.5\n# comment\n2, blink , 1\n2,smile,0.25\n");
  const MorphAnimation a = read_weights_csv(dir.file("w.csv"), {"blink", "smile"}, 10);
  ASSERT_EQ(a.times.size(), 3u);
  EXPECT_DOUBLE_EQ(a.times[2], 0.2);
  ASSERT_EQ(a.weights.rows(), 3);
  ASSERT_EQ(a.weights.cols(), 2);
  EXPECT_EQ(a.weights(0, 1), 0.5);
  EXPECT_EQ(a.weights(1, 0), 0.0);
  EXPECT_EQ(a.weights(1, 1), 0.0);
  EXPECT_EQ(a.weights(2, 0), 1.0);
  EXPECT_EQ(a.weights(2, 1), 0.25);
  EXPECT_EQ(a.name, "w");
}

TEST(WeightsCsv, MalformedRowsNameFileAndLine) {
  test::TempDir dir;
  auto error_of = [&](const std::string& text) {
    test::write_text(dir.file("bad.csv"), text);
    try {
      read_weights_csv(dir.file("bad.csv"), {"smile"});
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("0,smile,1\n1,frown,1\n").find("bad.csv:2"), std::string::npos);
  EXPECT_NE(error_of("0,smile,1\n1,frown,1\n").find("frown"), std::string::npos);
  EXPECT_NE(error_of("x,smile,1\n").find("bad.csv:1"), std::string::npos);
  EXPECT_NE(error_of("0,smile,abc\n").find("not a number"), std::string::npos);
  EXPECT_NE(error_of("0,smile\n").find("expected"), std::string::npos);
  EXPECT_NE(error_of("-1,smile,1\n").find("integer"), std::string::npos);
  EXPECT_NE(error_of("frame,name,weight\n").find("no weights"), std::string::npos);
}

TEST(ExpressionSweep, RaisesEachExpressionInTurn) {
  const MorphAnimation a = expression_sweep({"a", "b"}, 4, 20);
  ASSERT_EQ(a.weights.rows(), 9);
  EXPECT_DOUBLE_EQ(a.times.back(), 8.0 / 20);
  const double expected_a[] = {0, 0.5, 1, 0.5, 0, 0, 0, 0, 0};
  for (int f = 0; f < 9; ++f) {
    EXPECT_DOUBLE_EQ(a.weights(f, 0), expected_a[f]) << f;
    EXPECT_DOUBLE_EQ(a.weights(f, 1), f >= 4 ? expected_a[f - 4] : 0.0) << f;
  }
  EXPECT_THROW(expression_sweep({"a"}, 1), InvalidInputError);
}

}  // namespace
}  // namespace fx
