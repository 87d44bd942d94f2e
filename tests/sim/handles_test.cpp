// Handles: rest-frame selections (exact counts on a grid whose coordinates
// are exact in float), keyframe paths, kinematic vertices that sit exactly
// where the script puts them, force handles, and errors that name the handle.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <string>
#include <vector>

#include "csmfrac/error.hpp"
#include "csmfrac/world.hpp"
#include "sim/handles.hpp"
#include "sim/vertex_data.hpp"
#include "test_meshes.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

using test::boxSelection;
using test::idSelection;
using test::sphereSelection;
using test::toEigen;

// [0, 1]^3 in 4 x 4 x 4 cells: 125 vertices on multiples of 0.25.
TetMesh unitGrid() { return test::gridBox({0, 0, 0}, {1, 1, 1}, 4, 4, 4); }

TEST(SimHandles, SelectionCountsOnGrid) {
  TetMesh mesh = unitGrid();
  ASSERT_EQ(mesh.vertexCount(), 125u);
  // Inclusive bounds: the corner cell's 8 vertices.
  EXPECT_EQ(selectVertices(mesh, boxSelection({0, 0, 0}, {0.25, 0.25, 0.25}), "b").size(), 8u);
  EXPECT_EQ(selectVertices(mesh, boxSelection({-1, -1, -1}, {0.0, 2, 2}), "b").size(), 25u);         // x = 0 face
  EXPECT_EQ(selectVertices(mesh, boxSelection({-1, 0.4, -1}, {2, 0.6, 2}), "b").size(), 25u);        // y = 0.5 plane
  EXPECT_EQ(selectVertices(mesh, boxSelection({0.2, 0.2, 0.2}, {0.8, 0.8, 0.8}), "b").size(), 27u);  // inner 3^3
  EXPECT_EQ(selectVertices(mesh, boxSelection({-1, -1, -1}, {2, 2, 2}), "b").size(), 125u);
  // Sphere about the centre: itself, + 6 face neighbours at 0.25 (inclusive),
  // + 12 at 0.354, + 8 at 0.433.
  const Vec3d c{0.5, 0.5, 0.5};
  EXPECT_EQ(selectVertices(mesh, sphereSelection(c, 0.1), "s").size(), 1u);
  EXPECT_EQ(selectVertices(mesh, sphereSelection(c, 0.25), "s").size(), 7u);
  EXPECT_EQ(selectVertices(mesh, sphereSelection(c, 0.36), "s").size(), 19u);
  EXPECT_EQ(selectVertices(mesh, sphereSelection(c, 0.44), "s").size(), 27u);
  // Ids: sorted, duplicates removed.
  EXPECT_EQ(selectVertices(mesh, idSelection({7, 3, 1, 3}), "i"), (std::vector<uint32_t>{1, 3, 7}));

  // Selected vertices really are the ones inside.
  for (uint32_t v : selectVertices(mesh, sphereSelection(c, 0.36), "s"))
    EXPECT_LE((toEigen(mesh.restPos[v]) - Eigen::Vector3d(0.5, 0.5, 0.5)).norm(), 0.36);
}

// What a crack may not split: the vertices of one scripted handle, or of
// any fixed handles (none of them moves), move together; a force handle
// holds nothing. On the unit grid: two fixed faces, a scripted one, a
// force on the middle layer.
TEST(SimHandles, FixedHandlesAreOneMotionGroup) {
  TetMesh mesh = unitGrid();
  std::vector<HandleSpec> handles(4);
  handles[0].type = HandleSpec::Type::Fixed;
  handles[0].select = boxSelection({-1, -1, -1}, {0.0, 2, 2});  // x = 0
  handles[1].type = HandleSpec::Type::Fixed;
  handles[1].select = boxSelection({-1, -1, -1}, {2, 0.0, 2});  // y = 0
  handles[2].type = HandleSpec::Type::Scripted;
  handles[2].select = boxSelection({1.0, -1, -1}, {2, 2, 2});  // x = 1
  handles[3].type = HandleSpec::Type::Force;
  handles[3].select = boxSelection({-1, 0.5, -1}, {2, 0.5, 2});  // y = 0.5
  VertexData vd;
  vd.init(mesh, handles);
  auto at = [&](float x, float y, float z) {
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v)
      if (mesh.restPos[v] == Vec3f{x, y, z}) return v;
    return kInvalidIndex;
  };
  EXPECT_EQ(vd.motionGroup(at(0, 0.5f, 0.5f), handles), VertexData::kFixedGroup);
  EXPECT_EQ(vd.motionGroup(at(0.5f, 0, 0.5f), handles), VertexData::kFixedGroup);  // the other fixed handle
  EXPECT_EQ(vd.motionGroup(at(1, 0.5f, 0.5f), handles), 2);
  EXPECT_EQ(vd.motionGroup(at(0.5f, 0.5f, 0.5f), handles), -1);  // under the force only
  EXPECT_EQ(vd.motionGroup(at(0.5f, 0.25f, 0.5f), handles), -1);  // held by nothing
}

