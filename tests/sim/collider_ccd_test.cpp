// Continuous collision against colliders (docs/contact.md): a vertex whose
// path in a step crosses a box or a sphere thinner than the step stops at
// the face it came in by, instead of passing through. Checked on the paths
// themselves, sampled between where each vertex was before and after every
// step, against the shapes written out in tests/sim/contact_support.hpp
// (not the solver's own test).
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "csmfrac/world.hpp"
#include "sim/contact_support.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

using test::depthInside;
using test::offsetAt;

constexpr double kDensity = 1000.0;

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
TEST(ColliderPaths, ACubeFasterThanAThinWallIsThickStopsAtIt) {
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
// ball of radius 6 cm set in the path of one column of its vertices. The
// paths that meet the ball end on its near side; a path that only grazes
// it (under a quarter of its radius deep, as a vertex sliding over a ball
// does by a hair every step) is let be. Without the path test the
// column's vertex went straight through its centre (6 cm deep).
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
