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
#include "sim/contact_support.hpp"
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
  // its own weight. Held by its bottom face it settles at 0.398 m; on a
  // floor (the contact solve going on from the sweeps' corrections) 0.44.
  for (const double youngs : {2e4, 0.0}) {
    WorldSettings s;
    s.material.youngsModulus = youngs;
    s.colliders = {test::floorPlane()};
    World w(test::gridBox({-0.25, 0.0, -0.25}, {0.5, 0.5, 0.5}, 5, 5, 5), s);
    for (int i = 0; i < 180; ++i) w.step();
    test::measured(youngs > 0.0 ? "soft_cube_top" : "rigid_cube_top", test::highestY(w));
    if (youngs > 0.0) {
      EXPECT_LT(test::highestY(w), 0.45) << "it did not give";
      EXPECT_GT(test::highestY(w), 0.38);
    } else {
      EXPECT_NEAR(test::highestY(w), 0.5, 0.002);  // the rigid limit: as it was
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
  EXPECT_GT(test::highestY(w), 0.9);             // it slipped by less than 10 cm (measured: see docs/contact.md)
}

TEST(ContactSolve, ACubeSlidingDownARampIsHealthy) {
  WorldSettings s;
  ColliderSpec ramp = box("ramp", {-3.0, -0.5, -1.0}, {3.0, 0.0, 1.0});
  ramp.rotate = {{0, 0, 1}, -30.0};
  ramp.friction = 0.1;
  s.colliders = {test::floorPlane(), ramp};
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

// Two meshes as two pieces of one: `top`'s vertices from the returned index on.
uint32_t append(RawTetMesh& both, const RawTetMesh& top) {
  const uint32_t first = uint32_t(both.points.size());
  for (const Vec3d& p : top.points) both.points.push_back(p);
  for (Tet t : top.tets) {
    for (uint32_t& v : t) v += first;
    both.tets.push_back(t);
  }
  both.tetLine.assign(both.tets.size(), 0);
  return first;
}

double lowestFrom(const World& w, uint32_t first) {
  double y = 1e300;
  for (uint32_t v = first; v < w.mesh().vertexCount(); ++v) y = std::min(y, double(w.positions()[v].y));
  return y;
}

TEST(ContactSolve, AFineCubeRestsOnACoarseSlab) {
  // One cell of 2 x 0.5 x 2 m under a 0.3 m cube of 6^3 cells: the slab's
  // tets are forty of the cube's edges long, too big for the hash's cells
  // (they are kept apart and looked at by every query). The cube rests on
  // the slab, wherever it lands on it.
  for (const double x : {0.0, -0.8}) {
    RawTetMesh both = makeGridBox({-1.0, 0.0, -1.0}, {2.0, 0.5, 2.0}, 1, 1, 1);
    const uint32_t first = append(both, makeGridBox({x - 0.15, 0.7, -0.15}, {0.3, 0.3, 0.3}, 6, 6, 6));
    WorldSettings s;
    s.colliders = {test::floorPlane()};
    s.contact.thickness = 0.02;
    World w(buildTetMesh(both, 1000.0), s);
    for (int i = 0; i < 90; ++i) w.step();
    EXPECT_GT(lowestFrom(w, first), 0.49) << "at x = " << x;
  }
}

TEST(ContactSolve, AHeldPiecePushesWhatItEnters) {
  // A held 0.2 m post (a handle holds all of it) and a free 1 m block of
  // one cell dropped onto it: no vertex of the block is over the post, so
  // only the post's vertices, which are pinned, can find the block. The
  // block must stop on the post, not swallow it.
  RawTetMesh both = makeGridBox({-0.1, 0.0, -0.1}, {0.2, 0.2, 0.2}, 2, 2, 2);
  const uint32_t first = append(both, makeGridBox({-0.5, 0.5, -0.5}, {1.0, 0.3, 1.0}, 1, 1, 1));
  WorldSettings s;
  s.contact.thickness = 0.02;
  s.handles = {test::fixedHandle("post", test::boxSelection({-1, -1, -1}, {1, 0.25, 1}))};
  World w(buildTetMesh(both, 1000.0), s);
  for (int i = 0; i < 45; ++i) w.step();
  double mean = 0.0;
  for (uint32_t v = first; v < w.mesh().vertexCount(); ++v) mean += w.positions()[v].y;
  mean /= double(w.mesh().vertexCount() - first);
  EXPECT_GT(mean, 0.25);  // resting on the post's top (0.2): its middle at 0.35, not through it
}

TEST(ContactSolve, AFastBlockDoesNotGoThroughAThinPlate) {
  // A 0.1 m block thrown down at 15 m/s (25 cm a step) at a 4 cm plate held
  // at two edges: its path enters the plate through the top face, so it is
  // put back there, not past the bottom face it ends nearer to, or below
  // the plate where no tet holds it (before: it went through).
  RawTetMesh both = makeGridBox({-0.5, 0.5, -0.5}, {1.0, 0.04, 1.0}, 10, 1, 10);
  const uint32_t first = append(both, makeGridBox({-0.05, 0.6, -0.05}, {0.1, 0.1, 0.1}, 2, 2, 2));
  WorldSettings s;
  s.contact.thickness = 0.01;
  s.handles = {test::fixedHandle("left", test::boxSelection({-1, 0, -1}, {-0.45, 1, 1})),
               test::fixedHandle("right", test::boxSelection({0.45, 0, -1}, {1, 1, 1}))};
  s.objectMotions = {{0, first, {}}, {first, uint32_t(both.points.size()), {{0.0, -15.0, 0.0}, {}}}};
  World w(buildTetMesh(both, 1000.0), s);
  // How far the block's lowest vertex is above the plate's top under it
  // (the plate gives under the hit), at its worst over the run.
  double worst = 1e300;
  for (int i = 0; i < 30; ++i) {
    w.step();
    double block = 1e300, plate = -1e300;
    for (uint32_t v = 0; v < w.mesh().vertexCount(); ++v) {
      const Vec3f& x = w.positions()[v];
      if (v >= first)
        block = std::min(block, double(x.y));
      else if (std::abs(w.restPositions()[v].x) < 0.1f && std::abs(w.restPositions()[v].z) < 0.1f)
        plate = std::max(plate, double(x.y));
    }
    worst = std::min(worst, block - plate);
  }
  test::measured("fast_block_above_plate", worst);
  EXPECT_GT(worst, -0.01);  // never more than the thickness into it
}

TEST(ContactSolve, TwoFastBlocksMeetingHeadOnDoNotPassThrough) {
  // A 0.1 m cube and a 0.1 x 0.3 x 0.3 m block 0.1 m apart, flying at each
  // other at 15 m/s each (25 cm a step each): each vertex is followed along
  // its path relative to the other piece, which came to meet it (the
  // review found them passing through, each path alone being short of the
  // other's face). Without gravity, after 20 steps the cube is still on
  // its side of the block.
  RawTetMesh both = makeGridBox({-0.15, -0.05, -0.05}, {0.1, 0.1, 0.1}, 2, 2, 2);
  const uint32_t first = append(both, makeGridBox({0.05, -0.15, -0.15}, {0.1, 0.3, 0.3}, 2, 3, 3));
  WorldSettings s;
  s.solver.gravity = {0, 0, 0};
  s.contact.thickness = 0.01;
  s.fracture.enabled = false;
  s.objectMotions = {{0, first, {{15.0, 0.0, 0.0}, {}}}, {first, uint32_t(both.points.size()), {{-15.0, 0.0, 0.0}, {}}}};
  World w(buildTetMesh(both, 1000.0), s);
  for (int i = 0; i < 20; ++i) w.step();
  double cubeFront = -1e300, blockBack = 1e300, cube = 0.0, block = 0.0;
  for (uint32_t v = 0; v < w.mesh().vertexCount(); ++v) {
    const double x = w.positions()[v].x;
    if (v < first) {
      cubeFront = std::max(cubeFront, x);
      cube += x / double(first);
    } else {
      blockBack = std::min(blockBack, x);
      block += x / double(w.mesh().vertexCount() - first);
    }
  }
  test::measured("head_on_overlap", cubeFront - blockBack);
  // (1.8 cm: a 30 m/s closing speed crushes coarse blocks a little; before
  // the fix they were 9.9 m apart on the wrong sides.)
  EXPECT_LT(cube, block - 0.05);
  EXPECT_LT(cubeFront - blockBack, 0.03);
}

TEST(ContactSolve, APieceRestsOnAnotherInsteadOfFallingThrough) {
  // A 0.4 m cube dropped 0.3 m onto a 0.5 m cube standing on the floor:
  // two pieces of one mesh. With contact it rests on top, about the
  // tolerance (a quarter of the thickness) deep; without, it falls through.
  RawTetMesh both = makeGridBox({-0.25, 0.0, -0.25}, {0.5, 0.5, 0.5}, 4, 4, 4);
  const uint32_t first = append(both, makeGridBox({-0.2, 0.8, -0.2}, {0.4, 0.4, 0.4}, 4, 4, 4));
  for (const bool enabled : {true, false}) {
    WorldSettings s;
    s.colliders = {test::floorPlane()};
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

TEST(ContactSolve, ASlabStackedOnAnotherComesToRest) {
  // Two soft TetGen slabs on the floor, the top one 0.8 x 0.12 x 0.5 m,
  // turned 10 degrees and 0.15 m off the bottom one's middle, dropped 5 mm
  // onto it. Before resting pairs lasted (docs/contact.md, "Pairs between
  // pieces"), the set of pairs flickered at the tolerance and the top slab
  // rocked at up to 3.9 cm/s from 2 s to 4 s; now at under 4 mm/s.
  const char* kStack = R"({
    "frames": 240,
    "objects": [
      {"name": "bottom", "material": {"youngs_modulus": 200000},
       "mesh": {"generator": "tetgen_box", "origin": [-0.5, 0, -0.3], "size": [1.0, 0.12, 0.6],
                "switches": "pq1.414a0.0005"}},
      {"name": "top", "material": {"youngs_modulus": 200000},
       "mesh": {"generator": "tetgen_box", "origin": [-0.25, 0.125, -0.25], "size": [0.8, 0.12, 0.5],
                "switches": "pq1.414a0.0005"},
       "transform": {"rotate": {"axis": [0, 1, 0], "degrees": 10}}}],
    "colliders": [{"name": "floor", "type": "plane"}],
    "fracture": {"enabled": false}})";
  const Scene scene = parseScene(kStack, "stack.json", "");
  World w = makeSceneWorld(scene);
  ASSERT_EQ(w.pieceCount(), 2u);
  double fastest = 0.0;  // the fastest vertex of either slab over the last two seconds
  for (int frame = 1; frame <= scene.frames; ++frame) {
    w.stepFrame();
    if (frame <= 120) continue;
    for (uint32_t v = 0; v < w.mesh().vertexCount(); ++v)
      fastest = std::max(fastest, double(norm(w.velocities()[v])));
  }
  test::measured("slab_stack_top_speed_after_2s", fastest);
  EXPECT_LT(fastest, 0.01);  // (3.9e-2 before, 3.6e-3 now)
  EXPECT_GT(test::lowestY(w), -1e-3);  // on the floor, not in it
}

TEST(ContactSolve, TheWallSceneKnocksDownWithoutPiecesInsideEachOther) {
  const Scene scene = loadScene(std::string(CSMFRAC_SOURCE_DIR) + "/scenes/wall_knockdown.json");
  World w = makeSceneWorld(scene);
  ASSERT_EQ(w.pieceCount(), 10u);
  const double thickness = scene.world.contact.thickness;
  ASSERT_GT(thickness, 0.0);
  double deepest = 0.0;
  for (int frame = 1; frame <= scene.frames; ++frame) {
    w.stepFrame();
    if (frame % 10 != 0) continue;
    for (uint32_t v = 0; v < w.mesh().vertexCount(); ++v)
      deepest = std::max(deepest, test::deepestInOthers(w, w.positions()[v].cast<double>(), w.vertexPieces()[v]));
  }
  test::measured("wall_knockdown_deepest_inside_another_piece", deepest);
  EXPECT_LE(deepest, thickness);
  EXPECT_EQ(w.pieceCount(), 10u);
  EXPECT_EQ(w.fractureEvents(), 0u);
  // The top course came down: no brick is as high as it started.
  EXPECT_LT(test::highestY(w), 0.5);
  EXPECT_LT(test::lowestY(w), 1e-3);
}

TEST(ContactSolve, ContactRunsAreBitIdenticalForAnyThreadCount) {
  // wall_knockdown with its fracture on, 90 frames, with each sweep: the
  // same state on one thread and on three, and again on one.
  for (const char* sweep : {"gauss_seidel", "jacobi", "gauss_seidel_colored"}) {
    std::vector<uint64_t> hashes;
    for (const int threads : {1, 3, 1}) {
      const Scene scene =
          loadScene(std::string(CSMFRAC_SOURCE_DIR) + "/scenes/wall_knockdown.json",
                    {"fracture.enabled=true", std::string("solver.sweep=") + sweep, "solver.threads=" + std::to_string(threads)});
      World w = makeSceneWorld(scene);
      for (int frame = 0; frame < 90; ++frame) w.stepFrame();
      hashes.push_back(w.stateHash());
    }
    EXPECT_EQ(hashes[0], hashes[1]) << sweep << ": threads change the result";
    EXPECT_EQ(hashes[0], hashes[2]) << sweep << ": a rerun changes the result";
  }
}

}  // namespace
}  // namespace csmfrac
