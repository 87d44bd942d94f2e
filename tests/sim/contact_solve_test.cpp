// The contact solve (src/world/contact_stage.cpp) is the material's: an
// impact strains what it hits enough to break it, a soft material gives
// under its own weight on a floor as it does on a handle, friction holds
// a body squeezed between two colliders, and a body a collider turns
// aside (down a ramp) is not taken for a blow-up.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "csmfrac/generators.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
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

double lowestInWorld(const World& w) {
  double y = 1e300;
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v)
    if (w.mesh().vertexValid[v]) y = std::min(y, double(w.positions()[v].y));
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

TEST(ContactSolve, APieceRestsOnAnotherInsteadOfFallingThrough) {
  // A 0.4 m cube dropped 0.3 m onto a 0.5 m cube standing on the floor:
  // two pieces of one mesh. With contact it rests on top, about the
  // tolerance (a quarter of the thickness) deep; without, it falls through.
  RawTetMesh both = makeGridBox({-0.25, 0.0, -0.25}, {0.5, 0.5, 0.5}, 4, 4, 4);
  const RawTetMesh top = makeGridBox({-0.2, 0.8, -0.2}, {0.4, 0.4, 0.4}, 4, 4, 4);
  const uint32_t first = uint32_t(both.points.size());
  for (const Vec3d& p : top.points) both.points.push_back(p);
  for (Tet t : top.tets) {
    for (uint32_t& v : t) v += first;
    both.tets.push_back(t);
  }
  both.tetLine.assign(both.tets.size(), 0);
  for (const bool enabled : {true, false}) {
    WorldSettings s;
    s.colliders = {floorPlane()};
    s.contact.enabled = enabled;
    s.contact.thickness = 0.02;
    World w(buildTetMesh(both, 1000.0), s);
    for (int i = 0; i < 120; ++i) w.step();
    double lowestTop = 1e300, highestBottom = -1e300;
    for (uint32_t v = 0; v < w.mesh().vertexCount(); ++v) {
      const double y = w.positions()[v].y;
      if (v >= first)
        lowestTop = std::min(lowestTop, y);
      else
        highestBottom = std::max(highestBottom, y);
    }
    if (enabled) {
      // No deeper than half the thickness (the issue allows all of it;
      // measured 5.8 mm: the tolerance, 5 mm, and a step of sinking).
      EXPECT_GT(lowestTop, highestBottom - 0.01);
      EXPECT_LT(lowestTop, highestBottom + 0.01);          // resting on it, not floating
    } else {
      EXPECT_LT(lowestTop, 0.01);  // through it to the floor
    }
  }
}

// How deep p is inside the valid tets of pieces other than `own`, checked
// against every tet (no hash: independent of src/sim/piece_contact.cpp):
// the largest distance from p to the nearest face plane of a tet holding it.
double deepestInOthers(const World& w, const Vec3d& p, uint32_t own) {
  const TetMesh& m = w.mesh();
  double deepest = 0.0;
  for (std::size_t t = 0; t < m.tetCount(); ++t) {
    if (!m.tetValid[t] || w.vertexPieces()[m.tets[t][0]] == own) continue;
    Vec3d x[4];
    for (int i = 0; i < 4; ++i) x[i] = m.pos[m.tets[t][i]].cast<double>();
    double inside = 1e300;
    for (int f = 0; f < 4 && inside > 0.0; ++f) {  // face f: the three corners but f
      const Vec3d a = x[(f + 1) % 4], b = x[(f + 2) % 4], c = x[(f + 3) % 4];
      Vec3d n = cross(b - a, c - a);
      if (!(norm(n) > 0.0)) { inside = -1.0; break; }
      n = n / norm(n);
      if (dot(x[f] - a, n) < 0.0) n = n * -1.0;  // towards the fourth corner: inwards
      inside = std::min(inside, dot(p - a, n));
    }
    deepest = std::max(deepest, inside);
  }
  return deepest;
}

TEST(ContactSolve, TheWallSceneKnocksDownWithoutPiecesInsideEachOther) {
  const Scene scene = loadScene(std::string(CSMFRAC_SOURCE_DIR) + "/scenes/wall_knockdown.json");
  World w = makeSceneWorld(scene);
  ASSERT_EQ(w.pieceCount(), 10u);
  // contact.thickness 0: 1% of the scene's largest extent.
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const Vec3f& x : w.restPositions())
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], double(x[k])), hi[k] = std::max(hi[k], double(x[k]));
  const double thickness = 0.01 * std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  double deepest = 0.0;
  for (int frame = 1; frame <= scene.frames; ++frame) {
    w.stepFrame();
    if (frame % 20 != 0) continue;
    for (uint32_t v = 0; v < w.mesh().vertexCount(); ++v)
      deepest = std::max(deepest, deepestInOthers(w, w.positions()[v].cast<double>(), w.vertexPieces()[v]));
  }
  test::measured("wall_knockdown_deepest_inside_another_piece", deepest);
  EXPECT_LE(deepest, thickness);
  EXPECT_EQ(w.pieceCount(), 10u);
  EXPECT_EQ(w.fractureEvents(), 0u);
  // The top course came down: no brick is as high as it started.
  EXPECT_LT(highest(w), 0.5);
  EXPECT_LT(lowestInWorld(w), 1e-3);
}

}  // namespace
}  // namespace csmfrac
