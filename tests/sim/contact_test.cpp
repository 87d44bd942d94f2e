// Colliders (docs/contact.md): no vertex ends a step inside one (checked
// against the shapes written out here, not the solver's own test), a
// dropped cube bounces and comes to rest, a bouncing run without damping
// or friction gains no energy, friction stops a slide where Coulomb says,
// a moving collider carries what it pushes, and the initial motion is a
// rigid motion about the centre of mass.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "csmfrac/error.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"
#include "sim/contact_support.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

using test::depthInside;
using test::floorPlane;
using test::lowestY;
using test::offsetAt;

constexpr double kDensity = 1000.0;
constexpr double kSide = 0.5;

// A 0.5 m cube of 5 x 5 x 5 cells with its lowest face at height `y`.
TetMesh cubeAt(double y, double x = -0.25) {
  return test::gridBox({x, y, -0.25}, {kSide, kSide, kSide}, 5, 5, 5, kDensity);
}

WorldSettings withColliders(std::vector<ColliderSpec> colliders) {
  WorldSettings s;
  s.colliders = std::move(colliders);
  return s;
}

double topSpeed(const World& w) {
  double s = 0.0;
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v)
    if (w.mesh().vertexValid[v]) s = std::max(s, double(norm(w.velocities()[v])));
  return s;
}

double volumeNow(const World& w) {
  const TetMesh& m = w.mesh();
  double volume = 0.0;
  for (std::size_t t = 0; t < m.tetCount(); ++t)
    if (m.tetValid[t]) {
      const Tet& k = m.tets[t];
      volume += signedTetVolume(m.pos[k[0]], m.pos[k[1]], m.pos[k[2]], m.pos[k[3]]);
    }
  return volume;
}

double energy(const World& w, const Vec3d& gravity) {
  const TetMesh& m = w.mesh();
  double e = 0.0;
  for (std::size_t v = 0; v < m.vertexCount(); ++v) {
    if (!m.vertexValid[v]) continue;
    const Vec3d x = m.pos[v].cast<double>(), u = m.vel[v].cast<double>();
    e += double(m.mass[v]) * (0.5 * dot(u, u) - dot(gravity, x));
  }
  return e;
}

// The deepest any valid vertex is inside any collider after each of `steps` steps.
double deepestOver(World& w, int steps) {
  double deepest = 0.0;
  for (int i = 0; i < steps; ++i) {
    w.step();
    for (const ColliderSpec& c : w.settings().colliders) {
      const Vec3d offset = offsetAt(c, w.time());
      for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v)
        if (w.mesh().vertexValid[v])
          deepest = std::max(deepest, depthInside(c, offset, w.positions()[v].cast<double>()));
    }
  }
  return deepest;
}

TEST(Contact, ACubeDroppedOnTheFloorBouncesAndComesToRest) {
  World w(cubeAt(1.0), withColliders({floorPlane(0.5)}));
  const double restVolume = volumeNow(w);
  double landed = -1.0, bounce = 0.0, lowest = 1e300;
  for (int i = 0; i < 180; ++i) {  // 3 s
    w.step();
    const double y = lowestY(w);
    lowest = std::min(lowest, y);
    if (landed < 0.0 && y < 1e-3) landed = w.time();
    if (landed > 0.0) bounce = std::max(bounce, y);
  }
  ASSERT_GT(landed, 0.0);
  // Dropped 1 m with restitution 0.5: the ideal rebound is 0.25 m; it
  // bounced (measured 0.22) and no higher than that.
  EXPECT_GT(bounce, 0.1);
  EXPECT_LT(bounce, 0.26);
  EXPECT_GE(lowest, -1e-6);
  EXPECT_LT(topSpeed(w), 0.01);
  EXPECT_NEAR(volumeNow(w) / restVolume, 1.0, 0.05);
  // At rest: one more second moves nothing by a millimetre.
  const Vec3f before = w.positions()[0];
  for (int i = 0; i < 60; ++i) w.step();
  EXPECT_LT(norm(w.positions()[0] - before), 1e-3f);
  EXPECT_GE(lowestY(w), -1e-6);
}

// The contact solve settles: a cube resting on the floor needs few of its
// iterations (contact.settle), and with settle 0 it runs every one.
TEST(Contact, TheContactSolveOfARestingCubeSettlesInAFewIterations) {
  auto run = [](double settle) {
    WorldSettings s = withColliders({floorPlane(0.5)});
    s.contact.settle = settle;
    World w(cubeAt(0.0), s);
    for (int i = 0; i < 120; ++i) w.step();
    const uint64_t before = w.contactIterations();
    for (int i = 0; i < 60; ++i) w.step();  // resting on the floor
    return std::pair(w.contactIterations() - before, topSpeed(w));
  };
  const auto [settled, settledSpeed] = run(0.02);
  const auto [all, allSpeed] = run(0.0);
  test::measured("resting_cube_contact_iterations_settled", double(settled));
  EXPECT_EQ(all, 60u * uint64_t(MaterialSettings{}.iterations));
  EXPECT_LT(settled, all / 2);  // 1740 of 6000 (29 a step)
  EXPECT_LT(settledSpeed, 0.01);
  EXPECT_LT(allSpeed, 0.01);
}

