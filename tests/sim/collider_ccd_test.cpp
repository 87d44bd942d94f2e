// Continuous collision against colliders (docs/contact.md): a vertex whose
// path in a step crosses a box or a sphere thinner than the step stops at
// the face it came in by, instead of passing through. Checked on the paths
// themselves, sampled between where each vertex was before and after every
// step, against the shapes written out in tests/sim/contact_support.hpp
// (not the solver's own test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "csmfrac/world.hpp"
#include "sim/colliders.hpp"
#include "sim/contact_support.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

using test::depthInside;
using test::offsetAt;

constexpr double kDensity = 1000.0;

// Where pushOut leaves a vertex that went from `a` to `b` in a step past
// one collider at rest.
Vec3f pushed(const ColliderSpec& spec, const Vec3f& a, const Vec3f& b, bool paths = true) {
  const std::vector<ColliderShape> shapes{prepareCollider(spec)};
  const std::vector<Vec3d> still{Vec3d{}};
  const std::vector<Vec3f> start{a};
  const std::vector<uint32_t> vertex{0};
  std::vector<Vec3f> p{b};
  pushOut(shapes, still, still, vertex, start, p, paths);
  return p[0];
}

ColliderSpec box(const Vec3d& lo, const Vec3d& hi, double degreesAboutZ = 0.0) {
  ColliderSpec c;
  c.name = "box";
  c.shape = ColliderSpec::Shape::Box;
  c.boxMin = lo;
  c.boxMax = hi;
  c.rotate = {{0.0, 0.0, 1.0}, degreesAboutZ};
  return c;
}

ColliderSpec ballOf(double radius, double friction = 0.0) {
  ColliderSpec c;
  c.name = "ball";
  c.shape = ColliderSpec::Shape::Sphere;
  c.radius = radius;
  c.friction = friction;
  return c;
}