TEST(SimHandles, KeyframeOffsetInterpolates) {
  const std::vector<Keyframe> keys = {{0.0, {0, 0, 0}}, {1.0, {1, 2, 0}}, {3.0, {1, 2, 4}}};
  auto at = [&](double t) { return toEigen(keyframeOffset(keys, t)); };
  EXPECT_EQ(at(-1.0), Eigen::Vector3d(0, 0, 0));  // held before the first key
  EXPECT_EQ(at(0.0), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(at(0.5), Eigen::Vector3d(0.5, 1.0, 0));
  EXPECT_EQ(at(1.0), Eigen::Vector3d(1, 2, 0));
  EXPECT_EQ(at(2.0), Eigen::Vector3d(1, 2, 2));
  EXPECT_LT((at(2.5) - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
  EXPECT_EQ(at(3.0), Eigen::Vector3d(1, 2, 4));
  EXPECT_EQ(at(10.0), Eigen::Vector3d(1, 2, 4));  // held after the last
  EXPECT_EQ(toEigen(keyframeOffset({}, 0.3)), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(toEigen(keyframeOffset({{2.0, {3, 4, 5}}}, 0.0)), Eigen::Vector3d(3, 4, 5));
}

// The unit grid as a bar: x = 0 held, x = 1 pulled 0.2 along x in 1 s.
WorldSettings pullSettings() { return test::pulledBarSettings(1.0, {0.2, 0.0, 0.0}, 1.0, 10); }

TEST(WorldHandles, KinematicVerticesAreExactlyOnScript) {
  WorldSettings settings = pullSettings();
  World world(unitGrid(), settings);
  ASSERT_EQ(world.handleVertices().size(), 2u);
  ASSERT_EQ(world.handleVertices()[0].size(), 25u);
  ASSERT_EQ(world.handleVertices()[1].size(), 25u);
  const std::vector<Keyframe>& keys = settings.handles[1].keyframes;
  for (int i = 0; i < 30; ++i) {
    world.step();
    const Vec3f offset = keyframeOffset(keys, world.time()).cast<float>();
    for (uint32_t v : world.handleVertices()[0]) EXPECT_EQ(world.positions()[v], world.restPositions()[v]);
    for (uint32_t v : world.handleVertices()[1]) EXPECT_EQ(world.positions()[v], world.restPositions()[v] + offset);
    if (i > 0) {
      // Kinematic velocity: the scripted 0.2 m/s.
      for (uint32_t v : world.handleVertices()[1])
        EXPECT_NEAR(world.velocities()[v].x, 0.2, 1e-4) << "step " << i;
      for (uint32_t v : world.handleVertices()[0]) EXPECT_EQ(world.velocities()[v], Vec3f{});
    }
  }
  // The free vertices in between were pulled along (and sagged under gravity).
  const uint32_t middle = 2 + 5 * (2 + 5 * 2);
  EXPECT_GT(world.positions()[middle].x, world.restPositions()[middle].x + 0.01f);
  EXPECT_LT(world.positions()[middle].y, world.restPositions()[middle].y);
}

// A twist: the x = 1 end of the unit grid turned 90 degrees about the x
// axis through (1, 0.5, 0.5) over 1 s while the x = 0 end is held. Every
// held vertex is exactly where the rotation puts it, and a quarter of the
// way the angle is a quarter of the turn.
TEST(WorldHandles, ScriptedRotationTurnsTheEnd) {
  WorldSettings settings = pullSettings();
  HandleSpec& twist = settings.handles[1];
  twist.keyframes = {{0.0, {0, 0, 0}, 0.0}, {1.0, {0, 0, 0}, 90.0}};
  twist.axis = {1, 0, 0};
  twist.pivot = Vec3d{1.0, 0.5, 0.5};
  World world(unitGrid(), settings);
  for (int i = 0; i < 60; ++i) world.step();  // t = 1 s: the whole quarter turn
  for (uint32_t v : world.handleVertices()[1]) {
    const Vec3f r = world.restPositions()[v];
    // 90 degrees about +x: (y, z) - c -> (-(z - c), y - c).
    const Vec3f expected{r.x, 0.5f - (r.z - 0.5f), 0.5f + (r.y - 0.5f)};
    EXPECT_NEAR(world.positions()[v].x, expected.x, 1e-6) << v;
    EXPECT_NEAR(world.positions()[v].y, expected.y, 1e-6) << v;
    EXPECT_NEAR(world.positions()[v].z, expected.z, 1e-6) << v;
  }
  const HandlePose quarter = keyframePose(twist.keyframes, 0.25);
  EXPECT_NEAR(quarter.angleRadians, 0.25 * 0.5 * 3.14159265358979323846, 1e-12);
  // With no angle the target is rest + offset in float, as before rotations.
  const Vec3f rest{0.1f, 0.2f, 0.3f};
  const HandlePose moved{{0.5, 0, 0}, 0.0};
  EXPECT_EQ(handleTarget(rest, moved, Vec3d{1, 0, 0}, Vec3d{0, 0, 0}), (rest + Vec3f{0.5f, 0, 0}));
  // The default pivot is the selection's rest centroid: the x = 1 face's (1, 0.5, 0.5).
  HandleSpec centred = twist;
  centred.pivot.reset();
  settings.handles[1] = centred;
  World byCentroid(unitGrid(), settings);
  for (int i = 0; i < 60; ++i) byCentroid.step();
  for (uint32_t v : byCentroid.handleVertices()[1])
    EXPECT_NEAR(norm(byCentroid.positions()[v] - world.positions()[v]), 0.0, 1e-6) << v;
}

TEST(WorldHandles, ForceHandleAddsImpulse) {
  // 1000 kg object: 2000 N gives 2 m/s^2, far above the float noise of the
  // sweeps (~1e-6 m/s per sweep, i.e. ~0.01 kg m/s here each step).
  const Eigen::Vector3d force(2000.0, 0.0, -1000.0);
  WorldSettings settings = test::freeSettings(SweepType::GaussSeidel, 10, 0.9);
  // Active for the steps starting at t = 0, 1/60, 2/60 (until 0.04 s).
  settings.handles = {test::forceBox("push", {0.7, -1, -1}, {2, 2, 2}, {force.x(), force.y(), force.z()}, 0.04)};
  World world(unitGrid(), settings);
  ASSERT_EQ(world.handleVertices()[0].size(), 50u);
  const double dt = settings.solver.dtSeconds;
  double worst = 0.0;
  for (int i = 0; i < 10; ++i) {
    world.step();
    test::Momentum m = test::momentum(world.mesh(), world.positions(), world.velocities());
    const double expectedSteps = std::min(i + 1, 3);
    const double error = (m.linear - force * dt * expectedSteps).norm() / (force.norm() * dt * expectedSteps);
    worst = std::max(worst, error);
    EXPECT_LT(error, 2e-3) << "step " << i;  // measured worst 7.3e-4
  }
  test::measured("worst relative impulse error", worst);
}

TEST(WorldHandles, EmptySelectionThrowsNamingHandle) {
  WorldSettings settings = pullSettings();
  settings.handles.push_back(test::fixedBox("grip-between-vertices", {0.3, 0.3, 0.3}, {0.45, 0.45, 0.45}));
  try {
    World world(unitGrid(), settings);
    FAIL() << "a handle that selects nothing must throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Scene);
    EXPECT_NE(std::string(e.what()).find("grip-between-vertices"), std::string::npos) << e.what();
  }

  // An unnamed handle is named by its index; a sphere that misses, too.
  settings = pullSettings();
  settings.handles.push_back(test::fixedHandle("", sphereSelection({5, 5, 5}, 0.5)));
  try {
    World world(unitGrid(), settings);
    FAIL() << "a handle that selects nothing must throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("handle2"), std::string::npos) << e.what();
  }
}

TEST(WorldHandles, UnknownVertexIdThrowsNamingHandleAndId) {
  WorldSettings settings = pullSettings();
  settings.handles.push_back(test::fixedHandle("pin", idSelection({3, 125})));
  try {
    World world(unitGrid(), settings);
    FAIL() << "vertex id 125 of a 125-vertex mesh must throw";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("pin"), std::string::npos) << message;
    EXPECT_NE(message.find("125"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace csmfrac