TEST(Contact, NoVertexEndsAStepInsideAnyShape) {
  ColliderSpec wedge;
  wedge.name = "wedge";
  wedge.shape = ColliderSpec::Shape::Box;
  wedge.boxMin = {-0.2, -0.2, -1.0};
  wedge.boxMax = {0.2, 0.2, 1.0};
  wedge.rotate = {{0.0, 0.0, 1.0}, 45.0};
  ColliderSpec ball;
  ball.name = "ball";
  ball.shape = ColliderSpec::Shape::Sphere;
  ball.center = {0.9, 0.3, 0.0};
  ball.radius = 0.3;
  ColliderSpec press;  // comes down onto the bar's right end
  press.name = "press";
  press.shape = ColliderSpec::Shape::Box;
  press.boxMin = {-1.2, 1.2, -1.0};
  press.boxMax = {-0.6, 1.5, 1.0};
  press.keyframes = {{0.0, {0, 0, 0}, 0.0}, {1.5, {0, -1.0, 0}, 0.0}};
  const TetMesh bar = test::gridBox({-1.0, 0.7, -0.1}, {2.0, 0.2, 0.2}, 20, 2, 2, kDensity);
  World w(bar, withColliders({floorPlane(0.3), wedge, ball, press}));
  // A float rounding of the surface (the skin is 4 ulps).
  EXPECT_LT(deepestOver(w, 150), 2e-6);
}

TEST(Contact, EnergyNeverGrowsInAFrictionlessBouncingRun) {
  WorldSettings s = withColliders({floorPlane(1.0, 0.0)});
  s.material.damping = 0.0;
  s.fracture.enabled = false;
  World w(cubeAt(0.5), s);
  const double start = energy(w, s.solver.gravity);
  double most = start;
  int bounces = 0;
  bool up = false;
  for (int i = 0; i < 240; ++i) {
    w.step();
    most = std::max(most, energy(w, s.solver.gravity));
    double vy = 0.0;
    for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v) vy += w.velocities()[v].y;
    if (vy > 0.0 && !up) ++bounces;
    up = vy > 0.0;
  }
  EXPECT_GE(bounces, 2);
  EXPECT_LE(most, start + 0.01 * std::abs(start));
}

TEST(Contact, FrictionStopsASlideWhereCoulombSays) {
  // 2 m/s along x on a floor of friction 0.5: it stops after v^2 / (2 mu g) = 0.408 m.
  for (const double mu : {0.5, 0.0}) {
    WorldSettings s = withColliders({floorPlane(0.0, mu)});
    s.initial.velocity = {2.0, 0.0, 0.0};
    World w(cubeAt(0.0), s);
    for (int i = 0; i < 120; ++i) w.step();
    double x = 0.0, mass = 0.0;
    for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v) {
      x += double(w.mesh().mass[v]) * (w.positions()[v].x - w.restPositions()[v].x);
      mass += w.mesh().mass[v];
    }
    if (mu > 0.0) {
      EXPECT_NEAR(x / mass, 4.0 / (2.0 * mu * 9.81), 0.06) << "mu " << mu;
      EXPECT_LT(topSpeed(w), 0.01);
    } else {
      EXPECT_NEAR(x / mass, 4.0, 0.08);  // two seconds at 2 m/s
    }
  }
}

TEST(Contact, AMovingWallCarriesWhatItPushes) {
  ColliderSpec wall;
  wall.name = "wall";
  wall.shape = ColliderSpec::Shape::Box;
  wall.boxMin = {-0.6, 0.0, -1.0};
  wall.boxMax = {-0.3, 1.0, 1.0};
  wall.friction = 0.0;
  wall.keyframes = {{0.0, {0, 0, 0}, 0.0}, {2.0, {1.0, 0, 0}, 0.0}};
  World w(cubeAt(0.0), withColliders({floorPlane(0.0, 0.0), wall}));
  for (int i = 0; i < 90; ++i) w.step();  // 1.5 s: the wall has moved 0.75 m
  double lowestX = 1e300;
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v) lowestX = std::min(lowestX, double(w.positions()[v].x));
  EXPECT_NEAR(lowestX, -0.3 + 0.75, 0.02);
}

