// The integration on the GPU (gpu::Integration, docs/gpu.md): after its
// sweeps the GPU projects each piece's momentum, integrates, damps
// and moves the vertices, keeps positions and velocities between steps and
// uploads only what the CPU changed. Each scene runs on both backends and
// is compared: positions and velocities, step by step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "csmfrac/error.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"
#include "gpu/gpu.hpp"
#include "gpu/test_gpu.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

#define SKIP_WITHOUT_VULKAN() \
  if (!gpuBackendBuilt()) GTEST_SKIP() << "this build has no Vulkan backend"

// Jacobi unless `more` says otherwise (a later --set wins).
World sceneOn(const std::string& path, const char* backend, std::vector<std::string> more = {}) {
  std::vector<std::string> sets = {"solver.sweep=jacobi", std::string("solver.backend=") + backend,
                                   "solver.gpu=" + std::to_string(test::testGpu())};
  sets.insert(sets.end(), more.begin(), more.end());
  return makeSceneWorld(loadScene(path, sets));
}

using test::largestDifference;

struct Agreement {
  double position = 0.0, velocity = 0.0;
  double flight = 0.0;  // the worst position difference before anything touched a collider
  uint64_t integrated = 0, steps = 0;
};

Agreement runBoth(const std::string& path, int frames, std::vector<std::string> more = {}) {
  World cpu = sceneOn(path, "cpu", more), gpu = sceneOn(path, "vulkan", more);
  Agreement a;
  bool landed = false;  // on the floor (y = 0) of the contact scenes
  for (int frame = 0; frame < frames; ++frame) {
    cpu.stepFrame();
    gpu.stepFrame();
    EXPECT_EQ(cpu.mesh().vertexCount(), gpu.mesh().vertexCount()) << path << " frame " << frame;
    if (cpu.mesh().vertexCount() != gpu.mesh().vertexCount()) return a;
    a.position = std::max(a.position, largestDifference(cpu.positions(), gpu.positions()));
    float lowest = 1e9f;
    for (const Vec3f& x : cpu.positions()) lowest = std::min(lowest, x.y);
    if (lowest > 0.02f && !landed) a.flight = a.position;
    landed = landed || !(lowest > 0.02f);
    a.velocity = std::max(a.velocity, largestDifference(cpu.velocities(), gpu.velocities()));
  }
  EXPECT_EQ(cpu.pieceCount(), gpu.pieceCount()) << path;
  EXPECT_EQ(cpu.fractureLog().size(), gpu.fractureLog().size()) << path;
  a.integrated = gpu.backendReport().integratedSteps;
  a.steps = gpu.backendReport().steps;
  if (std::getenv("CSMFRAC_TEST_VERBOSE"))
      std::printf("%s: worst position %.3g m (in flight %.3g m), velocity %.3g m/s, %llu of %llu steps integrated on the GPU\n",
                path.c_str(), a.position, a.flight, a.velocity, (unsigned long long)a.integrated,
                (unsigned long long)a.steps);
  return a;
}

// A turned, spinning cube dropped on the floor: free fall and spin (the
// momentum projection of a free piece), the landing (the contact stage
// moves vertices on the CPU, which go up again), internal damping.
TEST(GpuIntegration, ADroppedSpinningCubeAgreesWithTheCpu) {
  SKIP_WITHOUT_VULKAN();
  const Agreement a = runBoth(test::shippedScenePath("cube_drop"), 60);
  EXPECT_EQ(a.integrated, a.steps);  // nothing breaks: every step
  // In flight the two agree as the sweeps do (about 5e-6 m, on lavapipe);
  // the landing's contact amplifies that: CPU against GPU sweeps with the
  // CPU's integration differs by 3.0e-4 m over these 60 frames, with the
  // GPU's by 3.2e-4 m.
  EXPECT_LT(a.flight, 2e-5);
  EXPECT_LT(a.position, 1e-3);
  EXPECT_LT(a.velocity, 2e-2);
}

// Velocity damping (solver.damping) on, and the internal damping off (its
// fits are not dispatched then: one dispatch fewer a step).
TEST(GpuIntegration, GlobalDampingAndNoInternalDampingAgreeWithTheCpu) {
  SKIP_WITHOUT_VULKAN();
  const Agreement global = runBoth(test::shippedScenePath("cube_drop"), 30, {"solver.damping=3"});
  EXPECT_LT(global.flight, 2e-5);
  const Agreement none = runBoth(test::shippedScenePath("cube_drop"), 30, {"material.damping=0"});
  EXPECT_LT(none.flight, 2e-5);
  World damped = sceneOn(test::shippedScenePath("cube_drop"), "vulkan");
  World undamped = sceneOn(test::shippedScenePath("cube_drop"), "vulkan", {"material.damping=0"});
  for (int i = 0; i < 3; ++i) {
    damped.step();
    undamped.step();
  }
  EXPECT_EQ(damped.backendReport().dispatches, undamped.backendReport().dispatches + 3u);
}

