// Colliders as the renderer draws them (src/render/collider_mesh.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "render/collider_mesh.hpp"

namespace csmfrac::render {
namespace {

ColliderSpec shape(ColliderSpec::Shape s) {
  ColliderSpec c;
  c.shape = s;
  c.boxMin = {0, 0, 0};
  c.boxMax = {2, 1, 1};
  c.center = {0, 3, 0};
  c.radius = 0.5;
  return c;
}

TEST(ColliderMesh, BoxesAndSpheresAreSolidsAndTheFloorIsTheGrid) {
  std::vector<DrawVertex> out;
  appendColliderTriangles({shape(ColliderSpec::Shape::Plane)}, 0.0, {0, 0, 0}, 1.0f, out);
  EXPECT_TRUE(out.empty());  // the floor: the grid marks it
  float y = 1.0f;
  EXPECT_TRUE(floorHeight({shape(ColliderSpec::Shape::Plane)}, y));
  EXPECT_EQ(y, 0.0f);

  ColliderSpec box = shape(ColliderSpec::Shape::Box);
  box.keyframes = {{0.0, {0, 0, 0}, 0.0}, {1.0, {10, 0, 0}, 0.0}};
  appendColliderTriangles({box}, 0.5, {0, 0, 0}, 1.0f, out);
  ASSERT_EQ(out.size(), 36u);  // 6 faces, 2 triangles each
  float lo = 1e9f, hi = -1e9f;
  for (const DrawVertex& v : out) lo = std::min(lo, v.position[0]), hi = std::max(hi, v.position[0]);
  EXPECT_FLOAT_EQ(lo, 5.0f);  // where the keyframes have it at t = 0.5
  EXPECT_FLOAT_EQ(hi, 7.0f);
  for (const DrawVertex& v : out)  // unit normals pointing out of the box
    EXPECT_NEAR(std::hypot(v.normal[0], v.normal[1], v.normal[2]), 1.0, 1e-6);

  out.clear();
  appendColliderTriangles({shape(ColliderSpec::Shape::Sphere)}, 0.0, {0, 0, 0}, 1.0f, out);
  ASSERT_FALSE(out.empty());
  for (const DrawVertex& v : out) EXPECT_NEAR(std::hypot(v.position[0], v.position[1] - 3.0f, v.position[2]), 0.5, 1e-5);

  ColliderSpec wall = shape(ColliderSpec::Shape::Plane);
  wall.normal = {1, 0, 0};
  out.clear();
  appendColliderTriangles({wall}, 0.0, {3, 1, 0}, 2.0f, out);
  ASSERT_EQ(out.size(), 6u);  // a square on the wall, around the point nearest the target
  for (const DrawVertex& v : out) EXPECT_FLOAT_EQ(v.position[0], 0.0f);
  EXPECT_FALSE(floorHeight({wall}, y));
}

}  // namespace
}  // namespace csmfrac::render
