// The same scene gives the same bits for any thread count (DESIGN §5): the
// Jacobi sweep gathers each vertex's goals in a fixed slot order and uses
// no atomics; the coloured sweep's clusters of one colour share no vertex.
// As in Jolt's determinism test, a fracturing scene runs on 1 and on 2
// threads side by side and is compared after every step; and the final
// state hash of a shipped scene is pinned, so that any change of results
// shows at once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"
#include "sim/sweeps.hpp"
#include "test_meshes.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

// A beam held at one end, sagging under gravity and pulled at the other: a
// scene where every step changes every free vertex. 41 x 9 x 9 = 3321
// vertices: enough clusters for the Jacobi sweep to start its second
// thread (it takes one per 1024). 8 sweeps per step, or 14 so that the
// Jacobi sweep's Chebyshev acceleration (from the 11th) runs too.
World makeScene(int threads, SweepType sweep, int iterations = 8) {
  return World(test::gridBox({0, 0, 0}, {2.0, 0.5, 0.5}, 40, 8, 8),
               test::pulledBarSettings(2.0, {0.3, 0.1, 0.0}, 0.5, iterations, sweep, threads));
}

std::vector<Vec3f> run(int threads, SweepType sweep, int steps, int iterations = 8) {
  World world = makeScene(threads, sweep, iterations);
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
  const std::vector<Vec3f> accelerated1 = run(1, SweepType::Jacobi, steps, 14);
  const std::vector<Vec3f> accelerated2 = run(2, SweepType::Jacobi, steps, 14);
  EXPECT_EQ(std::memcmp(accelerated1.data(), accelerated2.data(), accelerated1.size() * sizeof(Vec3f)), 0)
      << "Chebyshev-accelerated";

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

// A parallel sweep starts another thread only per kJacobiClustersPerThread
// stored (kColoredClustersPerThread coloured) clusters (src/sim/sweeps.hpp).
// The torn bar has more than twice the larger, so the 2-thread runs of both
// parallel sweeps really split the work.

// The torn bar: 2 x 0.5 x 0.5 m in 44 x 13 x 13 cells (45 x 14 x 14 = 8820
// vertices, a cluster each), held at x = 0 and pulled 0.5 m along x in
// 0.5 s with 2 sweeps per step, so the stretch stays near the pulled face
// and cracks it there. Measured over 20 steps on one thread: 4 / 5 / 5
// cuts, 1 / 2 / 1 pieces (Gauss-Seidel / Jacobi / coloured Gauss-Seidel;
// 10 / 8 / 8 cuts and 4 / 4 / 2 pieces before cracks were kept out of the
// grip).
World tornBar(SweepType sweep, int threads) {
  return World(test::gridBox({0, 0, 0}, {2.0, 0.5, 0.5}, 44, 13, 13),
               test::tornBarSettings(2.0, {0.5, 0.0, 0.0}, 0.5, 2, sweep, threads));
}

bool sameBits(std::span<const Vec3f> a, std::span<const Vec3f> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

// Jolt's check: one scene on 1 and on 2 threads, stepped side by side and
// compared bit for bit after every step, through cuts (which add vertices
// and clusters, and recolour the rebuilt ones). The Gauss-Seidel sweep
// itself runs on one thread whatever `threads` says; its stretch analysis
// on the result (analyzeClusters) and internal damping use both.
TEST(WorldDeterminism, FracturingSceneSameBitsOnOneAndTwoThreadsEveryStep) {
  const int steps = 20;
  for (SweepType sweep : {SweepType::GaussSeidel, SweepType::Jacobi, SweepType::ColoredGaussSeidel}) {
    SCOPED_TRACE(toString(sweep));
    World one = tornBar(sweep, 1);
    World two = tornBar(sweep, 2);
    ASSERT_EQ(two.settings().solver.threads, 2);
    ASSERT_GE(one.clusters().size(), 2 * std::size_t(kJacobiClustersPerThread));
    ASSERT_GE(one.clusters().validCount(), 2 * std::size_t(kColoredClustersPerThread));
    for (int i = 0; i < steps; ++i) {
      one.step();
      two.step();
      ASSERT_EQ(one.fractureEvents(), two.fractureEvents()) << "step " << i;
      ASSERT_TRUE(sameBits(one.positions(), two.positions())) << "positions differ after step " << i;
      ASSERT_TRUE(sameBits(one.velocities(), two.velocities())) << "velocities differ after step " << i;
    }
    EXPECT_EQ(one.pieceCount(), two.pieceCount());
    EXPECT_EQ(one.stateHash(), two.stateHash());
    // Not a comparison of two resting bars: the scene cracked, several
    // times (3 cuts with the Gauss-Seidel sweeps, 5 with Jacobi; since no
    // crack splits a grip, the pulled face no longer tears off within the
    // 20 steps, so it may still be one piece; before cracks that open
    // nothing stopped counting as events, 4 or 5).
    test::measured(std::string(toString(sweep)) + " fracture events", double(one.fractureEvents()));
    test::measured(std::string(toString(sweep)) + " pieces", double(one.pieceCount()));
    EXPECT_GE(one.fractureEvents(), 3u);
  }
}

// The pinned result. scenes/cube_pull.json (thesis §7.1.2 on data/cube494,
// 100 Gauss-Seidel sweeps per step) for 180 frames: the cube tears below
// the held top face, the lower piece is dragged sideways from frame 120 and
// breaks again (6 cuts, 3 pieces, 1 compaction; about 2 s in Release).
//
// If this number changes, the simulation's results changed: a change that
// is meant to keep results (a refactor, a faster kernel) must not move it,
// and a change that moves it must say why in its commit message and
// update the constant there. (The build has no FMA contraction,
// -ffp-contract=off, so the bits do not depend on the CPU's instruction set.)
// Moved by internal damping (material.damping, 10/s by default), then by
// cracks that continue their plane and start across their neighbourhood's
// stretch, then by fronts measured across their crack: 6 cuts, 3 pieces
// and 1 compaction by frame 180 (were 22, 3, 2); then by cuts whose
// released strain relaxes the split pieces in position instead of
// launching them (fracture.recoil, 0 by default): the same 6 cuts, 3
// pieces and 1 compaction (then again when a held piece's pull that holds
// up gravity stayed in its velocity, and a free piece's spin was kept).
// With recoil 1 the result is bit for bit the one before that change.
// Then by seating (fracture.seat, 0.45 by default): 3 cuts, 3 pieces and no
// compaction by frame 180. Then by the Gauss-Seidel stretch measured on
// the sweeps' result, and no crack splitting what one handle holds: 2 cuts
// and 2 pieces by frame 180 (the lower piece splits later; 3 cuts and 3
// pieces by frame 300). The seat-0 and recoil-1 variants below are pinned
// too, so that the paths they take stay deterministic; they no longer
// reproduce an earlier engine. Then, with every result the same (the three
// runs' frames byte for byte), by hashing the crack each front vertex
// continues (with fracture.run=false every crack keeps its front).
constexpr uint64_t kCubePull180FramesHash = 0x8a1c06cd838a31ebull;
constexpr uint64_t kCubePull180FramesUnseatedHash = 0x5b153a632bc3a82bull;
constexpr uint64_t kCubePull180FramesFullRecoilHash = 0x29c67cd594c7031dull;  // with seat 0

TEST(WorldDeterminism, CubePullStateHashIsPinned) {
  if (!test::hasCube494()) GTEST_SKIP() << test::cube494Path() << " not present";
  const Scene scene = loadScene(test::shippedScenePath("cube_pull"));
  World world = makeSceneWorld(scene);
  const int frames = 180;
  for (int f = 0; f < frames; ++f) world.stepFrame();
  ASSERT_EQ(world.stepCount(), uint64_t(frames));
  EXPECT_EQ(world.fractureEvents(), 2u);
  EXPECT_EQ(world.pieceCount(), 2u);
  EXPECT_EQ(world.compactions(), 0u);
  EXPECT_EQ(world.stateHash(), kCubePull180FramesHash)
      << "state hash " << stateHashText(world.stateHash()) << ", pinned " << stateHashText(kCubePull180FramesHash)
      << ": the simulation's results changed";
}

TEST(WorldDeterminism, UnseatedCutsArePinned) {
  if (!test::hasCube494()) GTEST_SKIP() << test::cube494Path() << " not present";
  World world = makeSceneWorld(loadScene(test::shippedScenePath("cube_pull"), {"fracture.seat=0"}));
  for (int f = 0; f < 180; ++f) world.stepFrame();
  EXPECT_EQ(world.fractureEvents(), 14u);
  EXPECT_EQ(world.compactions(), 1u);
  EXPECT_EQ(world.stateHash(), kCubePull180FramesUnseatedHash)
      << "state hash " << stateHashText(world.stateHash()) << ", pinned "
      << stateHashText(kCubePull180FramesUnseatedHash);
}

TEST(WorldDeterminism, FullRecoilIsPinned) {
  if (!test::hasCube494()) GTEST_SKIP() << test::cube494Path() << " not present";
  const Scene scene = loadScene(test::shippedScenePath("cube_pull"), {"fracture.recoil=1", "fracture.seat=0"});
  World world = makeSceneWorld(scene);
  for (int f = 0; f < 180; ++f) world.stepFrame();
  EXPECT_EQ(world.fractureEvents(), 14u);
  EXPECT_EQ(world.stateHash(), kCubePull180FramesFullRecoilHash)
      << "state hash " << stateHashText(world.stateHash()) << ", pinned "
      << stateHashText(kCubePull180FramesFullRecoilHash);
}

}  // namespace
}  // namespace csmfrac