bool same(const Vec3f& a, const Vec3f& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

// What a sliding or skimming vertex does every step is left alone: it
// dips a hair into a ridge, a fence's top, a ball or a plate it rests on.
TEST(ColliderPaths, GrazingPathsAreLeftAlone) {
  // Over the ridge of a box turned 45 degrees (the knife of
  // scenes/knife_edge.json): in 1.3 mm of 0.25 m.
  const double ridge = 0.25 * std::sqrt(2.0);
  const Vec3f left{-0.002f, float(ridge - 0.0019), 0.0f}, right{0.002f, float(ridge - 0.0019), 0.0f};
  EXPECT_TRUE(same(pushed(box({-0.25, -0.25, -1}, {0.25, 0.25, 1}, 45.0), left, right), right));
  // Over the top of a fence 2 cm thick, 0.1 mm down (in by one face, out
  // by the opposite one, but by a hair).
  const ColliderSpec fence = box({-0.01, -1, -1}, {0.01, 0.5, 1});
  EXPECT_TRUE(same(pushed(fence, {-0.03f, 0.50001f, 0.0f}, {0.03f, 0.4999f, 0.0f}), {0.03f, 0.4999f, 0.0f}));
  // Off the edge of a thin plate it slides along, dipping 0.1 mm into its
  // top on the way (in by the top face, out by the side).
  const ColliderSpec plate = box({-1, -0.01, -1}, {1, 0.01, 1});
  EXPECT_TRUE(same(pushed(plate, {0.99f, 0.0101f, 0.0f}, {1.01f, 0.0099f, 0.0f}), {1.01f, 0.0099f, 0.0f}));
  // Past a ball of radius 0.1, 2 cm under its surface (a fifth of it).
  EXPECT_TRUE(same(pushed(ballOf(0.1), {-0.2f, 0.08f, 0.0f}, {0.2f, 0.08f, 0.0f}), {0.2f, 0.08f, 0.0f}));
}

// A path deeper than a quarter of the thinnest half size is caught, by
// opposite faces or not: through a post 2 cm square in by its -x face and
// out by its +z one, past a ball 3 cm under its surface, and through a
// wall from a start exactly on its face (an object set on a box at t = 0).
TEST(ColliderPaths, DeepPathsAreCaughtWhicheverFaceTheyLeaveBy) {
  const ColliderSpec post = box({-0.01, -1, -0.01}, {0.01, 1, 0.01});
  const Vec3f out = pushed(post, {-0.015f, 0.0f, -0.004f}, {0.004f, 0.0f, 0.015f});
  EXPECT_LE(out.x, -0.01f);  // back on the plane of the face it came in by
  // Frictionless, onto the tangent plane where the path met the ball.
  const Vec3d meet{-std::sqrt(0.01 - 0.07 * 0.07), 0.07, 0.0};
  const Vec3f back = pushed(ballOf(0.1), {-0.2f, 0.07f, 0.0f}, {0.2f, 0.07f, 0.0f});
  EXPECT_GE(dot(back.cast<double>(), meet / 0.1), 0.1 - 1e-6);
  const ColliderSpec wall = box({0.5, -1, -1}, {0.52, 1, 1});
  EXPECT_LE(pushed(wall, {0.5f, 0.0f, 0.0f}, {0.7f, 0.0f, 0.0f}).x, 0.5f);
}

// Without `paths` (after a cut, where the start is guessed from a velocity
// a bounce turned round) a start past a thin wall does not carry the
// vertex through it: with a real start it would be put on the far face,
// both when the vertex ends beside the wall and when it ends inside it.
TEST(ColliderPaths, AGuessedStartIsNotAPath) {
  const ColliderSpec wall = box({0.5, -1, -1}, {0.52, 1, 1});
  const Vec3f start{0.6f, 0.0f, 0.0f}, beside{0.45f, 0.0f, 0.0f}, inside{0.505f, 0.0f, 0.0f};
  EXPECT_TRUE(same(pushed(wall, start, beside, false), beside));
  EXPECT_GE(pushed(wall, start, beside, true).x, 0.52f);
  EXPECT_LE(pushed(wall, start, inside, false).x, 0.5f);  // out by the nearest face
  EXPECT_GE(pushed(wall, start, inside, true).x, 0.52f);
}

// A vertex that ends inside a box leaves by the face its start lay
// farthest outside of, not by the face its straight path crossed last.
// On slab_drop's post (0.2 m square, 0.8 m high) a vertex of the slab's
// underside falling past the top edge while the slab folds inward starts
// 5 cm above the top and 2 cm beside a side face, and its path goes in
// through that side face. Put back out through the side, it would leave
// its neighbours on the top and the post's corner would go through the
// slab: both other rules tried (the path's entry face, the nearest face
// of those its start was outside of) made slab_drop unstable from frame
// 47, with 7 pieces instead of 4 (docs/contact.md, "Still wrong").
TEST(ColliderPaths, AVertexEndingInsideLeavesByTheFaceItsStartWasFarthestOutside) {
  ColliderSpec post = box({-0.1, 0.0, -0.1}, {0.1, 0.8, 0.1});
  post.friction = 0.0;  // (with friction the slide along the top is partly undone)
  const Vec3f start{0.12f, 0.85f, 0.0f}, end{0.09f, 0.75f, 0.0f};
  // The straight path crosses the top plane at s = 0.5 (x = 0.105, beside
  // the post) and the side plane at s = 0.67: it came in by the side.
  const Vec3f out = pushed(post, start, end);
  EXPECT_GE(out.y, 0.8f);                   // on the top
  EXPECT_NEAR(out.x, 0.09f, 1e-6f);         // not moved sideways
  EXPECT_LT(out.y, 0.8f + 1e-5f);           // onto the top, not above it
}

// How deep any vertex's straight path of the last step went inside any
// collider (sampled at 64 points, the collider moving along with it), and
// the largest x any valid vertex reached.
struct PathCheck {
  double deepest = 0.0;
  double farthestX = -1e300;
};

void stepAndCheck(World& w, int steps, PathCheck& out) {
  for (int i = 0; i < steps; ++i) {
    const std::vector<Vec3f> before(w.positions().begin(), w.positions().end());
    const double t0 = w.time();
    w.step();
    const double t1 = w.time();
    for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v) {
      if (!w.mesh().vertexValid[v] || v >= before.size()) continue;
      const Vec3d a = before[v].cast<double>(), b = w.positions()[v].cast<double>();
      out.farthestX = std::max(out.farthestX, b.x);
      for (const ColliderSpec& c : w.settings().colliders)
        for (int k = 0; k <= 64; ++k) {
          const double s = k / 64.0;
          const Vec3d offset = offsetAt(c, t0 + (t1 - t0) * s);
          out.deepest = std::max(out.deepest, depthInside(c, offset, a + (b - a) * s));
        }
    }
  }
}

