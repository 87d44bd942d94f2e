// The GPU backend in a whole world (solver.backend "vulkan"), on lavapipe
// in CI: cube_pull with the Jacobi and the coloured sweeps on the GPU
// against the CPU over 100 frames and its first cut; live switches of the
// sweep; buffers grown from almost nothing give the
// same bits; and the backend's errors. (What a local cut uploads is tested
// on the sweeper, vulkan_sweep_test.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "csmfrac/error.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"
#include "gpu/gpu.hpp"
#include "test_scenes.hpp"
#include "gpu/test_gpu.hpp"

namespace csmfrac {
namespace {

World cubePull(const char* backend, std::vector<std::string> more = {}, const char* sweep = "jacobi") {
  std::vector<std::string> sets = {std::string("solver.sweep=") + sweep, std::string("solver.backend=") + backend,
                                   "solver.gpu=" + std::to_string(test::testGpu())};
  sets.insert(sets.end(), more.begin(), more.end());
  return makeSceneWorld(loadScene(test::shippedScenePath("cube_pull"), sets));
}

using test::largestDifference;

#define SKIP_WITHOUT_VULKAN() \
  if (!gpuBackendBuilt()) GTEST_SKIP() << "this build has no Vulkan backend"

// The CPU and the GPU run the same sweep over 100 frames (or `frames`) of cube_pull: the
// same cuts (step, centre, crack faces), the same pieces, positions within
// 1e-4 m; `dispatchesPerStep` checks the recording.
void expectCubePullAgrees(const char* sweep, uint64_t dispatchesPerStep, std::vector<std::string> more = {},
                          int frames = 100) {
  World cpu = cubePull("cpu", more, sweep), gpu = cubePull("vulkan", more, sweep);
  EXPECT_EQ(gpu.backendReport().backend, "vulkan");
  double worst = 0.0;
  for (int frame = 1; frame <= frames; ++frame) {
    cpu.stepFrame();
    gpu.stepFrame();
    ASSERT_EQ(cpu.mesh().vertexCount(), gpu.mesh().vertexCount()) << "frame " << frame;
    worst = std::max(worst, largestDifference(cpu.positions(), gpu.positions()));
  }
  if (std::getenv("CSMFRAC_TEST_VERBOSE"))
    std::printf("%s: worst position difference %.3g m, %zu cuts, %zu pieces, %llu dispatches\n", sweep, worst,
                gpu.fractureLog().size(), gpu.pieceCount(), (unsigned long long)gpu.backendReport().dispatches);
  EXPECT_LT(worst, 1e-4);  // on a 1 m cube pulled 0.75 m/s
  ASSERT_EQ(cpu.fractureLog().size(), gpu.fractureLog().size());
  ASSERT_GE(cpu.fractureLog().size(), 1u);
  for (std::size_t i = 0; i < cpu.fractureLog().size(); ++i) {
    EXPECT_EQ(cpu.fractureLog()[i].step, gpu.fractureLog()[i].step);
    EXPECT_EQ(cpu.fractureLog()[i].centerVertex, gpu.fractureLog()[i].centerVertex);
    EXPECT_EQ(cpu.fractureLog()[i].crackFaces, gpu.fractureLog()[i].crackFaces);
  }
  EXPECT_EQ(cpu.pieceCount(), gpu.pieceCount());
  EXPECT_EQ(cpu.mesh().tetCount(), gpu.mesh().tetCount());
  const BackendReport r = gpu.backendReport();
  EXPECT_EQ(r.steps, uint64_t(frames));
  // One per step, and one more in the steps whose analysis
  // fracture reads (a cluster past the running crack's threshold) but which
  // did not bring it back already (no contact could run: before the cut).
  EXPECT_EQ(r.submits, uint64_t(frames) + r.analysisSubmits);
  EXPECT_GE(r.analysisSubmits, 1u);             // the first step past the running crack's threshold
  EXPECT_LT(r.analysisSubmits, uint64_t(frames));  // not the first steps, unstretched
  // The GPU integrates after its sweeps too (six more dispatches: the
  // starts, the momentum's chunks and pieces, the velocities, the
  // damping's fits, the positions), in all steps but those after a cut.
  std::set<uint64_t> released;  // the steps after cuts
  for (const FractureEvent& e : gpu.fractureLog())
    if (e.step + 1 < uint64_t(frames)) released.insert(e.step + 1);
  EXPECT_EQ(r.integratedSteps, uint64_t(frames) - released.size());
  if (dispatchesPerStep) EXPECT_EQ(r.dispatches, uint64_t(frames) * dispatchesPerStep + 6u * r.integratedSteps);
}

TEST(GpuWorld, CubePullAgreesWithTheCpuOver100FramesAndItsFirstCut) {
  SKIP_WITHOUT_VULKAN();
  expectCubePullAgrees("jacobi", 2u * 100u + 1u);  // fit and gather per iteration, and the analysis
}

// The colour count changes with the cuts, so the dispatches are bounded:
// at least one colour per iteration, at most the 64 colours and the
// overflow, the analysis and the integration's six.
TEST(GpuWorld, CubePullColoredAgreesWithTheCpuOver100FramesAndItsFirstCut) {
  SKIP_WITHOUT_VULKAN();
  expectCubePullAgrees("gauss_seidel_colored", 0);
  World gpu = cubePull("vulkan", {}, "gauss_seidel_colored");
  gpu.stepFrame();
  const uint64_t d = gpu.backendReport().dispatches;
  EXPECT_EQ(gpu.backendReport().integratedSteps, 1u);
  EXPECT_GE(d, 100u * 8u + 7u);
  EXPECT_LE(d, 100u * 65u + 7u);
  EXPECT_EQ((d - 7) % 100u, 0u);  // the same colours in every iteration of a step, the analysis and the integration
}

// The compliant model (a 4 MPa material, as the stress suite's compliant
// runs use) on the GPU, with both sweeps (the coloured one over the 40
// frames that hold the first cut: it is slow on lavapipe).
TEST(GpuWorld, CompliantCubePullAgreesWithTheCpu) {
  SKIP_WITHOUT_VULKAN();
  expectCubePullAgrees("jacobi", 2u * 100u + 1u, {"material.youngs_modulus=4e6"});
  expectCubePullAgrees("gauss_seidel_colored", 0, {"material.youngs_modulus=4e6"}, 40);
}

// A compliant coloured drop onto the floor: the contact solve's
// Gauss-Seidel goes on from the sweep's corrections L, which the GPU sends
// back for it.
TEST(GpuWorld, CompliantColoredDropOntoTheFloorAgreesWithTheCpu) {
  SKIP_WITHOUT_VULKAN();
  auto drop = [](const char* backend) {
    return makeSceneWorld(loadScene(test::shippedScenePath("cube_drop"),
                                    {"solver.sweep=gauss_seidel_colored", std::string("solver.backend=") + backend,
                                     "solver.gpu=" + std::to_string(test::testGpu()), "material.youngs_modulus=1e6"}));
  };
  World cpu = drop("cpu"), gpu = drop("vulkan");
  double worst = 0.0, lowest = 1e9;
  for (int frame = 0; frame < 45; ++frame) {
    cpu.stepFrame();
    gpu.stepFrame();
    worst = std::max(worst, largestDifference(cpu.positions(), gpu.positions()));
    for (const Vec3f& x : cpu.positions()) lowest = std::min(lowest, double(x.y));
  }
  if (std::getenv("CSMFRAC_TEST_VERBOSE")) std::printf("drop: worst %.3g m, lowest %.3g m\n", worst, lowest);
  EXPECT_LT(lowest, 0.005);  // it reached the floor
  EXPECT_LT(worst, 1e-4);
  EXPECT_EQ(gpu.backendReport().backend, "vulkan");
}

// Objects with moduli of their own (plate_hit: a steel ball at the stiff
// limit, modulus 0, on a 1 MPa board resting on two supports): the GPU
// takes each cluster's beta, 0 for the ball's. Five frames of four steps.
TEST(GpuWorld, ObjectsWithTheirOwnModuliAgreeWithTheCpu) {
  SKIP_WITHOUT_VULKAN();
  auto plate = [](const char* backend) {
    return makeSceneWorld(loadScene(test::shippedScenePath("plate_hit"),
                                    {"solver.sweep=jacobi", std::string("solver.backend=") + backend,
                                     "solver.gpu=" + std::to_string(test::testGpu())}));
  };
  World cpu = plate("cpu"), gpu = plate("vulkan");
  double worst = 0.0;
  for (int frame = 0; frame < 5; ++frame) {
    cpu.stepFrame();
    gpu.stepFrame();
    ASSERT_EQ(cpu.mesh().vertexCount(), gpu.mesh().vertexCount());
    worst = std::max(worst, largestDifference(cpu.positions(), gpu.positions()));
  }
  if (std::getenv("CSMFRAC_TEST_VERBOSE")) std::printf("plate: worst %.3g m\n", worst);
  EXPECT_LT(worst, 1e-4);
  EXPECT_EQ(gpu.backendReport().backend, "vulkan");
  EXPECT_EQ(gpu.backendReport().steps, 20u);
}

// Settings changed live: a sweep the GPU does not run goes to the CPU (and
// the report says so) and back; an "auto" world that started on the CPU
// opens the GPU when switched to a sweep it runs.
TEST(GpuWorld, LiveSweepSwitchesMoveTheSweepsAndTheReport) {
  SKIP_WITHOUT_VULKAN();
  World w = cubePull("vulkan");
  w.stepFrame();
  LiveSettings live = w.liveSettings();
  live.sweep = SweepType::GaussSeidel;
  w.setLiveSettings(live);
  w.stepFrame();
  EXPECT_EQ(w.backendReport().backend, "cpu");
  EXPECT_EQ(w.backendReport().steps, 1u);
  EXPECT_NE(w.backendReport().fallback.find("the last step swept on the CPU: the GPU runs the \"jacobi\""),
            std::string::npos)
      << w.backendReport().fallback;
  live.sweep = SweepType::ColoredGaussSeidel;
  w.setLiveSettings(live);
  w.stepFrame();
  EXPECT_EQ(w.backendReport().backend, "vulkan");
  EXPECT_EQ(w.backendReport().steps, 2u);

  World a = cubePull("auto", {}, "gauss_seidel");
  a.stepFrame();
  EXPECT_EQ(a.backendReport().backend, "cpu");
  EXPECT_NE(a.backendReport().fallback.find("not the sequential \"gauss_seidel\""), std::string::npos);
  live = a.liveSettings();
  live.sweep = SweepType::Jacobi;
  a.setLiveSettings(live);
  a.stepFrame();
  EXPECT_EQ(a.backendReport().backend, "vulkan");
  EXPECT_EQ(a.backendReport().steps, 1u);
  EXPECT_EQ(a.backendReport().fallback, "");
}

TEST(GpuWorld, TwoRunsAndRegrownBuffersGiveTheSameBits) {
  SKIP_WITHOUT_VULKAN();
  World a = cubePull("vulkan"), b = cubePull("vulkan");
  gpu::setInitialCapacityForTests(16);
  World c = cubePull("vulkan");
  gpu::setInitialCapacityForTests(0);
  for (int frame = 0; frame < 40; ++frame) {
    a.stepFrame();
    b.stepFrame();
    c.stepFrame();
  }
  ASSERT_GE(a.fractureLog().size(), 1u);
  EXPECT_EQ(a.stateHash(), b.stateHash());
  EXPECT_EQ(a.stateHash(), c.stateHash());
  // The first cut rebuilds the set with twice the clusters, so a's buffers
  // grew too; c's, made without headroom, grew at every append.
  EXPECT_GT(c.backendReport().growths, a.backendReport().growths);
}

// A lost device or GPU memory running out (injected: the call fails as the
// driver would report it) ends the step with one Error(Gpu) that says so;
// the sweeper forgets what the GPU held, so the next step uploads it all
// again and runs.
TEST(GpuWorld, DeviceLostAndOutOfMemoryGiveOneClearError) {
  SKIP_WITHOUT_VULKAN();
  struct Disarm {
    ~Disarm() { gpu::injectFaultForTests(gpu::Fault::None); }
  } disarm;
  World w = cubePull("vulkan");
  w.stepFrame();
  const uint64_t uploadsBefore = w.backendReport().clusterUploads;
  gpu::injectFaultForTests(gpu::Fault::DeviceLost);
  try {
    w.stepFrame();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Gpu);
    EXPECT_STREQ(e.what(),
                 "GPU backend: submitting the step (vkQueueSubmit): the GPU was lost (VK_ERROR_DEVICE_LOST: a "
                 "driver reset or a hang)");
  }
  // The failed step left the world as it was: going on gives an
  // uninterrupted run's bits.
  World uninterrupted = cubePull("vulkan");
  uninterrupted.stepFrame();
  EXPECT_EQ(w.stateHash(), uninterrupted.stateHash());
  w.stepFrame();
  uninterrupted.stepFrame();
  EXPECT_EQ(w.backendReport().clusterUploads, uploadsBefore + 1);  // everything again
  EXPECT_EQ(w.backendReport().steps, 2u);                          // the failed step is not counted
  EXPECT_EQ(w.stateHash(), uninterrupted.stateHash());