// The same after the coloured sweep, whose Gauss-Seidel order leaves a net
// torque for the momentum projection to take out.
TEST(GpuIntegration, TheColoredSweepsDroppedCubeAgreesWithTheCpu) {
  SKIP_WITHOUT_VULKAN();
  const Agreement a = runBoth(test::shippedScenePath("cube_drop"), 60, {"solver.sweep=gauss_seidel_colored"});
  EXPECT_EQ(a.integrated, a.steps);
  EXPECT_LT(a.flight, 2e-5);
  EXPECT_LT(a.position, 1e-3);
}

// Several objects, pieces hitting pieces: one momentum projection per
// piece, each from its own vertex list.
TEST(GpuIntegration, AKnockedWallOfSeveralObjectsAgreesWithTheCpu) {
  SKIP_WITHOUT_VULKAN();
  const Agreement a = runBoth(test::shippedScenePath("wall_knockdown"), 30);
  EXPECT_EQ(a.integrated, a.steps);
  // Ten pieces on a floor, hit by a ball: contact on every step amplifies
  // the float differences (with the CPU's integration 1.4e-4 m, with the
  // GPU's 1.0e-3 m over these 30 frames; both start at 2e-7 to 9e-7 m).
  // Since resting pairs last (docs/contact.md), whether a pair lasts is one
  // more decision a float's difference can turn: 5.2e-3 m over 30 frames,
  // 1.1e-4 m over the first 20 (before: 1.0e-3 and 5.0e-5; by frame 40
  // 1.3e-2 m, and 5.2e-2 m before). A wrong momentum projection moves a
  // brick by centimetres in a frame.
  EXPECT_LT(a.position, 1e-2);
}

// A force load acting after the solve (the rigid model): its accelerations
// go up when they change.
TEST(GpuIntegration, AForceLoadAgreesWithTheCpu) {
  SKIP_WITHOUT_VULKAN();
  const Agreement a = runBoth(std::string(CSMFRAC_SOURCE_DIR) + "/scenes/stress/cantilever_force.json", 40,
                              {"fracture.enabled=false"});
  EXPECT_EQ(a.integrated, a.steps);
  EXPECT_LT(a.position, 1e-4);
}

// A piece summed in chunks by several work groups (here 7 vertices each,
// 71 chunks for the cube's 495) gives its momentum projection within float
// rounding of one summed by one group: the same fall and spin, as the CPU's.
TEST(GpuIntegration, APieceSummedInChunksMovesAsOneSummedWhole) {
  SKIP_WITHOUT_VULKAN();
  // Compliant (1 MPa): its goals do not keep a free piece's momentum
  // exactly, so the projection has work to do.
  const std::vector<std::string> more = {"material.youngs_modulus=1e6"};
  World whole = sceneOn(test::shippedScenePath("cube_drop"), "vulkan", more);
  // 71 work groups in rows of 3 (the rows in y of a dispatch past the
  // device's count).
  gpu::setMomentumChunkForTests(7);
  gpu::setDispatchLimitForTests(3);
  World chunked = sceneOn(test::shippedScenePath("cube_drop"), "vulkan", more);
  gpu::setMomentumChunkForTests(0);
  gpu::setDispatchLimitForTests(0);
  World cpu = sceneOn(test::shippedScenePath("cube_drop"), "cpu", more);
  double apart = 0.0, fromCpu = 0.0;
  for (int frame = 0; frame < 12; ++frame) {  // in flight
    whole.stepFrame();
    chunked.stepFrame();
    cpu.stepFrame();
    apart = std::max(apart, largestDifference(whole.positions(), chunked.positions()));
    fromCpu = std::max(fromCpu, largestDifference(cpu.positions(), chunked.positions()));
  }
  if (std::getenv("CSMFRAC_TEST_VERBOSE")) std::printf("chunked: %.3g m from whole, %.3g m from the CPU\n", apart, fromCpu);
  EXPECT_LT(apart, 1e-5);  // measured 3.1e-6 (the sums' order; the CPU's sweeps differ as much)
  EXPECT_LT(fromCpu, 2e-5);
  EXPECT_NE(whole.stateHash(), 0u);
}

