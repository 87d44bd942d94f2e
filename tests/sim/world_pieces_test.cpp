// Pieces as rigid bodies and writes to the motion (World::pieces,
// setVertexVelocity, addVertexImpulse, setPieceVelocity, addPieceImpulse).
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <span>
#include <string>

#include "csmfrac/error.hpp"
#include "csmfrac/generators.hpp"
#include "csmfrac/world.hpp"
#include "test_meshes.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

// A 1 x 0.5 x 0.5 box of 4 x 2 x 2 cells, weightless and unbreakable,
// optionally held at its x = 0 face.
World freeBox(bool held = false) {
  WorldSettings settings;
  settings.solver.gravity = {0, 0, 0};
  settings.fracture.enabled = false;
  if (held) settings.handles.push_back(test::fixedHandle("held", test::boxSelection({-1, -1, -1}, {0.01, 1, 1})));
  return World(test::gridBox({0, 0, 0}, {1.0, 0.5, 0.5}, 4, 2, 2), settings);
}

void expectNear(const Vec3d& a, const Vec3d& b, double tolerance, const std::string& what) {
  EXPECT_NEAR(a.x, b.x, tolerance) << what;
  EXPECT_NEAR(a.y, b.y, tolerance) << what;
  EXPECT_NEAR(a.z, b.z, tolerance) << what;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    return e.what();
  }
  return "";
}

TEST(WorldPieces, AResttingBoxIsOnePieceWithItsMassCentreAndBounds) {
  World world = freeBox();
  const std::vector<PieceInfo> pieces = world.pieces();
  ASSERT_EQ(pieces.size(), 1u);
  const PieceInfo& p = pieces[0];
  EXPECT_EQ(p.piece, 0u);
  EXPECT_EQ(p.vertices, 5u * 3u * 3u);
  EXPECT_NEAR(p.mass, 1000.0 * 0.25, 1e-3);
  EXPECT_NEAR(p.restVolume, 0.25, 1e-9);
  expectNear(p.centerOfMass, {0.5, 0.25, 0.25}, 1e-6, "centre");
  expectNear(p.linearVelocity, {}, 1e-12, "linear");
  expectNear(p.angularVelocity, {}, 1e-12, "angular");
  EXPECT_EQ(p.boundsMin.x, 0.0f);
  EXPECT_EQ(p.boundsMax.x, 1.0f);
  EXPECT_EQ(p.boundsMax.z, 0.5f);
  EXPECT_FALSE(p.held);
}

// Set to a rigid motion, the piece reads it back at once, and keeps it
// while it flies (no gravity, nothing touches it). The long axis is a
// principal axis of the box but only nearly one of its lumped vertex
// masses (the grid's tets are not symmetric), so the spin axis wobbles a
// little, as a free body's does.
TEST(WorldPieces, ASetRigidMotionReadsBackAndIsKeptInFlight) {
  World world = freeBox();
  world.setPieceVelocity(0, {1.0, 0.0, -0.5}, {2.0, 0.0, 0.0});
  PieceInfo p = world.pieces()[0];
  expectNear(p.linearVelocity, {1.0, 0.0, -0.5}, 1e-5, "linear");
  expectNear(p.angularVelocity, {2.0, 0.0, 0.0}, 1e-5, "angular");
  for (int i = 0; i < 30; ++i) world.step();
  p = world.pieces()[0];
  expectNear(p.linearVelocity, {1.0, 0.0, -0.5}, 1e-3, "linear after 0.5 s");
  EXPECT_NEAR(p.angularVelocity.x, 2.0, 0.04);
  EXPECT_NEAR(p.angularVelocity.y, 0.0, 0.15);
  EXPECT_NEAR(p.angularVelocity.z, 0.0, 0.15);
  expectNear(p.centerOfMass, {0.5 + 0.5, 0.25, 0.25 - 0.25}, 1e-3, "centre after 0.5 s");
}

// An impulse J at the centre gives J / M and no spin; off the centre, also
// the spin I^-1 (r x J). For the box, I_zz = M (a^2 + b^2) / 12 in the
// continuum; the vertex masses give a lumped value close to it.
TEST(WorldPieces, AnImpulseGivesMomentumAndOffCentreSpin) {
  World world = freeBox();
  const double mass = world.pieces()[0].mass;
  world.addPieceImpulse(0, {0.0, 25.0, 0.0}, {0.5, 0.25, 0.25});
  PieceInfo p = world.pieces()[0];
  expectNear(p.linearVelocity, {0.0, 25.0 / mass, 0.0}, 1e-6, "linear");
  expectNear(p.angularVelocity, {}, 1e-6, "no spin at the centre");
  world.addPieceImpulse(0, {0.0, 25.0, 0.0}, {1.0, 0.25, 0.25});  // at the +x end: spin about +z
  p = world.pieces()[0];
  expectNear(p.linearVelocity, {0.0, 50.0 / mass, 0.0}, 1e-6, "linear");
  EXPECT_GT(p.angularVelocity.z, 0.0);
  const double izz = mass * (1.0 + 0.25) / 12.0;
  EXPECT_NEAR(p.angularVelocity.z, 0.5 * 25.0 / izz, 0.5 * 0.5 * 25.0 / izz);  // lumped within 50%
  EXPECT_NEAR(p.angularVelocity.x, 0.0, 0.1 * p.angularVelocity.z);  // products of inertia of the lumped masses
}

