// The GPU's stretch analysis comes back only where a step reads it
// (docs/gpu.md, "One step"): fit.comp counts the valid clusters whose
// lambdaMax passes SweepParams::analysisAbove, and a step with none brings
// back that count alone (4 bytes); a step with some brings the whole
// analysis back before it ends.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "gpu/gpu.hpp"
#include "gpu/test_gpu.hpp"
#include "sim/clusters.hpp"
#include "sim/sweep_problem.hpp"
#include "sim/sweeps.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

// The GPU's analysis against the CPU's, over the valid clusters: lambdaMax,
// crack normal and centroid within float rounding.
void expectSameAnalysis(const ClusterSet& cpu, const ClusterSet& gpu) {
  double lambda = 0.0, normal = 0.0, centroid = 0.0;
  for (std::size_t c = 0; c < cpu.size(); ++c) {
    if (!cpu.valid[c]) continue;
    lambda = std::max(lambda, double(std::abs(cpu.lambdaMax[c] - gpu.lambdaMax[c])));
    normal = std::max(normal, 1.0 - std::abs(double(dot(cpu.crackNormalRest[c], gpu.crackNormalRest[c]))));
    centroid = std::max(centroid, double(norm(cpu.centroid[c] - gpu.centroid[c])));
  }
  EXPECT_LT(lambda, 2e-5);
  EXPECT_LT(normal, 1e-3);
  EXPECT_LT(centroid, 2e-5);
}

TEST(GpuAnalysis, ComesBackInTheStepWhereAClusterPassesTheThresholdAndWaitsWhereNone) {
  if (!gpuBackendBuilt()) GTEST_SKIP() << "this build has no Vulkan backend";
  const test::SweepProblem pr = test::makeSweepProblem();
  SweepParams params;
  params.iterations = 13;
  ClusterSet reference = test::clustersOf(pr.mesh, WeightMode::MassOverClusterCount);
  std::vector<Vec3f> p = pr.p;
  JacobiScratch scratch;
  sweepJacobi(reference, p, pr.pinned, params, scratch);
  std::vector<float> lambdas;
  for (std::size_t c = 0; c < reference.size(); ++c)
    if (reference.valid[c]) lambdas.push_back(reference.lambdaMax[c]);
  std::sort(lambdas.begin(), lambdas.end());
  ASSERT_GT(lambdas.back() - lambdas.front(), 0.05f) << "the problem must stretch some clusters more than others";
  params.fullAnalysis = false;
  const std::size_t nc = reference.size(), nv = pr.p.size();

  // Half the clusters past the threshold: the whole analysis, in one more
  // submit of the same step.
  {
    auto gpu = gpu::makeSweeper(test::testGpu());
    params.analysisAbove = lambdas[lambdas.size() / 2];
    ClusterSet cs = test::clustersOf(pr.mesh, WeightMode::MassOverClusterCount);
    std::vector<Vec3f> q = pr.p;
    gpu->sweepJacobi(cs, q, pr.pinned, params);
    EXPECT_FALSE(gpu->analysisPending());
    EXPECT_EQ(gpu->traffic().analysisSteps, 1u);
    EXPECT_EQ(gpu->traffic().analysisSubmits, 1u);
    EXPECT_EQ(gpu->traffic().downloadBytes, nv * 12u + nc * 16u + 4u + nc * 13u * 4u);
    expectSameAnalysis(reference, cs);
  }

  // None past it: the count comes back alone, the CPU's lambdaMax read
  // min(1, analysisAbove) (not past it), and a fetch brings the analysis.
  auto gpu = gpu::makeSweeper(test::testGpu());
  params.analysisAbove = lambdas.back() + 0.5f;
  ClusterSet cs = test::clustersOf(pr.mesh, WeightMode::MassOverClusterCount);
  std::vector<Vec3f> q = pr.p;
  gpu->sweepJacobi(cs, q, pr.pinned, params);
  EXPECT_TRUE(gpu->analysisPending());
  EXPECT_EQ(gpu->traffic().analysisSteps, 0u);
  EXPECT_EQ(gpu->traffic().downloadBytes, nv * 12u + nc * 16u + 4u);
  const float quiet = std::min(1.0f, params.analysisAbove);
  for (std::size_t c = 0; c < nc; ++c)
    if (cs.valid[c]) ASSERT_EQ(cs.lambdaMax[c], quiet) << "cluster " << c;
  gpu->fetchAnalysis(cs);
  EXPECT_FALSE(gpu->analysisPending());
  EXPECT_EQ(gpu->traffic().analysisSubmits, 1u);
  EXPECT_EQ(gpu->traffic().downloadBytes, nv * 12u + nc * 16u + 4u + nc * 13u * 4u);
  expectSameAnalysis(reference, cs);
}

}  // namespace
}  // namespace csmfrac