// In free fall the CPU changes nothing the GPU holds: after the first
// step, a step uploads no byte. What comes back is the step's end, the
// rotations and the count past analysisAbove: none of the analysis, though
// a collider is there (the contact solve analyses what it touches).
TEST(GpuIntegration, AFreeFallUploadsNothingAfterTheFirstStep) {
  SKIP_WITHOUT_VULKAN();
  World w = sceneOn(test::shippedScenePath("cube_drop"), "vulkan");
  w.step();
  const BackendReport first = w.backendReport();
  for (int i = 0; i < 5; ++i) w.step();
  const BackendReport later = w.backendReport();
  float lowest = 1e9f;
  for (const Vec3f& x : w.positions()) lowest = std::min(lowest, x.y);
  ASSERT_GT(lowest, 0.05f) << "it is still falling";
  EXPECT_EQ(later.integratedSteps, 6u);
  EXPECT_EQ(later.uploadBytes, first.uploadBytes);
  const uint64_t nv = w.mesh().vertexCount(), nc = w.clusters().size();
  EXPECT_EQ(later.downloadBytes - first.downloadBytes, 5u * (2u * nv * 12u + nc * 16u + 4u));
  EXPECT_EQ(later.analysisSteps, 0u);
}

// The largest differences between two views of one cluster set (x's valid
// clusters): centroid and lambdaMax.
struct RowsApart {
  double centroid = 0.0, lambda = 0.0;
};
RowsApart rowsApart(const ClusterView& x, const ClusterView& y) {
  RowsApart most;
  for (uint32_t c = 0; c < x.size(); ++c) {
    if (!x.valid(c)) continue;
    most.centroid = std::max(most.centroid, double(norm(x.centroid(c) - y.centroid(c))));
    most.lambda = std::max(most.lambda, double(std::abs(x.lambdaMax(c) - y.lambdaMax(c))));
  }
  return most;
}

// Where nothing is stretched near a threshold and no contact can run, none
// of the analysis comes back with a step, only the GPU's count of the
// clusters past analysisAbove (4 bytes, 0); the analysis waits on the GPU
// until World::clusters() asks, and is then the CPU's within rounding (its grips move 1.25e-2 m a step, so a stale
// centroid next to them would be off by about that).
TEST(GpuIntegration, AnUnstretchedStepBringsBackNoAnalysis) {
  SKIP_WITHOUT_VULKAN();
  World cpu = sceneOn(test::shippedScenePath("cube_pull"), "cpu");
  World gpu = sceneOn(test::shippedScenePath("cube_pull"), "vulkan");
  cpu.step();
  gpu.step();
  const BackendReport first = gpu.backendReport();
  for (int i = 0; i < 3; ++i) {
    cpu.step();
    gpu.step();
  }
  const BackendReport later = gpu.backendReport();
  const uint64_t nv = gpu.mesh().vertexCount(), nc = cpu.clusters().size();  // (the CPU world's: the same set)
  EXPECT_EQ(later.analysisSteps, 0u);
  EXPECT_EQ(later.submits, 4u);
  // positions and velocities, rotations, the count
  EXPECT_EQ(later.downloadBytes - first.downloadBytes, 3u * (2u * nv * 12u + nc * 16u + 4u));
  EXPECT_EQ(gpu.validClusterCount(), cpu.validClusterCount());
  EXPECT_EQ(gpu.backendReport().analysisSubmits, 0u);  // a count needs none of it
  const ClusterView onGpu = gpu.clusters(), onCpu = cpu.clusters();
  EXPECT_EQ(gpu.backendReport().analysisSubmits, 1u);  // clusters() brought it back
  EXPECT_EQ(gpu.backendReport().downloadBytes - later.downloadBytes, nc * 13u * 4u);
  const RowsApart apart = rowsApart(onCpu, onGpu);
  EXPECT_LT(apart.centroid, 1e-5);
  EXPECT_LT(apart.lambda, 1e-5);
  gpu.clusters();  // nothing more to fetch
  EXPECT_EQ(gpu.backendReport().analysisSubmits, 1u);
}

// The largest centroid difference between two worlds' clusters.
double centroidsApart(const World& a, const World& b) {
  const ClusterView x = a.clusters(), y = b.clusters();
  double most = 0.0;
  for (uint32_t c = 0; c < x.size(); ++c)
    if (x.valid(c)) most = std::max(most, double(norm(x.centroid(c) - y.centroid(c))));
  return most;
}

void switchSweep(World& w, SweepType sweep) {
  LiveSettings live = w.liveSettings();
  live.sweep = sweep;
  w.setLiveSettings(live);
}

