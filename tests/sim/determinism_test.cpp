// The same scene gives the same bits for any thread count (DESIGN §5): the
// Jacobi sweep gathers each vertex's goals in a fixed slot order and uses
// no atomics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "csmfrac/world.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

// A beam held at one end, sagging under gravity and pulled at the other: a
// scene where every step changes every free vertex.
World makeScene(int threads, SweepType sweep) {
  WorldSettings settings;
  settings.material.iterations = 8;
  settings.solver.sweep = sweep;
  settings.solver.threads = threads;
  settings.fracture.enabled = false;
  HandleSpec wall;
  wall.name = "wall";
  wall.type = HandleSpec::Type::Fixed;
  wall.select.kind = Selection::Kind::Box;
  wall.select.boxMin = {-0.01, -1, -1};
  wall.select.boxMax = {0.01, 2, 2};
  HandleSpec pull = wall;
  pull.name = "pull";
  pull.type = HandleSpec::Type::Scripted;
  pull.select.boxMin = {1.99, -1, -1};
  pull.select.boxMax = {2.01, 2, 2};
  pull.keyframes = {{0.0, {0, 0, 0}}, {0.5, {0.3, 0.1, 0.0}}};
  settings.handles = {wall, pull};
  // 41 x 9 x 9 = 3321 vertices: enough clusters for the Jacobi sweep to
  // start its second thread (it takes one per 1024).
  return World(test::gridBox({0, 0, 0}, {2.0, 0.5, 0.5}, 40, 8, 8), settings);
}

std::vector<Vec3f> run(int threads, SweepType sweep, int steps) {
  World world = makeScene(threads, sweep);
  for (int i = 0; i < steps; ++i) world.step();
  return {world.positions().begin(), world.positions().end()};
}

TEST(WorldDeterminism, JacobiBitIdenticalForAnyThreadCount) {
  const int steps = 30;
  const std::vector<Vec3f> one = run(1, SweepType::Jacobi, steps);
  const std::vector<Vec3f> two = run(2, SweepType::Jacobi, steps);
  // (More threads than the 2 test cores would only measure OpenMP's
  // spin-waiting on an oversubscribed machine, so 2 it is.)
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(Vec3f)), 0);

  // Not a trivial comparison: the scene moved.
  const World rest = makeScene(1, SweepType::Jacobi);
  double moved = 0.0;
  for (std::size_t v = 0; v < one.size(); ++v)
    moved = std::max(moved, double(norm(one[v] - rest.restPositions()[v])));
  EXPECT_GT(moved, 0.05);
}

TEST(WorldDeterminism, RepeatedRunsBitIdentical) {
  for (SweepType sweep : {SweepType::GaussSeidel, SweepType::Jacobi}) {
    const std::vector<Vec3f> a = run(1, sweep, 20);
    const std::vector<Vec3f> b = run(1, sweep, 20);
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3f)), 0) << toString(sweep);
  }
}

}  // namespace
}  // namespace csmfrac
