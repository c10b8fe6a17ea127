// Tests of core/io/ljson_io: menpo's LJSON landmark files.
#include "core/io/ljson_io.h"

#include "core/errors.h"
#include "core/io/landmark_io.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <sstream>

namespace fx {
namespace {

// An LJSON file as menpo's LJSONExporter writes one (version 3; json.dump with indent=4,
// separators=(',', ': '), sort_keys=True): a group of a LabelledPointUndirectedGraph, its
// `labels` (face_ibug_68's seven, masks as index lists) before its `landmarks` (`connectivity`,
// then `points`); point 30 missing (menpo writes NaN as null).
std::string menpo_ljson(int dims, const std::string& group = "face_ibug_68") {
  const std::pair<const char*, std::pair<int, int>> labels[] = {
      {"jaw", {0, 16}},       {"left_eyebrow", {17, 21}}, {"right_eyebrow", {22, 26}}, {"nose", {27, 35}},
      {"left_eye", {36, 41}}, {"right_eye", {42, 47}},    {"mouth", {48, 67}}};
  std::ostringstream o;
  o << "{\n    \"groups\": {\n        \"" << group << "\": {\n            \"labels\": [\n";
  for (std::size_t l = 0; l < 7; ++l) {
    o << "                {\n                    \"label\": \"" << labels[l].first << "\",\n                    \"mask\": [";
    for (int k = labels[l].second.first; k <= labels[l].second.second; ++k)
      o << (k > labels[l].second.first ? ",\n" : "\n") << "                        " << k;
    o << "\n                    ]\n                }" << (l + 1 < 7 ? "," : "") << "\n";
  }
  o << "            ],\n            \"landmarks\": {\n                \"connectivity\": [\n                    [\n"
       "                        0,\n                        1\n                    ]\n                ],\n"
       "                \"points\": [\n";
  for (int k = 0; k < 68; ++k) {
    o << "                    [\n";
    for (int a = 0; a < dims; ++a) {
      o << "                        ";
      if (k == 30)
        o << "null";
      else
        o << (k + 0.25 * a);
      o << (a + 1 < dims ? ",\n" : "\n");
    }
    o << "                    ]" << (k + 1 < 68 ? "," : "") << "\n";
  }
  o << "                ]\n            }\n        }\n    },\n    \"version\": 3\n}";
  return o.str();
}

TEST(Ljson, ReadsMenposLayoutWithTheIbugNames) {
  test::TempDir dir;
  test::write_text(dir.file("scan.ljson"), menpo_ljson(3));
  const LandmarkSet s = read_ljson(dir.file("scan.ljson"));
  ASSERT_EQ(s.points.size(), 67u);  // the missing point left out
  EXPECT_EQ(s.find(ibug_name(30)), nullptr);
  const Landmark* eye = s.find(ibug_name(36));
  ASSERT_NE(eye, nullptr);
  EXPECT_EQ(eye->xyz, Eigen::Vector3d(36, 36.25, 36.5));
  // Wherever a landmark file is read (--manual, --target-landmarks, the CSV lists).
  const LandmarkSet via = read_landmarks(dir.file("scan.ljson"));
  EXPECT_EQ(via.points.size(), 67u);
  test::write_text(dir.file("scan.json"), menpo_ljson(3));  // LJSON content under .json
  EXPECT_EQ(read_landmarks(dir.file("scan.json")).find("right_eye_outer")->xyz, eye->xyz);
}

TEST(Ljson, VersionTwoAndOtherCountsAreNamedByTheirLabels) {
  test::TempDir dir;
  test::write_text(dir.file("v2.ljson"),
                   R"({"version": 2, "labels": [{"label": "tip", "mask": [1]}, {"label": "eye", "mask": [0, 2]}],
                       "landmarks": {"points": [[0, 0, 1], [1, 0, 1], [2, 0, 1]], "connectivity": []}})");
  const LandmarkSet s = read_ljson(dir.file("v2.ljson"));
  ASSERT_EQ(s.points.size(), 3u);
  EXPECT_EQ(s.points[0].name, "eye_0");
  EXPECT_EQ(s.points[1].name, "tip_0");
  EXPECT_EQ(s.points[2].name, "eye_1");
}

TEST(Ljson, ImagePointsAndMalformedFilesAreRefusedNamingTheFile) {
  test::TempDir dir;
  test::write_text(dir.file("image.ljson"), menpo_ljson(2));
  try {
    read_ljson(dir.file("image.ljson"));
    FAIL() << "2D points accepted";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("image.ljson"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("2D"), std::string::npos);
  }
  test::write_text(dir.file("empty.ljson"), R"({"version": 3, "groups": {}})");
  EXPECT_THROW(read_ljson(dir.file("empty.ljson")), ParseError);
  test::write_text(dir.file("mask.ljson"),
                   R"({"labels": [{"label": "x", "mask": [5]}], "landmarks": {"points": [[0, 0, 0]]}})");
  EXPECT_THROW(read_ljson(dir.file("mask.ljson")), ParseError);
  test::write_text(dir.file("broken.ljson"), "{\"groups\": ");
  EXPECT_THROW(read_ljson(dir.file("broken.ljson")), ParseError);
}

// Written and read back: the same points; iBUG sets as the 68 in order, null where missing.
TEST(Ljson, WrittenAndReadBackTheSamePoints) {
  test::TempDir dir;
  LandmarkSet ibug;
  for (int k : {36, 45, 30, 48, 54})
    ibug.points.push_back({ibug_name(k), Eigen::Vector3d(k, -k, 0.5 * k), -1, Eigen::Vector3d::Zero(), -1});
  write_ljson(ibug, dir.file("out.ljson"));
  const LandmarkSet back = read_ljson(dir.file("out.ljson"));
  ASSERT_EQ(back.points.size(), 5u);
  for (const Landmark& l : ibug.points) {
    ASSERT_NE(back.find(l.name), nullptr) << l.name;
    EXPECT_EQ(back.find(l.name)->xyz, l.xyz);
  }
  LandmarkSet named;
  named.points.push_back({"pronasale", Eigen::Vector3d(1, 2, 3), -1, Eigen::Vector3d::Zero(), -1});
  write_ljson(named, dir.file("named.ljson"));
  const LandmarkSet other = read_ljson(dir.file("named.ljson"));
  ASSERT_EQ(other.points.size(), 1u);
  EXPECT_EQ(other.points[0].name, "all_0");
  EXPECT_EQ(other.points[0].xyz, Eigen::Vector3d(1, 2, 3));
}

}  // namespace
}  // namespace fx
