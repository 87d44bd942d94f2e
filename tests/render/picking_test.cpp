// Picking: the ray under a pixel, the triangle it hits, the drag plane.
#include <gtest/gtest.h>

#include "render/picking.hpp"

namespace csmfrac::render {
namespace {

OrbitCamera camera() {
  OrbitCamera c;
  c.target = {0, 0, 0};
  c.azimuth = 0.0f;  // the eye on +z, looking along -z
  c.elevation = 0.0f;
  c.distance = 5.0f;
  return c;
}

TEST(RenderPicking, CentrePixelLooksAtTheTargetAndPixelsRoundTrip) {
  const OrbitCamera c = camera();
  const Ray ray = pixelRay(c, 320, 240, 640, 480);
  EXPECT_NEAR(norm(ray.origin - Vec3f{0, 0, 5}), 0.0f, 1e-5f);
  EXPECT_NEAR(norm(ray.direction - Vec3f{0, 0, -1}), 0.0f, 1e-5f);
  // A point right of and above the target lands right of and above the centre.
  const auto px = projectToPixel(c, {0.5f, 0.5f, 0.0f}, 640, 480);
  ASSERT_TRUE(px.has_value());
  EXPECT_GT(px->first, 320.0);
  EXPECT_LT(px->second, 240.0);
  // And the ray through that pixel passes through the point.
  const Ray back = pixelRay(c, px->first, px->second, 640, 480);
  const auto hit = rayPlane(back, {0, 0, 0}, {0, 0, 1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(norm(*hit - Vec3f{0.5f, 0.5f, 0.0f}), 0.0f, 1e-4f);
  EXPECT_FALSE(projectToPixel(c, {0, 0, 10}, 640, 480).has_value());  // behind the eye
}

// The lens shift puts the target at centerX across the image (the viewer's
// room for its panel), without turning the view, and picking follows it.
TEST(RenderPicking, TheLensShiftMovesTheTargetAcrossTheImage) {
  OrbitCamera c = camera();
  c.centerX = -0.25f;
  const auto px = projectToPixel(c, c.target, 1280, 800);
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->first, (1.0 - 0.25) * 0.5 * 1280, 1e-3);
  EXPECT_NEAR(px->second, 400.0, 1e-3);
  const Ray ray = pixelRay(c, px->first, px->second, 1280, 800);
  EXPECT_NEAR(norm(ray.direction - Vec3f{0, 0, -1}), 0.0f, 1e-5f);  // still straight at the target
}

// Orbiting over the top does not roll the picture: the screen's right
// stays the orbit's right from the horizon to 89 degrees up or down.
TEST(RenderPicking, NoRollNearThePoles) {
  for (float azimuth : {0.0f, 90.0f, 180.0f}) {
    OrbitCamera c = camera();
    c.azimuth = azimuth;
    c.elevation = 0.0f;
    const Eigen::Matrix4f level = c.view();
    for (float elevation : {60.0f, 87.0f, 87.5f, 89.0f, -88.0f}) {
      c.elevation = elevation;
      const Eigen::Matrix4f v = c.view();
      const Eigen::Vector3f right = v.row(0).head<3>(), up = v.row(1).head<3>(), levelRight = level.row(0).head<3>();
      EXPECT_GT(right.dot(levelRight), 0.999f) << azimuth << " " << elevation;
      EXPECT_GT(v(1, 1), 0.0f) << azimuth << " " << elevation;  // world up still points up on screen
      EXPECT_NEAR(right.dot(up), 0.0f, 1e-6f);                    // orthonormal
      EXPECT_NEAR(up.norm(), 1.0f, 1e-5f);
    }
  }
}

TEST(RenderPicking, NearestTriangleWins) {
  const std::vector<Vec3f> pos = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}, {-1, -1, 1}, {1, -1, 1}, {0, 1, 1}};
  BoundarySurface s;
  s.triangles = {{0, 1, 2}, {3, 5, 4}};  // the far one, then the near one (wound the other way)
  s.tags = {FaceTag::Surface, FaceTag::Surface};
  const Ray ray{{0, 0, 5}, {0, 0, -1}};
  const auto hit = pickSurface(ray, pos, s);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->triangle, 1u);
  EXPECT_NEAR(hit->distance, 4.0f, 1e-5f);
  EXPECT_FALSE(pickSurface(Ray{{5, 5, 5}, {0, 0, -1}}, pos, s).has_value());  // misses both
  EXPECT_FALSE(rayPlane(ray, {0, 0, 0}, {1, 0, 0}).has_value());              // parallel
}

}  // namespace
}  // namespace csmfrac::render