  gpu::injectFaultForTests(gpu::Fault::OutOfMemory);
  World fresh = cubePull("vulkan");
  const uint64_t before = fresh.stateHash();
  try {
    fresh.stepFrame();  // the first step makes the buffers
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Gpu);
    EXPECT_NE(std::string(e.what()).find("GPU backend: allocating "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(" bytes of GPU memory (vkAllocateMemory): out of GPU memory "
                                         "(VK_ERROR_OUT_OF_DEVICE_MEMORY)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(fresh.stateHash(), before);  // as it was
  fresh.stepFrame();
  EXPECT_EQ(fresh.backendReport().steps, 1u);  // the step that failed is not counted
}

// An "auto" world switched live to a sweep the GPU runs opens the GPU in
// that step; if that first GPU step fails, the world is as it was too.
TEST(GpuWorld, AFailedFirstStepOfALateOpenedGpuLeavesTheWorldAsItWas) {
  SKIP_WITHOUT_VULKAN();
  struct Disarm {
    ~Disarm() { gpu::injectFaultForTests(gpu::Fault::None); }
  } disarm;
  World w = cubePull("auto", {}, "gauss_seidel");
  w.stepFrame();
  LiveSettings live = w.liveSettings();
  live.sweep = SweepType::Jacobi;
  w.setLiveSettings(live);
  const uint64_t before = w.stateHash();
  gpu::injectFaultForTests(gpu::Fault::OutOfMemory);
  EXPECT_THROW(w.stepFrame(), Error);
  EXPECT_EQ(w.stateHash(), before);
  w.stepFrame();
  EXPECT_EQ(w.backendReport().backend, "vulkan");
  EXPECT_EQ(w.backendReport().steps, 1u);
}

TEST(GpuWorld, BackendErrorsNameTheKey) {
  try {
    loadScene(test::shippedScenePath("cube_pull"), {"solver.backend=vulkan"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("solver.backend: \"vulkan\" runs the \"jacobi\" and "
                                         "\"gauss_seidel_colored\" sweeps, not the sequential \"gauss_seidel\""),
              std::string::npos)
        << e.what();
  }
  try {
    loadScene(test::shippedScenePath("cube_pull"), {"solver.backend=cuda"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("there is no CUDA backend"), std::string::npos) << e.what();
  }
  if (!gpuBackendBuilt()) return;
  try {
    cubePull("vulkan", {"solver.gpu=9"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Gpu);
    EXPECT_NE(std::string(e.what()).find("there is no GPU 9 (Vulkan lists " + std::to_string(listGpuDevices().size()) +
                                         ", numbered from 0"),
              std::string::npos)
        << e.what();
  }
  World fallback = cubePull("auto", {"solver.gpu=9"});
  EXPECT_EQ(fallback.backendReport().backend, "cpu");
  EXPECT_NE(fallback.backendReport().fallback.find("runs on the CPU: GPU backend: there is no GPU 9"),
            std::string::npos)
      << fallback.backendReport().fallback;
}

}  // namespace
}  // namespace csmfrac