ColliderSpec thinWall(double x0, double thickness) {
  ColliderSpec wall;
  wall.name = "wall";
  wall.shape = ColliderSpec::Shape::Box;
  wall.boxMin = {x0, -1.0, -1.0};
  wall.boxMax = {x0 + thickness, 1.0, 1.0};
  return wall;
}

// A 0.5 m cube thrown at 30 m/s (0.5 m a step at 60 Hz) at a wall 2 cm
// thick, with no gravity: each step its front face would jump 25 wall
// thicknesses. Without the path test it flew through the wall in one step
// and on beyond it (every vertex past x = 0.52 within 4 steps).
TEST(ColliderPaths, ACubeThrownFasterThanAWallIsThickStopsAtIt) {
  WorldSettings s;
  s.solver.gravity = {0.0, 0.0, 0.0};
  s.fracture.enabled = false;
  s.initial.velocity = {30.0, 0.0, 0.0};
  s.colliders = {thinWall(0.5, 0.02)};
  World w(test::gridBox({-0.75, -0.25, -0.25}, {0.5, 0.5, 0.5}, 5, 5, 5, kDensity), s);
  PathCheck check;
  stepAndCheck(w, 30, check);
  test::measured("thin_wall_farthest_x", check.farthestX);
  test::measured("thin_wall_deepest_path", check.deepest);
  EXPECT_LT(check.farthestX, 0.5);     // nothing beyond the wall's near face
  EXPECT_LT(check.deepest, 1e-5);      // no path through the wall
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v) ASSERT_TRUE(isFinite(w.positions()[v]));
}

// The same for a sphere smaller than a step: a cube thrown at 30 m/s at a
// ball of radius 6 cm set in the path of one column of its vertices. No
// path goes deeper than a quarter of the radius (a graze that shallow is
// let be, above). Without the path test the column's vertex went straight
// through its centre (6 cm deep).
TEST(ColliderPaths, NoVertexPathPassesThroughASmallSphere) {
  WorldSettings s;
  s.solver.gravity = {0.0, 0.0, 0.0};
  s.fracture.enabled = false;
  s.initial.velocity = {30.0, 0.0, 0.0};
  ColliderSpec ball;
  ball.name = "ball";
  ball.shape = ColliderSpec::Shape::Sphere;
  ball.center = {0.5, -0.05, -0.05};
  ball.radius = 0.06;
  s.colliders = {ball};
  World w(test::gridBox({-0.75, -0.25, -0.25}, {0.5, 0.5, 0.5}, 5, 5, 5, kDensity), s);
  PathCheck check;
  stepAndCheck(w, 4, check);
  test::measured("small_ball_deepest_path", check.deepest);
  EXPECT_LT(check.deepest, 0.25 * ball.radius);
}

// A moving thin collider: a paddle 2 cm thick swept at 30 m/s through a
// resting cube's path catches it (the paths are relative to the paddle).
TEST(ColliderPaths, AFastPaddleDoesNotSweepThroughACube) {
  WorldSettings s;
  s.solver.gravity = {0.0, 0.0, 0.0};
  s.fracture.enabled = false;
  ColliderSpec paddle = thinWall(-1.0, 0.02);
  paddle.keyframes = {{0.0, {0, 0, 0}, 0.0}, {0.1, {3.0, 0, 0}, 0.0}};
  s.colliders = {paddle};
  World w(test::gridBox({-0.25, -0.25, -0.25}, {0.5, 0.5, 0.5}, 5, 5, 5, kDensity), s);
  PathCheck check;
  stepAndCheck(w, 6, check);
  EXPECT_LT(check.deepest, 1e-5);
  // The paddle ends at x = 2.0 to 2.02: the cube went ahead of it.
  double lowestX = 1e300;
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v)
    if (w.mesh().vertexValid[v]) lowestX = std::min(lowestX, double(w.positions()[v].x));
  test::measured("paddle_deepest_path", check.deepest);
  test::measured("paddle_cube_lowest_x", lowestX);
  EXPECT_GT(lowestX, 2.0);
}

}  // namespace
}  // namespace csmfrac
