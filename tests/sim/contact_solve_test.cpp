// The contact solve (src/world/contact_stage.cpp) is the material's: an
// impact strains what it hits enough to break it, a soft material gives
// under its own weight on a floor as it does on a handle, friction holds
// a body squeezed between two colliders, and a body a collider turns
// aside (down a ramp) is not taken for a blow-up.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "csmfrac/world.hpp"
#include "io/run_health.hpp"
#include "test_meshes.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

ColliderSpec box(const char* name, const Vec3d& lo, const Vec3d& hi) {
  ColliderSpec c;
  c.name = name;
  c.shape = ColliderSpec::Shape::Box;
  c.boxMin = lo;
  c.boxMax = hi;
  return c;
}

ColliderSpec floorPlane() {
  ColliderSpec c;
  c.name = "floor";
  return c;
}

double highest(const World& w) {
  double y = -1e300;
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v)
    if (w.mesh().vertexValid[v]) y = std::max(y, double(w.positions()[v].y));
  return y;
}

TEST(ContactSolve, AnImpactBreaksWhatItHits) {
  // A bar held at both ends, hit in the middle by a ball moving at 3 m/s:
  // the stretch the contact makes is what fracture reads (before it was
  // analysed, no impact ever broke anything).
  WorldSettings s;
  s.material.iterations = 50;
  s.fracture.threshold = 1.3;
  s.fracture.cooldownSteps = 5;
  s.handles = {test::fixedHandle("left", test::boxSelection({-2, -1, -1}, {-0.85, 2, 1})),
               test::fixedHandle("right", test::boxSelection({0.85, -1, -1}, {2, 2, 1}))};
  ColliderSpec ball;
  ball.name = "ball";
  ball.shape = ColliderSpec::Shape::Sphere;
  ball.center = {0, 1.2, 0};
  ball.radius = 0.3;
  ball.keyframes = {{0.0, {0, 0, 0}, 0.0}, {0.5, {0, -1.5, 0}, 0.0}};
  s.colliders = {ball};
  World w(test::gridBox({-1, 0.5, -0.1}, {2, 0.2, 0.2}, 20, 2, 2), s);
  for (int i = 0; i < 40 && w.fractureEvents() == 0; ++i) w.step();
  EXPECT_GE(w.fractureEvents(), 1u);
}

TEST(ContactSolve, ASoftCubeGivesUnderItsWeightOnAFloor) {
  // 0.5 m of 2e4 Pa at 1000 kg/m^3: rho g h / E = 0.25 mean strain under
  // its own weight. On a floor it settles as on a held face (0.41 m).
  for (const double youngs : {2e4, 0.0}) {
    WorldSettings s;
    s.material.youngsModulus = youngs;
    s.colliders = {floorPlane()};
    World w(test::gridBox({-0.25, 0.0, -0.25}, {0.5, 0.5, 0.5}, 5, 5, 5), s);
    for (int i = 0; i < 180; ++i) w.step();
    if (youngs > 0.0) {
      EXPECT_LT(highest(w), 0.47) << "it did not give";
      EXPECT_GT(highest(w), 0.3);
    } else {
      EXPECT_NEAR(highest(w), 0.5, 0.002);  // the rigid limit: as it was
    }
  }
}

TEST(ContactSolve, FrictionHoldsACubeSqueezedBetweenTwoJaws) {
  // The jaws close 2 cm each on a 0.5 m cube in 0.5 s and hold; friction 1.
  WorldSettings s;
  ColliderSpec left = box("left", {-0.6, 0.0, -1.0}, {-0.25, 1.5, 1.0});
  ColliderSpec right = box("right", {0.25, 0.0, -1.0}, {0.6, 1.5, 1.0});
  left.friction = right.friction = 1.0;
  left.keyframes = {{0.0, {0, 0, 0}, 0.0}, {0.5, {0.02, 0, 0}, 0.0}};
  right.keyframes = {{0.0, {0, 0, 0}, 0.0}, {0.5, {-0.02, 0, 0}, 0.0}};
  s.colliders = {left, right};
  World w(test::gridBox({-0.25, 0.5, -0.25}, {0.5, 0.5, 0.5}, 5, 5, 5), s);
  for (int i = 0; i < 90; ++i) w.step();  // 1.5 s: free fall would take it 11 m down
  EXPECT_GT(highest(w), 0.9);             // it slipped by less than 10 cm (measured: see docs/contact.md)
}

TEST(ContactSolve, ACubeSlidingDownARampIsHealthy) {
  WorldSettings s;
  ColliderSpec ramp = box("ramp", {-3.0, -0.5, -1.0}, {3.0, 0.0, 1.0});
  ramp.rotate = {{0, 0, 1}, -30.0};
  ramp.friction = 0.1;
  s.colliders = {floorPlane(), ramp};
  s.colliders[0].point = {0, -2.0, 0};
  World w(test::gridBox({-0.6, 0.55, -0.2}, {0.4, 0.4, 0.4}, 4, 4, 4), s);
  HealthWatch watch(w);
  int unhealthy = 0;
  for (int frame = 1; frame <= 120; ++frame) {
    w.step();
    if (watch.check(w, frame)) unhealthy = frame;
  }
  EXPECT_EQ(unhealthy, 0) << watch.warning();
  double lowest = 1e300;
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v) lowest = std::min(lowest, double(w.positions()[v].y));
  EXPECT_LT(lowest, 0.0);  // it went down the ramp
}

}  // namespace
}  // namespace csmfrac
