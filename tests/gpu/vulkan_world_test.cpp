// The GPU backend in a whole world (solver.backend "vulkan"), on lavapipe
// in CI: cube_pull with the Jacobi sweep on the GPU against the CPU over
// 100 frames and its first cut; buffers grown from almost nothing give the
// same bits; and the backend's errors. (What a local cut uploads is tested
// on the sweeper, vulkan_sweep_test.cpp.)
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "csmfrac/error.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"
#include "gpu/gpu.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

World cubePull(const char* backend, std::vector<std::string> more = {}) {
  std::vector<std::string> sets = {"solver.sweep=jacobi", std::string("solver.backend=") + backend};
  sets.insert(sets.end(), more.begin(), more.end());
  return makeSceneWorld(loadScene(test::shippedScenePath("cube_pull"), sets));
}

double largestDifference(std::span<const Vec3f> a, std::span<const Vec3f> b) {
  double most = 0.0;
  for (std::size_t v = 0; v < a.size(); ++v) most = std::max(most, double(norm(a[v] - b[v])));
  return most;
}

#define SKIP_WITHOUT_VULKAN() \
  if (!gpuBackendBuilt()) GTEST_SKIP() << "this build has no Vulkan backend"

TEST(GpuWorld, CubePullAgreesWithTheCpuOver100FramesAndItsFirstCut) {
  SKIP_WITHOUT_VULKAN();
  World cpu = cubePull("cpu"), gpu = cubePull("vulkan");
  EXPECT_EQ(gpu.backendReport().backend, "vulkan");
  double worst = 0.0;
  for (int frame = 1; frame <= 100; ++frame) {
    cpu.stepFrame();
    gpu.stepFrame();
    ASSERT_EQ(cpu.mesh().vertexCount(), gpu.mesh().vertexCount()) << "frame " << frame;
    worst = std::max(worst, largestDifference(cpu.positions(), gpu.positions()));
  }
  if (std::getenv("CSMFRAC_TEST_VERBOSE")) std::printf("worst position difference %.3g m\n", worst);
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
  EXPECT_EQ(r.steps, 100u);
  EXPECT_EQ(r.submits, 100u);  // one per step
  EXPECT_EQ(r.dispatches, 100u * (2u * 100u + 1u));  // fit and gather per iteration, and the analysis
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

TEST(GpuWorld, BackendErrorsNameTheKey) {
  try {
    loadScene(test::shippedScenePath("cube_pull"), {"solver.backend=vulkan"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("solver.backend: \"vulkan\" runs the \"jacobi\" sweep only so far"),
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
    EXPECT_NE(std::string(e.what()).find("there is no GPU 9 (Vulkan lists 1, numbered from 0"), std::string::npos)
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
