// Tests of fit/project_skin.
#include "fit/project_skin.h"

#include "test_support.h"

#include <gtest/gtest.h>

namespace fx::fit {
namespace {

// Skin just off the target lands on it; absent vertices are not snapped, nor are non-skin
// ones, and the absent ones follow their neighbours' displacement (harmonically).
TEST(ProjectSkin, SnapsTheSkinButNotAbsentVertices) {
  const Mesh target = test::sphere_mesh(1.0, 4), tmpl = test::sphere_mesh(1.0, 3);
  Eigen::MatrixX3d X = 1.02 * tmpl.V;
  std::vector<char> skin(static_cast<std::size_t>(tmpl.vertex_count()), 1), absent(skin.size(), 0);
  absent[3] = 1;
  const TargetSurface surface(target.V, target.F);
  const ProjectionResult p = project_skin(X, tmpl.F, skin, absent, surface, 1.0, {});
  EXPECT_FALSE(p.snapped[3]);
  EXPECT_EQ(p.snapped_count, tmpl.vertex_count() - 1);
  for (int v = 0; v < tmpl.vertex_count(); ++v) EXPECT_NEAR(X.row(v).norm(), 1.0, 3e-3) << v;
}

}  // namespace
}  // namespace fx::fit
