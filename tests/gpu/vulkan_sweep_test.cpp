// The GPU sweeps (src/gpu/) against the CPU's sweepJacobi and
// sweepColoredGaussSeidel, on Mesa's lavapipe in CI: the same problem, the
// same parameters, results within float rounding; two GPU runs
// bit-identical; and uploads that follow what changed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "csmfrac/error.hpp"
#include "gpu/gpu.hpp"
#include "mesh/adjacency.hpp"
#include "sim/clusters.hpp"
#include "sim/compliance.hpp"
#include "sim/sweeps.hpp"
#include "sim/sweep_problem.hpp"
#include "test_meshes.hpp"
#include "gpu/test_gpu.hpp"

namespace csmfrac {
namespace {

using Problem = test::SweepProblem;
Problem makeProblem() { return test::makeSweepProblem(); }

using test::largestDifference;

double largestLambdaMaxDifference(const ClusterSet& a, const ClusterSet& b) {
  double most = 0.0;
  for (std::size_t c = 0; c < a.size(); ++c) most = std::max(most, double(std::abs(a.lambdaMax[c] - b.lambdaMax[c])));
  return most;
}

// A soft material: the compliant sweeps stop well short of the rigid goals.
ComplianceInputs softMaterial() {
  ComplianceInputs in;
  in.youngs = 2e5;
  in.density = 1000.0;
  in.dt = 1.0 / 60.0;
  in.alpha = 0.9;
  return in;
}

std::unique_ptr<gpu::Sweeper> sweeperOrSkip() {
  if (!gpuBackendBuilt()) return nullptr;
  return gpu::makeSweeper(test::testGpu());
}

#define SKIP_WITHOUT_GPU(s) \
  if (!(s)) GTEST_SKIP() << "this build has no Vulkan backend"

TEST(GpuSweep, JacobiMatchesTheCpuWithinFloatRounding) {
  auto gpu = sweeperOrSkip();
  SKIP_WITHOUT_GPU(gpu);
  const Problem pr = makeProblem();
  for (float rho : {0.0f, 0.999f}) {
    for (int iterations : {1, 4, 13, 40}) {
      SweepParams params;
      params.iterations = iterations;
      params.chebyshevRho = rho;
      ClusterSet onCpu = test::clustersOf(pr.mesh, WeightMode::MassOverClusterCount), onGpu = onCpu;
      std::vector<Vec3f> pc = pr.p, pg = pr.p;
      JacobiScratch scratch;
      sweepJacobi(onCpu, pc, pr.pinned, params, scratch);
      gpu->sweepJacobi(onGpu, pg, pr.pinned, params);
      SCOPED_TRACE("rho " + std::to_string(rho) + ", " + std::to_string(iterations) + " iterations");
      if (std::getenv("CSMFRAC_TEST_VERBOSE")) std::printf("rho %g it %d: %.3g\n", rho, iterations, largestDifference(pc, pg));
      EXPECT_LT(largestDifference(pc, pg), 1e-5);  // on a 2 m bar moved by up to 0.4 m
      EXPECT_GT(largestDifference(pr.p, pg), 0.02);
      double lambda = 0.0, normal = 0.0;
      for (std::size_t c = 0; c < onCpu.size(); ++c) {
        lambda = std::max(lambda, double(std::abs(onCpu.lambdaMax[c] - onGpu.lambdaMax[c])));
        normal = std::max(normal, 1.0 - std::abs(double(dot(onCpu.crackNormalRest[c], onGpu.crackNormalRest[c]))));
        EXPECT_LT(norm(onCpu.centroid[c] - onGpu.centroid[c]), 2e-5);
      }
      EXPECT_LT(lambda, 2e-5);
      EXPECT_LT(normal, 1e-3);
    }
  }
}

// The coloured sweep: one dispatch per colour and iteration, and the
// clusters that found no colour one after another in one more. Here the
// last colour is moved to the overflow by hand, so that path runs too.
TEST(GpuSweep, ColoredMatchesTheCpuWithinFloatRounding) {
  auto gpu = sweeperOrSkip();
  SKIP_WITHOUT_GPU(gpu);
  const Problem pr = makeProblem();
  for (bool overflow : {false, true}) {
    for (int iterations : {1, 4, 13, 40}) {
      SweepParams params;
      params.iterations = iterations;
      ClusterSet onCpu = test::clustersOf(pr.mesh, WeightMode::MassOverClusterCount), onGpu = onCpu;
      ClusterColoring coloring;
      updateColoring(coloring, onCpu, pr.p.size());
      std::size_t colors = 0;
      for (const std::vector<uint32_t>& g : coloring.groups) colors += g.empty() ? 0 : 1;
      ASSERT_GE(colors, 4u);
      if (overflow) {
        std::vector<uint32_t>& last = coloring.groups[colors - 1];
        coloring.overflow = last;
        last.clear();
        --colors;
      }
      ClusterColoring forGpu = coloring;
      std::vector<Vec3f> pc = pr.p, pg = pr.p;
      sweepColoredGaussSeidel(onCpu, pc, pr.pinned, params, coloring);
      const uint64_t before = gpu->traffic().dispatches;
      gpu->sweepColored(onGpu, pg, pr.pinned, params, forGpu);
      SCOPED_TRACE(std::string(overflow ? "with" : "without") + " overflow, " + std::to_string(iterations) +
                   " iterations");
      if (std::getenv("CSMFRAC_TEST_VERBOSE"))
        std::printf("coloured it %d overflow %d: %.3g (%zu colours)\n", iterations, int(overflow),
                    largestDifference(pc, pg), colors);
      EXPECT_EQ(gpu->traffic().dispatches - before, uint64_t(iterations) * (colors + (overflow ? 1 : 0)) + 1);
      EXPECT_LT(largestDifference(pc, pg), 1e-5);
      EXPECT_GT(largestDifference(pr.p, pg), 0.02);
      EXPECT_LT(largestLambdaMaxDifference(onCpu, onGpu), 2e-5);
    }
  }
}

// The compliant model (material.youngs_modulus, sim/compliance.hpp): the
// metric's rotation, the held rotations, the shape offsets and the
// corrections L, on both sweeps, plain and accelerated.
TEST(GpuSweep, CompliantSweepsMatchTheCpuWithinFloatRounding) {
  auto gpu = sweeperOrSkip();
  SKIP_WITHOUT_GPU(gpu);
  const Problem pr = makeProblem();
  const ComplianceInputs in = softMaterial();
  for (bool colored : {false, true}) {
    for (float rho : colored ? std::vector<float>{0.0f} : std::vector<float>{0.0f, 0.999f}) {
      for (int iterations : {1, 4, 13, 40}) {
        const WeightMode mode = colored ? WeightMode::Mass : WeightMode::MassOverClusterCount;
        ClusterSet onCpu = test::clustersOf(pr.mesh, mode), onGpu = onCpu;
        ClusterCompliance cpuC, gpuC;
        prepareCompliance(onCpu, pr.mesh.mass, in, cpuC);
        prepareCompliance(onGpu, pr.mesh.mass, in, gpuC);
        SweepParams cpuParams, gpuParams;
        cpuParams.iterations = gpuParams.iterations = iterations;
        cpuParams.chebyshevRho = gpuParams.chebyshevRho = rho;
        useCompliance(cpuParams, cpuC);
        useCompliance(gpuParams, gpuC);
        std::vector<Vec3f> pc = pr.p, pg = pr.p;
        ClusterColoring coloring;
        if (colored) {
          updateColoring(coloring, onCpu, pr.p.size());
          if (iterations == 13) {  // and the clusters of no colour, one after another
            std::vector<uint32_t>& last = coloring.groups[1];
            coloring.overflow = last;
            last.clear();
          }
          ClusterColoring forGpu = coloring;
          sweepColoredGaussSeidel(onCpu, pc, pr.pinned, cpuParams, coloring);
          gpu->sweepColored(onGpu, pg, pr.pinned, gpuParams, forGpu);
          // Its corrections L come back: the contact solve goes on from them.
          double dl = 0.0, most = 0.0;
          for (std::size_t k = 0; k < cpuC.lambda.size(); ++k) {
            dl = std::max(dl, double(norm(cpuC.lambda[k] - gpuC.lambda[k])));
            most = std::max(most, double(norm(cpuC.lambda[k])));
          }
          EXPECT_LT(dl, 1e-5);
          EXPECT_GT(most, 1e-3);
        } else {
          JacobiScratch scratch;
          sweepJacobi(onCpu, pc, pr.pinned, cpuParams, scratch);
          gpu->sweepJacobi(onGpu, pg, pr.pinned, gpuParams);
        }
        SCOPED_TRACE(std::string(colored ? "coloured" : "jacobi") + ", rho " + std::to_string(rho) + ", " +
                     std::to_string(iterations) + " iterations");
        if (std::getenv("CSMFRAC_TEST_VERBOSE"))
          std::printf("compliant %s rho %g it %d: %.3g (moved %.3g)\n", colored ? "coloured" : "jacobi", rho,
                      iterations, largestDifference(pc, pg), largestDifference(pr.p, pg));
        EXPECT_LT(largestDifference(pc, pg), 1e-5);
        EXPECT_GT(largestDifference(pr.p, pg), 0.01);
        EXPECT_LT(largestLambdaMaxDifference(onCpu, onGpu), 2e-5);
      }
    }
  }
}

// The same sweep's compliance arrays go up once, not every step: a second
// step uploads the positions only.
TEST(GpuSweep, CompliantArraysAreUploadedOnlyWhenRecomputed) {
  auto gpu = sweeperOrSkip();
  SKIP_WITHOUT_GPU(gpu);
  const Problem pr = makeProblem();
  const ComplianceInputs in = softMaterial();
  ClusterSet cs = test::clustersOf(pr.mesh, WeightMode::MassOverClusterCount);
  ClusterCompliance c;
  std::vector<Vec3f> p = pr.p;
  const uint64_t positions = p.size() * sizeof(Vec3f);
  for (int step = 0; step < 3; ++step) {
    prepareCompliance(cs, pr.mesh.mass, in, c);
    // A change the version does not announce is not looked for (step 1);
    // with no version (0) the arrays are compared and the block goes up.
    if (step >= 1) c.beta[0] *= 1.5f;
    SweepParams params;
    params.iterations = 4;
    useCompliance(params, c);
    if (step == 2) params.complianceVersion = 0;
    const gpu::Traffic before = gpu->traffic();
    gpu->sweepJacobi(cs, p, pr.pinned, params);
    const uint64_t up = gpu->traffic().uploadBytes - before.uploadBytes;
    if (step == 1) EXPECT_EQ(up, positions);
    if (step == 2) EXPECT_EQ(up, positions + 256);  // beta's first block
  }
}

// A dispatch wider than the device allows goes on in rows in y: here the
// limit is 2 groups (128 items) a row, so the bar's 225 vertices and
// clusters take 2 rows; the bits are those of one row.
TEST(GpuSweep, DispatchesSplitIntoRowsGiveTheSameBits) {
  auto wide = sweeperOrSkip();
  SKIP_WITHOUT_GPU(wide);
  gpu::setDispatchLimitForTests(2);
  auto rows = gpu::makeSweeper(test::testGpu());
  gpu::setDispatchLimitForTests(0);
  const Problem pr = makeProblem();
  ASSERT_GT(pr.p.size(), 128u);
  for (bool colored : {false, true}) {
    const WeightMode mode = colored ? WeightMode::Mass : WeightMode::MassOverClusterCount;
    ClusterSet a = test::clustersOf(pr.mesh, mode), b = a;
    std::vector<Vec3f> pa = pr.p, pb = pr.p;
    SweepParams params;
    params.iterations = 12;
    params.chebyshevRho = colored ? 0.0f : 0.999f;
    ClusterColoring coloring;
    updateColoring(coloring, a, pr.p.size());
    if (colored) {
      wide->sweepColored(a, pa, pr.pinned, params, coloring);
      rows->sweepColored(b, pb, pr.pinned, params, coloring);
    } else {
      wide->sweepJacobi(a, pa, pr.pinned, params);
      rows->sweepJacobi(b, pb, pr.pinned, params);
    }
    EXPECT_EQ(std::memcmp(pa.data(), pb.data(), pa.size() * sizeof(Vec3f)), 0) << (colored ? "coloured" : "jacobi");
    EXPECT_EQ(std::memcmp(a.lambdaMax.data(), b.lambdaMax.data(), a.size() * sizeof(float)), 0);
    EXPECT_GT(largestDifference(pr.p, pb), 0.02);
  }
}

TEST(GpuSweep, TwoRunsAreBitIdentical) {
  auto a = sweeperOrSkip();
  SKIP_WITHOUT_GPU(a);
  auto b = gpu::makeSweeper(test::testGpu());
  const Problem pr = makeProblem();
  SweepParams params;
  params.iterations = 30;
  params.chebyshevRho = 0.999f;
  ClusterSet ca = test::clustersOf(pr.mesh, WeightMode::MassOverClusterCount), cb = ca;
  std::vector<Vec3f> pa = pr.p, pb = pr.p;
  for (int step = 0; step < 3; ++step) {
    a->sweepJacobi(ca, pa, pr.pinned, params);
    b->sweepJacobi(cb, pb, pr.pinned, params);
  }
  EXPECT_EQ(std::memcmp(pa.data(), pb.data(), pa.size() * sizeof(Vec3f)), 0);
  EXPECT_EQ(std::memcmp(ca.lambdaMax.data(), cb.lambdaMax.data(), ca.size() * sizeof(float)), 0);
}

// A local change of the cluster set (what a cut does to it: a few clusters
// invalidated and rebuilt at the end, their members' gather rows redone)
// uploads the appended tails and the changed blocks of the flags and rows,
// not the set.
TEST(GpuSweep, ALocalRebuildUploadsItsTailsAndChangedBlocksOnly) {
  auto gpu = sweeperOrSkip();
  SKIP_WITHOUT_GPU(gpu);
  const Problem pr = makeProblem();
  const Csr vertexTets = buildVertexTets(pr.mesh);
  ClusterSet cs = test::clustersOf(pr.mesh, WeightMode::MassOverClusterCount);
  std::vector<Vec3f> p = pr.p;
  SweepParams params;
  params.iterations = 4;
  gpu->sweepJacobi(cs, p, pr.pinned, params);
  const gpu::Traffic first = gpu->traffic();
  EXPECT_EQ(first.clusterBytes, first.fullClusterBytes);  // the first step uploads the whole set
  gpu->sweepJacobi(cs, p, pr.pinned, params);
  EXPECT_EQ(gpu->traffic().clusterBytes, first.clusterBytes);  // nothing changed, nothing uploaded
  EXPECT_EQ(gpu->traffic().uploadBytes - first.uploadBytes, p.size() * sizeof(Vec3f));  // the positions only
  const std::size_t clusters = cs.size(), members = cs.memberCount();
  rebuildClustersAt(cs, pr.mesh, vertexTets, {40, 41, 42}, WeightMode::MassOverClusterCount);
  const uint64_t appended = (cs.size() - clusters) * (4 + 4 + 36) + (cs.memberCount() - members) * (4 + 4 + 12);
  ASSERT_GT(appended, 0u);
  const gpu::Traffic before = gpu->traffic();
  gpu->sweepJacobi(cs, p, pr.pinned, params);
  const uint64_t bytes = gpu->traffic().clusterBytes - before.clusterBytes;
  const uint64_t full = gpu->traffic().fullClusterBytes - before.fullClusterBytes;
  // The tails, the redone gather rows' items (a row of 10 to 30 slots for
  // each of the ~60 vertices whose clusters changed) and a few 256-byte
  // blocks of the flags and row ranges.
  if (std::getenv("CSMFRAC_TEST_VERBOSE"))
    std::printf("local rebuild: %llu bytes (tails %llu) of %llu\n", (unsigned long long)bytes,
                (unsigned long long)appended, (unsigned long long)full);
  EXPECT_GE(bytes, appended);
  EXPECT_LE(bytes, appended + 16384);
  EXPECT_LT(bytes * 5, full);
  // And the result is the one a fresh sweeper, uploading everything, gets.
  auto fresh = gpu::makeSweeper(test::testGpu());
  ClusterSet again = cs;
  std::vector<Vec3f> p2 = p, p3 = p;
  gpu->sweepJacobi(cs, p2, pr.pinned, params);
  fresh->sweepJacobi(again, p3, pr.pinned, params);
  EXPECT_EQ(std::memcmp(p2.data(), p3.data(), p2.size() * sizeof(Vec3f)), 0);
}

// Disarms an injected fault however the test ends.
struct FaultGuard {
  ~FaultGuard() { gpu::injectFaultForTests(gpu::Fault::None); }
};

// A buffer that fails to grow after a local rebuild (made without
// headroom, so that the rebuild's tails need a new one) fails that step;
// the next step uploads everything again and gets a fresh sweeper's bits.
TEST(GpuSweep, AFailedGrowthIsFollowedByAFullUpload) {
  if (!gpuBackendBuilt()) GTEST_SKIP() << "this build has no Vulkan backend";
  FaultGuard guard;
  gpu::setInitialCapacityForTests(16);
  auto gpu = gpu::makeSweeper(test::testGpu());
  gpu::setInitialCapacityForTests(0);
  const Problem pr = makeProblem();
  const Csr vertexTets = buildVertexTets(pr.mesh);
  ClusterSet cs = test::clustersOf(pr.mesh, WeightMode::MassOverClusterCount);
  std::vector<Vec3f> p = pr.p;
  SweepParams params;
  params.iterations = 4;
  gpu->sweepJacobi(cs, p, pr.pinned, params);
  rebuildClustersAt(cs, pr.mesh, vertexTets, {40, 41, 42}, WeightMode::MassOverClusterCount);
  const uint64_t steps = gpu->traffic().steps;
  gpu::injectFaultForTests(gpu::Fault::OutOfMemory);
  ClusterSet failed = cs;
  std::vector<Vec3f> pf = p;
  try {
    gpu->sweepJacobi(failed, pf, pr.pinned, params);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Gpu);
    EXPECT_NE(std::string(e.what()).find("out of GPU memory"), std::string::npos) << e.what();
  }
  EXPECT_EQ(gpu->traffic().steps, steps);  // the failed step is not counted
  auto fresh = gpu::makeSweeper(test::testGpu());
  ClusterSet again = cs;
  std::vector<Vec3f> p2 = p, p3 = p;
  gpu->sweepJacobi(cs, p2, pr.pinned, params);
  fresh->sweepJacobi(again, p3, pr.pinned, params);
  EXPECT_EQ(std::memcmp(p2.data(), p3.data(), p2.size() * sizeof(Vec3f)), 0);
  EXPECT_GT(largestDifference(p, p2), 0.0);
}

// After a local rebuild the colouring changes at the rebuilt clusters only
// (updateColoring), and the coloured sweep uploads their tails and the
// changed blocks of the colour lists, with a fresh sweeper's result.
TEST(GpuSweep, TheColoredSweepAfterALocalRebuildUploadsLittleAndMatchesAFreshOne) {
  auto gpu = sweeperOrSkip();
  SKIP_WITHOUT_GPU(gpu);
  const Problem pr = makeProblem();
  const Csr vertexTets = buildVertexTets(pr.mesh);
  ClusterSet cs = test::clustersOf(pr.mesh, WeightMode::Mass);
  ClusterColoring coloring;
  updateColoring(coloring, cs, pr.p.size());
  std::vector<Vec3f> p = pr.p;
  SweepParams params;
  params.iterations = 4;
  gpu->sweepColored(cs, p, pr.pinned, params, coloring);
  rebuildClustersAt(cs, pr.mesh, vertexTets, {40, 41, 42}, WeightMode::Mass);
  updateColoring(coloring, cs, pr.p.size());
  const gpu::Traffic before = gpu->traffic();
  ClusterSet again = cs;
  std::vector<Vec3f> p2 = p, p3 = p;
  gpu->sweepColored(cs, p2, pr.pinned, params, coloring);
  const uint64_t bytes = gpu->traffic().clusterBytes - before.clusterBytes;
  const uint64_t full = gpu->traffic().fullClusterBytes - before.fullClusterBytes;
  if (std::getenv("CSMFRAC_TEST_VERBOSE"))
    std::printf("coloured local rebuild: %llu of %llu bytes\n", (unsigned long long)bytes, (unsigned long long)full);
  EXPECT_GT(bytes, 0u);
  EXPECT_LT(bytes * 3, full);
  auto fresh = gpu::makeSweeper(test::testGpu());
  fresh->sweepColored(again, p3, pr.pinned, params, coloring);
  EXPECT_EQ(std::memcmp(p2.data(), p3.data(), p2.size() * sizeof(Vec3f)), 0);
}

}  // namespace
}  // namespace csmfrac
