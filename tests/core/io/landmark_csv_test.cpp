// Tests of core/io/landmark_csv.
#include "core/io/landmark_csv.h"

#include "core/errors.h"
#include "core/io/landmark_io.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx {
namespace {

TEST(LandmarkCsv, ReadsNameXyzRowsWithOrWithoutAHeader) {
  test::TempDir dir;
  test::write_text(dir.file("a.csv"), "name,x,y,z\n# picked by hand\nnose_tip, 1, 2.5, -3\n\nright_eye_outer,4,5,6e-1\n");
  const LandmarkSet s = read_landmarks_csv(dir.file("a.csv"));
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_EQ(s.points[0].name, "nose_tip");
  EXPECT_EQ(s.points[0].xyz, Eigen::Vector3d(1, 2.5, -3));
  EXPECT_EQ(s.points[1].xyz, Eigen::Vector3d(4, 5, 0.6));
  test::write_text(dir.file("b.csv"), "nose_tip,1,2,3\n");
  EXPECT_EQ(read_landmarks(dir.file("b.csv")).points.size(), 1u);  // wherever landmark files are read
}

TEST(LandmarkCsv, BadRowsAreRefusedWithTheirLine) {
  test::TempDir dir;
  test::write_text(dir.file("short.csv"), "nose_tip,1,2,3\nchin,1,2\n");
  try {
    read_landmarks_csv(dir.file("short.csv"));
    FAIL() << "a short row accepted";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("short.csv"), std::string::npos);
  }
  test::write_text(dir.file("nan.csv"), "chin,1,nan,3\n");
  EXPECT_THROW(read_landmarks_csv(dir.file("nan.csv")), ParseError);
  test::write_text(dir.file("word.csv"), "chin,1,two,3\n");
  EXPECT_THROW(read_landmarks_csv(dir.file("word.csv")), ParseError);
  test::write_text(dir.file("none.csv"), "name,x,y,z\n");
  EXPECT_THROW(read_landmarks_csv(dir.file("none.csv")), ParseError);
}

}  // namespace
}  // namespace fx
