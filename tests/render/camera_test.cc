#include "render/camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace armsim::render {
namespace {

constexpr double kPxTol = 1e-9;  // closed-form projections

// a camera at the origin looking along +x, up +z: the image's right is −y
mjvGLCamera LookAlongX() {
  mjvGLCamera c{};
  c.forward[0] = 1.0f;
  c.up[2] = 1.0f;
  c.frustum_near = 0.1f;
  c.frustum_far = 100.0f;
  c.frustum_top = 0.05f;
  c.frustum_bottom = -0.05f;
  c.frustum_center = 0.0f;
  return c;
}

TEST(CameraTest, PresetNamesRoundTrip) {
  for (const char* name : {"front", "side", "top", "follow"}) {
    const auto p = ParseCameraPreset(name);
    ASSERT_TRUE(p.has_value()) << name;
    EXPECT_STREQ(CameraPresetName(*p), name);
  }
  EXPECT_FALSE(ParseCameraPreset("back").has_value());
  EXPECT_FALSE(ParseCameraPreset("").has_value());
}

TEST(CameraTest, PresetsLookAtTheArmAndOrbitTurnsTheAzimuth) {
  const Eigen::Vector3d shoulder(0, 0, 1.0), wrist(0.3, -0.1, 0.8);
  const mjvCamera top = PresetCamera(CameraPreset::kTop, shoulder, wrist, 0.0);
  EXPECT_LT(top.elevation, -85.0);  // looking down
  const mjvCamera follow = PresetCamera(CameraPreset::kFollow, shoulder, wrist, 0.0);
  EXPECT_DOUBLE_EQ(follow.lookat[0], 0.3);
  EXPECT_DOUBLE_EQ(follow.lookat[2], 0.8);
  const mjvCamera front = PresetCamera(CameraPreset::kFront, shoulder, wrist, 0.0);
  const mjvCamera turned = PresetCamera(CameraPreset::kFront, shoulder, wrist, 90.0);
  EXPECT_DOUBLE_EQ(turned.azimuth - front.azimuth, 90.0);
  EXPECT_DOUBLE_EQ(turned.lookat[0], front.lookat[0]);
  // the front camera is in front of the person (+x) and looks back at them
  const double az = front.azimuth * 3.14159265358979 / 180.0;
  EXPECT_LT(std::cos(az), 0.0);
}

TEST(CameraTest, ProjectionClosedForm) {
  const mjvGLCamera c = LookAlongX();
  const int w = 400, h = 200;
  // on the axis: the frame's centre
  auto p = ProjectToPixel(c, w, h, {2.0, 0.0, 0.0});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 200.0, kPxTol);
  EXPECT_NEAR(p->y(), 100.0, kPxTol);
  // at the top edge of the frustum: row 0 (rows count down)
  p = ProjectToPixel(c, w, h, {1.0, 0.0, 0.5});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->y(), 0.0, kPxTol);
  // the right edge: half-width = aspect · half-height = 2 · 0.05 at the near plane, i.e. y = −1
  // at x = 1; the image's right is −y
  p = ProjectToPixel(c, w, h, {1.0, -1.0, 0.0});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 400.0, kPxTol);
  EXPECT_NEAR(p->y(), 100.0, kPxTol);
  // behind the camera: nothing
  EXPECT_FALSE(ProjectToPixel(c, w, h, {-1.0, 0.0, 0.0}));
}

}  // namespace
}  // namespace armsim::render
