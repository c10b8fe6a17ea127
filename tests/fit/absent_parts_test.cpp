// Tests of fit/absent_parts: the template's hidden parts a target lacks.
#include "fit/absent_parts.h"

#include "test_support.h"

#include <gtest/gtest.h>

namespace fx::fit {
namespace {

struct Case {
  Mesh tmpl = test::sphere_mesh(1.0, 3);
  std::vector<char> skin = std::vector<char>(static_cast<std::size_t>(tmpl.vertex_count()), 1);
  std::vector<char> hidden = std::vector<char>(static_cast<std::size_t>(tmpl.vertex_count()), 0);
  LandmarkSet none;
  FitInput in() const { return {&tmpl.V, &tmpl.F, &skin, &none, &tmpl.V, &tmpl.F, &none}; }
};

// Without hidden parts nothing is absent.
TEST(AbsentParts, NoHiddenPartsNoneAbsent) {
  const Case c;
  const TargetSurface target(c.tmpl.V, c.tmpl.F);
  const AbsentParts a = find_absent_parts(c.tmpl.V, c.in(), target, 1.0, {});
  ASSERT_EQ(a.absent.size(), c.skin.size());
  EXPECT_TRUE(std::none_of(a.absent.begin(), a.absent.end(), [](char x) { return x != 0; }));
  EXPECT_EQ(a.parts + a.vertices + a.untested_parts + a.untested_vertices, 0);
}

// A hidden cap of the sphere: on the sphere itself (its surface there is open to the sky, as
// exposed as nothing hidden is) it is absent; a part smaller than AbsentPartParams::min_tested is
// not tested but kept in the template's shape all the same.
TEST(AbsentParts, AHiddenCapOverOpenSurfaceIsAbsentASmallOneUntested) {
  Case c;
  for (int v = 0; v < c.tmpl.vertex_count(); ++v) c.hidden[static_cast<std::size_t>(v)] = c.tmpl.V(v, 2) > 0.8;
  FitInput in = c.in();
  in.hidden = &c.hidden;
  const TargetSurface target(c.tmpl.V, c.tmpl.F);
  const AbsentParts a = find_absent_parts(c.tmpl.V, in, target, 1.0, {});
  const int cap = static_cast<int>(std::count(c.hidden.begin(), c.hidden.end(), 1));
  ASSERT_GE(cap, 16);
  EXPECT_EQ(a.parts, 1);
  EXPECT_EQ(a.vertices, cap);
  FitParams p;
  p.absent_parts.min_tested = cap + 1;
  const AbsentParts b = find_absent_parts(c.tmpl.V, in, target, 1.0, p);
  EXPECT_EQ(b.parts, 0);
  EXPECT_EQ(b.untested_parts, 1);
  EXPECT_EQ(b.untested_vertices, cap);
  EXPECT_EQ(std::count(b.absent.begin(), b.absent.end(), 1), cap);
}

}  // namespace
}  // namespace fx::fit
