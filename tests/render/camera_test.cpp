// Tests of render/camera.cpp: projection, pixel rays and framing.
#include "render/camera.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace fx::render {
namespace {

TEST(Camera, ProjectInvertsPixelRay) {
  for (bool ortho : {false, true}) {
    Camera c = frame_sphere(Eigen::Vector3d(1, 2, 3), 2.0, Eigen::Vector3d(0.3, -0.2, -1), Eigen::Vector3d::UnitY(),
                            {.orthographic = ortho, .width = 320, .height = 200});
    for (double x : {0.5, 100.25, 319.5})
      for (double y : {0.5, 77.75, 199.5}) {
        Eigen::Vector3d o, d;
        c.pixel_ray(x, y, o, d);
        EXPECT_NEAR(d.norm(), 1.0, 1e-12);
        const Eigen::Vector3d p = c.project(o + 7.0 * d);
        EXPECT_NEAR(p.x(), x, 1e-9);
        EXPECT_NEAR(p.y(), y, 1e-9);
      }
    // The target is at the image centre; image-up is world-up.
    const Eigen::Vector3d t = c.project(c.target);
    EXPECT_NEAR(t.x(), 160, 1e-9);
    EXPECT_NEAR(t.y(), 100, 1e-9);
    EXPECT_LT(c.project(c.target + Eigen::Vector3d::UnitY()).y(), 100);
  }
}

}  // namespace
}  // namespace fx::render