TEST(Contact, InitialMotionIsARigidMotionAboutTheCentreOfMass) {
  WorldSettings s;
  s.initial.velocity = {1.0, 2.0, -0.5};
  s.initial.angularVelocity = {0.0, 3.0, 1.0};
  World w(cubeAt(1.0, 2.0), s);
  Vec3d center{}, momentum{}, spin{};
  double mass = 0.0;
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v) {
    center += w.positions()[v].cast<double>() * double(w.mesh().mass[v]);
    mass += w.mesh().mass[v];
  }
  center = center / mass;
  double worst = 0.0;
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v) {
    const Vec3d r = w.positions()[v].cast<double>() - center;
    const Vec3d want = s.initial.velocity + cross(s.initial.angularVelocity, r);
    worst = std::max(worst, norm(w.velocities()[v].cast<double>() - want));
    momentum += w.velocities()[v].cast<double>() * double(w.mesh().mass[v]);
    spin += cross(r, w.velocities()[v].cast<double>()) * double(w.mesh().mass[v]);
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT(norm(momentum / mass - s.initial.velocity), 1e-5);
  // The angular momentum is the (lumped) inertia tensor times the spin.
  Vec3d expected{};
  const Vec3d& omega = s.initial.angularVelocity;
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v) {
    const Vec3d r = w.positions()[v].cast<double>() - center;
    expected += (omega * dot(r, r) - r * dot(r, omega)) * double(w.mesh().mass[v]);
  }
  EXPECT_LT(norm(spin - expected), 1e-4 * norm(expected));
}

TEST(Contact, TheWorldRefusesABadOrOverlappingCollider) {
  auto refusal = [](ColliderSpec c, double cubeY = 1.0) {
    try {
      World w(cubeAt(cubeY), withColliders({std::move(c)}));
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Usage) << e.what();
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ColliderSpec plane = floorPlane();
  plane.normal = {0, 0, 0};
  EXPECT_EQ(refusal(plane), "collider \"floor\": the plane's normal must not be zero");
  ColliderSpec sphere;
  sphere.name = "ball";
  sphere.shape = ColliderSpec::Shape::Sphere;
  sphere.radius = -1.0;
  EXPECT_EQ(refusal(sphere), "collider \"ball\": the radius -1 must be above 0");
  ColliderSpec box;
  box.name = "box";
  box.shape = ColliderSpec::Shape::Box;
  box.boxMin = {0, 0, 0};
  box.boxMax = {1, -1, 1};
  EXPECT_EQ(refusal(box), "collider \"box\": min (0, 0, 0) must be below max (1, -1, 1) in y");
  const std::string overlap = refusal(floorPlane(), -0.1);
  EXPECT_NE(overlap.find("collider \"floor\": overlaps the object at t = 0: vertex 0 at (-0.25, -0.1, -0.25) is 0.1"),
            std::string::npos)
      << overlap;
  EXPECT_EQ(refusal(floorPlane(), 0.0), "no error");  // resting on it is not overlapping
}

TEST(Contact, ABallAddedWhileItRunsKnocksTheCubeAway) {
  // World::addCollider, as the viewer's T throws: a ball from the side at
  // 3 m/s, added after a second on the floor.
  World w(cubeAt(0.0), withColliders({floorPlane()}));
  for (int i = 0; i < 60; ++i) w.step();
  ColliderSpec ball;
  ball.name = "thrown";
  ball.shape = ColliderSpec::Shape::Sphere;
  ball.center = {-1.0, 0.25, 0.0};
  ball.radius = 0.2;
  ball.keyframes = {{w.time(), {}, 0.0}, {w.time() + 2.0, {6.0, 0.0, 0.0}, 0.0}};
  w.addCollider(ball);
  for (int i = 0; i < 60; ++i) w.step();
  double lowestX = 1e300;
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v) lowestX = std::min(lowestX, double(w.positions()[v].x));
  EXPECT_GT(lowestX, 0.0);  // pushed from -0.25 past where it stood
  ColliderSpec flat = ball;
  flat.radius = 0.0;
  EXPECT_THROW(w.addCollider(flat), Error);
}

TEST(Contact, TheShippedDropSceneDoesWhatItsDescriptionSays) {
  // scenes/cube_drop.json: lands on an edge, bounces, at rest by 3 s, whole.
  const Scene scene = loadScene(std::string(CSMFRAC_SOURCE_DIR) + "/scenes/cube_drop.json");
  World w = makeSceneWorld(scene);
  double lowest = 1e300, landed = -1.0, bounce = 0.0;
  while (w.time() < 3.0) {
    w.stepFrame();
    const double y = lowestY(w);
    lowest = std::min(lowest, y);
    if (landed < 0.0 && y < 1e-3) landed = w.time();
    if (landed > 0.0) bounce = std::max(bounce, y);
  }
  EXPECT_GT(landed, 0.0);
  EXPECT_GT(bounce, 0.02);  // measured 0.04 (the edge takes most of it into spin)
  EXPECT_GE(lowest, -1e-6);
  EXPECT_LT(topSpeed(w), 0.01);
  EXPECT_EQ(w.pieceCount(), 1u);
}

}  // namespace
}  // namespace csmfrac
