// Tests of src/core/io/landmark_io.cpp: landmark files.
#include "core/io/landmark_io.h"
#include "core/errors.h"
#include "core/io/mesh_io.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx {
namespace {

TEST(LandmarkJson, RoundTripKeepsEveryField) {
  test::TempDir dir;
  LandmarkSet s;
  s.points.push_back({"nose_tip", Eigen::Vector3d(0.1, 0.2, 13.0691), 17, Eigen::Vector3d(0.2, 0.3, 0.5), 0.75});
  s.points.push_back({"chin", Eigen::Vector3d(0, -7.5671, 10.432), -1, Eigen::Vector3d::Zero(), -1});
  write_landmarks_json(s, dir.file("l.json"));
  const LandmarkSet r = read_landmarks(dir.file("l.json"));
  ASSERT_EQ(r.points.size(), 2u);
  const Landmark* n = r.find("nose_tip");
  ASSERT_NE(n, nullptr);
  EXPECT_EQ(n->xyz, s.points[0].xyz);
  EXPECT_EQ(n->triangle, 17);
  EXPECT_EQ(n->barycentric, s.points[0].barycentric);
  EXPECT_DOUBLE_EQ(n->confidence, 0.75);
  EXPECT_EQ(r.find("chin")->triangle, -1);
}

TEST(LandmarkJson, PlainArraysAndErrors) {
  test::TempDir dir;
  test::write_text(dir.file("a.json"), R"({"landmarks": {"nose_tip": [1, 2, 3]}})");
  EXPECT_EQ(read_landmarks(dir.file("a.json")).find("nose_tip")->xyz, Eigen::Vector3d(1, 2, 3));
  test::write_text(dir.file("bad.json"), R"({"landmarks": {"nose_tip": [1, 2]}})");
  EXPECT_THROW(read_landmarks(dir.file("bad.json")), ParseError);
  test::write_text(dir.file("broken.json"), R"({"landmarks": )");
  EXPECT_THROW(read_landmarks(dir.file("broken.json")), ParseError);
  test::write_text(dir.file("empty.json"), "");
  EXPECT_THROW(read_landmarks(dir.file("empty.json")), ParseError);
}

// A file naming an iBUG point by number pairs with a template naming it by its semantic name: the
// readers give every point its canonical name (a fit once dropped 9 of 68 given points for this).
TEST(LandmarkNames, NumberedIbugPointsTakeTheirSemanticNames) {
  test::TempDir dir;
  test::write_text(dir.file("n.json"),
                   R"({"landmarks": {"ibug68_36": [1, 2, 3], "ibug68_37": [4, 5, 6], "own": [0, 0, 1]}})");
  const LandmarkSet j = read_landmarks(dir.file("n.json"));
  ASSERT_NE(j.find("right_eye_outer"), nullptr);
  EXPECT_EQ(j.find("right_eye_outer")->xyz, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(j.find("ibug68_36"), nullptr);
  EXPECT_NE(j.find("ibug68_37"), nullptr);  // no semantic name: stays numbered
  EXPECT_NE(j.find("own"), nullptr);        // not an iBUG point: kept as given
  test::write_text(dir.file("n.pp"),
                   R"(<PickedPoints><point x="1" y="2" z="3" active="1" name="ibug68_30"/></PickedPoints>)");
  EXPECT_NE(read_landmarks(dir.file("n.pp")).find("nose_tip"), nullptr);
  const Mesh cube = test::cube_mesh();
  test::write_text(dir.file("v.json"), R"({"landmarks": {"ibug68_08": 6}})");
  EXPECT_NE(read_landmarks(dir.file("v.json"), &cube).find("chin"), nullptr);
  // The same point under both names is an error naming the point.
  test::write_text(dir.file("twice.json"), R"({"landmarks": {"nose_tip": [1, 2, 3], "ibug68_30": [1, 2, 3]}})");
  try {
    read_landmarks(dir.file("twice.json"));
    ADD_FAILURE() << "no error for a point given twice";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("nose_tip"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("twice.json"), std::string::npos) << e.what();
  }
}

TEST(LandmarkVertices, IdsPlacedOnTheMeshAndRangeChecked) {
  test::TempDir dir;
  const Mesh cube = test::cube_mesh();
  test::write_text(dir.file("v.json"), R"({"landmarks": {"nose_tip": 6, "chin": 0}})");
  const LandmarkSet s = read_landmarks(dir.file("v.json"), &cube);
  EXPECT_EQ(s.find("nose_tip")->xyz, Eigen::Vector3d(1, 1, 1));
  const Landmark* c = s.find("chin");
  ASSERT_GE(c->triangle, 0);
  EXPECT_EQ(
      cube.F(c->triangle, static_cast<int>(std::distance(
                              c->barycentric.data(), std::max_element(c->barycentric.data(), c->barycentric.data() + 3)))),
      0);
  test::write_text(dir.file("out.json"), R"({"landmarks": {"nose_tip": 8}})");
  EXPECT_THROW(read_landmarks(dir.file("out.json"), &cube), InvalidInputError);
  EXPECT_THROW(read_landmarks(dir.file("v.json")), InvalidInputError);  // ids without a mesh
}

TEST(LandmarkRealData, PickedPointsAndIctVertexIndices) {
  FX_REQUIRE_SHARED(shared);
  const LandmarkSet pp = read_landmarks((shared / "bench/ict-dev/ict-01-scan-cm/manual_landmarks.pp").string());
  ASSERT_EQ(pp.points.size(), 9u);
  EXPECT_NEAR(pp.find("nose_tip")->xyz.z(), 13.46636, 1e-9);
  const Mesh t = read_mesh((shared / "data/ict-facekit/template/neutral.obj").string());
  const LandmarkSet ict = read_landmarks((shared / "data/ict-facekit/FaceXModel/vertex_indices.json").string(), &t);
  ASSERT_EQ(ict.points.size(), 68u);
  // Field notes: nose tip (landmark 30) at (0, 0.41, 13.07); outer eye corners at x = -/+4.46.
  EXPECT_NEAR(ict.find("nose_tip")->xyz.z(), 13.07, 0.01);
  EXPECT_NEAR(ict.find("right_eye_outer")->xyz.x(), -4.46, 0.01);
  EXPECT_NEAR(ict.find("left_eye_outer")->xyz.x(), 4.46, 0.01);
}

TEST(LandmarkPickedPoints, RejectsNonPp) {
  test::TempDir dir;
  test::write_text(dir.file("x.pp"), "<html></html>");
  EXPECT_THROW(read_landmarks(dir.file("x.pp")), ParseError);
}

}  // namespace
}  // namespace fx
