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