// An analysis left on the GPU is not brought back over a newer one: after a
// live switch to the sequential sweep (on the CPU, the same cluster set),
// and across a live switch that rebuilds the set (Jacobi to coloured).
TEST(GpuIntegration, ALiveSweepSwitchKeepsTheNewestAnalysis) {
  SKIP_WITHOUT_VULKAN();
  const std::string pull = test::shippedScenePath("cube_pull");
  {
    World cpu = sceneOn(pull, "cpu", {"solver.sweep=gauss_seidel_colored"});
    World gpu = sceneOn(pull, "vulkan", {"solver.sweep=gauss_seidel_colored"});
    for (int i = 0; i < 3; ++i) cpu.step(), gpu.step();
    switchSweep(cpu, SweepType::GaussSeidel);
    switchSweep(gpu, SweepType::GaussSeidel);
    cpu.step();
    gpu.step();
    EXPECT_LT(centroidsApart(cpu, gpu), 1e-5);  // the stale GPU one: 7.7e-3 m
  }
  World cpu = sceneOn(pull, "cpu"), gpu = sceneOn(pull, "vulkan");
  for (int i = 0; i < 3; ++i) cpu.step(), gpu.step();
  switchSweep(cpu, SweepType::ColoredGaussSeidel);
  switchSweep(gpu, SweepType::ColoredGaussSeidel);
  EXPECT_LT(centroidsApart(cpu, gpu), 1e-5);  // lost in the rebuild: 2e-2 m
}

// A step brings back only the rows fracture reads, and a cut changes the
// set those rows belong to (cube_pull's first cut rebuilds it whole):
// after the cut step, World::clusters() shows every cluster the row its
// state came from, the GPU's, as the CPU's shows its own (rows left over
// from earlier steps were 0.14 m off here), and looking changes nothing
// the simulation goes on from.
TEST(GpuIntegration, AfterACutTheClustersShowTheRowsTheirStateCameFrom) {
  SKIP_WITHOUT_VULKAN();
  const std::string pull = test::shippedScenePath("cube_pull");
  World cpu = sceneOn(pull, "cpu"), gpu = sceneOn(pull, "vulkan"), unlooked = sceneOn(pull, "vulkan");
  int k = 0;
  while (gpu.fractureLog().empty() && k < 150) cpu.step(), gpu.step(), unlooked.step(), ++k;
  ASSERT_LT(k, 150) << "cube_pull must cut";
  ASSERT_EQ(cpu.fractureLog().size(), gpu.fractureLog().size()) << "the same first cut, in the same step";
  ASSERT_EQ(cpu.clusters().size(), gpu.clusters().size());
  const ClusterView x = cpu.clusters(), y = gpu.clusters();
  const RowsApart apart = rowsApart(x, y);
  EXPECT_LT(apart.centroid, 1e-4);
  EXPECT_LT(apart.lambda, 1e-4);
  EXPECT_EQ(gpu.stateHash(), unlooked.stateHash());
  for (int i = 0; i < 3; ++i) gpu.step(), unlooked.step();
  EXPECT_EQ(gpu.stateHash(), unlooked.stateHash());
}

// A GPU failure in the step's own fetch of the analysis (its second
// submit) leaves the world as it was before the step, as one in the first.
TEST(GpuIntegration, AFailedAnalysisFetchLeavesTheWorldAsItWas) {
  SKIP_WITHOUT_VULKAN();
  struct Disarm {
    ~Disarm() { gpu::injectFaultForTests(gpu::Fault::None); }
  } disarm;
  const std::string pull = test::shippedScenePath("cube_pull");
  World ahead = sceneOn(pull, "vulkan");
  int k = 0;  // the first step that fetches it
  while (ahead.backendReport().analysisSubmits == 0 && k < 100) ahead.step(), ++k;
  ASSERT_LT(k, 100);
  World failing = sceneOn(pull, "vulkan"), unfailed = sceneOn(pull, "vulkan");
  for (int i = 0; i + 1 < k; ++i) failing.step(), unfailed.step();
  gpu::injectFaultForTests(gpu::Fault::DeviceLost, 2);  // the step's main submit, then the fetch
  EXPECT_THROW(failing.step(), Error);
  EXPECT_EQ(failing.backendReport().steps, uint64_t(k - 1));
  EXPECT_EQ(failing.stateHash(), unfailed.stateHash());
  failing.step();
  unfailed.step();
  EXPECT_EQ(failing.stateHash(), unfailed.stateHash());
}

}  // namespace
}  // namespace csmfrac
