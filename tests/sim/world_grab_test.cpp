// World::grab (the viewer's mouse pull) and the live settings.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "csmfrac/error.hpp"
#include "csmfrac/world.hpp"
#include "world/world_internal.hpp"
#include "test_meshes.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

World bar(SweepType sweep = SweepType::GaussSeidel) {
  return World(test::gridBox({0, 0, 0}, {2.0, 0.5, 0.5}, 8, 2, 2), test::freeSettings(sweep, 10, 0.9));
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(WorldGrab, HoldsTheVerticesAtTheirTargetsUntilReleased) {
  World world = bar();
  const std::vector<uint32_t> held = {0, 1};
  const std::vector<Vec3f> targets = {world.positions()[0] + Vec3f{0, 0.3f, 0}, world.positions()[1] + Vec3f{0, 0.3f, 0}};
  world.grab(held, targets);
  ASSERT_EQ(world.grabbedVertices().size(), 2u);
  for (int i = 0; i < 5; ++i) world.step();
  for (std::size_t i = 0; i < held.size(); ++i) EXPECT_EQ(world.positions()[held[i]], targets[i]);
  // The rest of the bar follows the pull.
  const uint32_t far = uint32_t(world.positions().size() - 1);
  EXPECT_GT(world.positions()[far].y, 0.0f);

  world.releaseGrab();
  EXPECT_TRUE(world.grabbedVertices().empty());
  world.step();
  EXPECT_NE(world.positions()[0], targets[0]);  // free again: the shape pulls it back
}

TEST(WorldGrab, RefusesVerticesThatDoNotExistAndNonFiniteTargets) {
  World world = bar();
  const std::vector<uint32_t> none = {99999};
  const std::vector<Vec3f> one = {{0, 0, 0}};
  EXPECT_EQ(messageOf([&] { world.grab(none, one); }), "World::grab: vertex 99999 does not exist");
  const std::vector<uint32_t> first = {0};
  const std::vector<Vec3f> bad = {{0, std::nanf(""), 0}};
  EXPECT_EQ(messageOf([&] { world.grab(first, bad); }), "World::grab: the target of vertex 0 is not finite");
  EXPECT_EQ(messageOf([&] { world.grab(first, {}); }), "World::grab: 1 vertices but 0 targets");
  EXPECT_TRUE(world.grabbedVertices().empty());
}

TEST(WorldLive, SettingsChangeWhileRunningAndAreChecked) {
  World world = bar();
  LiveSettings live = world.liveSettings();
  EXPECT_EQ(live.iterations, 10);
  EXPECT_EQ(live.sweep, SweepType::GaussSeidel);
  world.step();
  // To Jacobi: the clusters are reweighed (mass / clusters per vertex) and keep stepping.
  live.sweep = SweepType::Jacobi;
  live.alpha = 0.5;
  live.iterations = 4;
  world.setLiveSettings(live);
  EXPECT_EQ(world.settings().solver.sweep, SweepType::Jacobi);
  EXPECT_EQ(world.settings().material.alpha, 0.5);
  EXPECT_FALSE(clusterSetOf(world).vertexSlots.offsets.empty());
  for (int i = 0; i < 3; ++i) world.step();
  for (const Vec3f& p : world.positions()) ASSERT_TRUE(isFinite(p));
  live.sweep = SweepType::ColoredGaussSeidel;
  world.setLiveSettings(live);
  world.step();

  LiveSettings bad = live;
  bad.alpha = 1.5;
  EXPECT_EQ(messageOf([&] { world.setLiveSettings(bad); }), "World::setLiveSettings: alpha 1.500000 is not in (0, 1]");
  bad = live;
  bad.threshold = 1.0;
  EXPECT_EQ(messageOf([&] { world.setLiveSettings(bad); }), "World::setLiveSettings: threshold 1.000000 is not above 1");
  bad = live;
  bad.iterations = 0;
  EXPECT_EQ(messageOf([&] { world.setLiveSettings(bad); }), "World::setLiveSettings: iterations 0 is not in [1, 10000]");
  EXPECT_EQ(world.settings().material.alpha, 0.5);  // a refused change changes nothing
}

}  // namespace
}  // namespace csmfrac