TEST(WorldPieces, VertexWritesMoveOneVertex) {
  World world = freeBox();
  world.setVertexVelocity(7, {0.0, 3.0, 0.0});
  EXPECT_EQ(world.velocities()[7], (Vec3f{0.0f, 3.0f, 0.0f}));
  const float m = world.mesh().mass[8];
  world.addVertexImpulse(8, {m * 2.0f, 0.0f, 0.0f});
  EXPECT_NEAR(world.velocities()[8].x, 2.0f, 1e-6f);
  EXPECT_EQ(world.velocities()[9], (Vec3f{}));
}

// Held vertices move as their handle says: a piece write leaves them,
// a vertex write names them.
TEST(WorldPieces, HeldVerticesKeepTheirHandlesMotion) {
  World world = freeBox(true);
  EXPECT_TRUE(world.pieces()[0].held);
  world.setPieceVelocity(0, {0.0, 1.0, 0.0}, {});
  const uint32_t held = world.handleVertices()[0][0];
  EXPECT_EQ(world.velocities()[held], (Vec3f{}));
  EXPECT_EQ(errorOf([&] { world.setVertexVelocity(held, {1, 0, 0}); }),
            "setVertexVelocity: vertex " + std::to_string(held) +
                " is held by a handle or a grab, which sets its motion");
}

// Two boxes apart, one mesh: a write to one piece leaves the other alone.
TEST(WorldPieces, AWriteToOnePieceLeavesTheOtherAlone) {
  RawTetMesh raw = makeGridBox({0, 0, 0}, {1.0, 0.5, 0.5}, 2, 1, 1);
  const RawTetMesh second = makeGridBox({3, 0, 0}, {1.0, 0.5, 0.5}, 2, 1, 1);
  const uint32_t offset = uint32_t(raw.points.size());
  raw.points.insert(raw.points.end(), second.points.begin(), second.points.end());
  for (Tet t : second.tets) {
    for (uint32_t& v : t) v += offset;
    raw.tets.push_back(t);
  }
  WorldSettings settings;
  settings.solver.gravity = {0, 0, 0};
  World world(buildTetMesh(raw, 1000.0), settings);
  std::vector<PieceInfo> pieces = world.pieces();
  ASSERT_EQ(pieces.size(), 2u);
  const uint32_t far = world.vertexPieces()[offset];  // the box at x = 3
  world.addPieceImpulse(far, {10.0, 0.0, 0.0}, pieces[far].centerOfMass);
  world.setPieceVelocity(far, {0.0, 0.0, 2.0}, {0.0, 1.0, 0.0});
  pieces = world.pieces();
  expectNear(pieces[far].linearVelocity, {0.0, 0.0, 2.0}, 1e-5, "the written piece");
  expectNear(pieces[1 - far].linearVelocity, {}, 0.0, "the other piece");
  expectNear(pieces[1 - far].angularVelocity, {}, 0.0, "the other piece");
}

// A grab holds its vertices at once, not only from the next step.
TEST(WorldPieces, AGrabbedVertexIsHeldAtOnce) {
  World world = freeBox();
  const uint32_t v = 3;
  const Vec3f target = world.positions()[v];
  world.grab(std::span<const uint32_t>(&v, 1), std::span<const Vec3f>(&target, 1));
  EXPECT_TRUE(world.pieces()[0].held);
  EXPECT_NE(errorOf([&] { world.setVertexVelocity(v, {1, 0, 0}); }), "");
  world.releaseGrab();
  EXPECT_FALSE(world.pieces()[0].held);
}

TEST(WorldPieces, WritesToWhatDoesNotExistAreUsageErrors) {
  World world = freeBox();
  EXPECT_EQ(errorOf([&] { world.addVertexImpulse(45, {1, 0, 0}); }),
            "addVertexImpulse: vertex 45 does not exist (the mesh has 45 vertices, valid ones only)");
  EXPECT_EQ(errorOf([&] { world.setPieceVelocity(1, {1, 0, 0}, {}); }),
            "setPieceVelocity: piece 1 does not exist (1 pieces)");
  EXPECT_EQ(errorOf([&] { world.addPieceImpulse(0, {1e300 * 1e300, 0, 0}, {}); }),
            "addPieceImpulse: the impulse or its point is not finite");
  EXPECT_EQ(errorOf([&] { world.setVertexVelocity(0, {std::numeric_limits<float>::quiet_NaN(), 0, 0}); }),
            "setVertexVelocity: the velocity is not finite");
  EXPECT_EQ(errorOf([&] { world.setPieceVelocity(0, {1e39, 0, 0}, {}); }),
            "setPieceVelocity: the velocities it gives do not fit in single precision");
  EXPECT_EQ(world.velocities()[0], (Vec3f{}));  // nothing changed
  world.setVertexVelocity(0, {3e38f, 0, 0});
  EXPECT_EQ(errorOf([&] { world.addVertexImpulse(0, {3e38f, 0, 0}); }),
            "addVertexImpulse: the velocity it gives does not fit in single precision");
}

}  // namespace
}  // namespace csmfrac
