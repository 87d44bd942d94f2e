// The GPU's stretch analysis comes back only where a step reads it
// (docs/gpu.md, "One step"): fit.comp counts the valid clusters whose
// lambdaMax passes SweepParams::analysisAbove, and a step with none brings
// back that count alone (4 bytes); the first step with some brings the whole
// analysis back before it ends, and the steps after it the rows fracture
// reads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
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

// The rows fracture reads (src/gpu/vulkan_analysis.cpp): the valid clusters
// past `above`, the clusters centred at their members, and `wanted`.
std::set<uint32_t> rowsRead(const ClusterSet& cs, float above, const std::vector<uint32_t>& wanted) {
  std::set<uint32_t> rows(wanted.begin(), wanted.end());
  for (uint32_t c = 0; c < cs.size(); ++c) {
    if (!cs.valid[c] || !(cs.lambdaMax[c] > above)) continue;
    rows.insert(c);
    for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) rows.insert(cs.clusterOfVertex[cs.memberVertex[s]]);
  }
  return rows;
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

// A step after one with a cluster past the threshold brings back, in its
// own submit, every lambdaMax and the rows the last step read and the ring
// round them: the rows fracture reads come back, the others wait on the
// GPU, and a fetch of those leaves the rows the CPU analysed itself.
// The CPU's side of a test of the GPU's rows: the problem, 13 Jacobi
// iterations with the analysis left to its rows on the GPU, and the CPU's
// clusters after each step.
struct CpuSide {
  test::SweepProblem pr = test::makeSweepProblem();
  SweepParams params;
  ClusterSet cs = test::clustersOf(pr.mesh, WeightMode::MassOverClusterCount);
  JacobiScratch scratch;
  CpuSide() {
    params.iterations = 13;
    params.fullAnalysis = false;
  }
  void step(const std::vector<Vec3f>& start) {
    std::vector<Vec3f> p = start;
    sweepJacobi(cs, p, pr.pinned, params, scratch);
  }
};

TEST(GpuAnalysis, AStepAfterOnePastBringsBackEveryLambdaMaxAndOnlyTheRowsFractureReads) {
  if (!gpuBackendBuilt()) GTEST_SKIP() << "this build has no Vulkan backend";
  // Two steps on the CPU from the same start, as the GPU takes them (the
  // second one warm).
  CpuSide cpu;
  cpu.step(cpu.pr.p);
  const ClusterSet first = cpu.cs;
  cpu.step(cpu.pr.p);
  // The threshold in the widest gap of the upper half of lambdaMax in both
  // steps, so that rounding moves no cluster across it.
  std::vector<float> lambdas;
  for (std::size_t c = 0; c < cpu.cs.size(); ++c)
    if (cpu.cs.valid[c]) lambdas.push_back(cpu.cs.lambdaMax[c]), lambdas.push_back(first.lambdaMax[c]);
  std::sort(lambdas.begin(), lambdas.end());
  std::size_t gap = lambdas.size() / 2;
  for (std::size_t i = gap; i + 2 < lambdas.size(); ++i)
    if (lambdas[i + 1] - lambdas[i] > lambdas[gap + 1] - lambdas[gap]) gap = i;
  ASSERT_GT(lambdas[gap + 1] - lambdas[gap], 1e-4f);
  cpu.params.analysisAbove = 0.5f * (lambdas[gap] + lambdas[gap + 1]);
  // A crack front's cluster, not past it: its row comes whatever the count.
  uint32_t front = 0;
  for (uint32_t c = 0; c < cpu.cs.size(); ++c)
    if (cpu.cs.valid[c] && cpu.cs.lambdaMax[c] < cpu.cs.lambdaMax[front]) front = c;
  const std::vector<uint32_t> wanted{front};
  cpu.params.wantedRows = wanted;
  const std::set<uint32_t> read = rowsRead(cpu.cs, cpu.params.analysisAbove, wanted);
  std::set<uint32_t> guess;  // the first step's rows and their ring
  for (uint32_t c : rowsRead(first, cpu.params.analysisAbove, wanted)) {
    guess.insert(c);
    for (uint32_t s = first.offsets[c]; s < first.offsets[c + 1]; ++s)
      guess.insert(first.clusterOfVertex[first.memberVertex[s]]);
  }
  ASSERT_TRUE(std::includes(guess.begin(), guess.end(), read.begin(), read.end()));
  ASSERT_LT(guess.size(), cpu.cs.validCount()) << "some rows must stay on the GPU";
  uint32_t kept = 0;  // a row that stays there
  while (guess.count(kept) || !cpu.cs.valid[kept]) ++kept;

  auto gpu = gpu::makeSweeper(test::testGpu());
  ClusterSet cs = test::clustersOf(cpu.pr.mesh, WeightMode::MassOverClusterCount);
  std::vector<Vec3f> q = cpu.pr.p;
  gpu->sweepJacobi(cs, q, cpu.pr.pinned, cpu.params);  // the first step past: all of it, in one more submit
  EXPECT_EQ(gpu->traffic().analysisSubmits, 1u);
  const uint64_t before = gpu->traffic().downloadBytes;
  q = cpu.pr.p;
  gpu->sweepJacobi(cs, q, cpu.pr.pinned, cpu.params);
  const std::size_t nc = cs.size(), nv = cpu.pr.p.size();
  EXPECT_EQ(gpu->traffic().submits, 3u);
  EXPECT_EQ(gpu->traffic().analysisSubmits, 1u);
  EXPECT_EQ(gpu->traffic().downloadBytes - before, nv * 12u + nc * 16u + 4u + nc * 4u + guess.size() * 12u * 4u);
  EXPECT_TRUE(gpu->analysisPending());
  double lambda = 0.0, normal = 0.0, centroid = 0.0;
  for (std::size_t c = 0; c < nc; ++c)
    if (cs.valid[c]) lambda = std::max(lambda, double(std::abs(cs.lambdaMax[c] - cpu.cs.lambdaMax[c])));
  for (uint32_t c : read) {
    normal = std::max(normal, 1.0 - std::abs(double(dot(cs.crackNormalRest[c], cpu.cs.crackNormalRest[c]))));
    centroid = std::max(centroid, double(norm(cs.centroid[c] - cpu.cs.centroid[c])));
  }
  EXPECT_LT(lambda, 2e-5);
  EXPECT_LT(normal, 1e-3);
  EXPECT_LT(centroid, 2e-5);
  // The CPU analysed `kept` itself since (the contact solve's rows): the
  // fetch of the rest leaves it.
  const Vec3f mine{9.0f, 9.0f, 9.0f};
  cs.centroid[kept] = mine;
  const std::vector<uint32_t> keep{kept};
  gpu->keepRows(keep);
  gpu->fetchAnalysis(cs);
  EXPECT_FALSE(gpu->analysisPending());
  EXPECT_EQ(gpu->traffic().analysisSubmits, 2u);
  EXPECT_EQ(cs.centroid[kept].x, mine.x);
  cs.centroid[kept] = cpu.cs.centroid[kept];
  expectSameAnalysis(cpu.cs, cs);
}

// Rows the guess missed come in one more submit of the step (here the
// threshold falls between the steps, so more clusters are past in the
// second); and a step with none past brings back the wanted rows alone,
// each with its lambdaMax, the others reading min(1, analysisAbove).
TEST(GpuAnalysis, RowsTheGuessMissedComeInOneMoreSubmitAndAQuietStepBringsTheWantedRows) {
  if (!gpuBackendBuilt()) GTEST_SKIP() << "this build has no Vulkan backend";
  CpuSide cpu;
  cpu.step(cpu.pr.p);
  std::vector<float> lambdas;
  for (std::size_t c = 0; c < cpu.cs.size(); ++c)
    if (cpu.cs.valid[c]) lambdas.push_back(cpu.cs.lambdaMax[c]);
  std::sort(lambdas.begin(), lambdas.end());
  const std::size_t nc = cpu.cs.size(), nv = cpu.pr.p.size();
  auto gpu = gpu::makeSweeper(test::testGpu());
  ClusterSet cs = test::clustersOf(cpu.pr.mesh, WeightMode::MassOverClusterCount);
  std::vector<Vec3f> q = cpu.pr.p;
  // Thresholds between two lambdaMax at least 1e-4 apart, so that rounding
  // moves no cluster across them.
  auto between = [](const std::vector<float>& sorted, std::size_t i) {
    while (i + 2 < sorted.size() && sorted[i + 1] - sorted[i] < 1e-4f) ++i;
    EXPECT_GE(sorted[i + 1] - sorted[i], 1e-4f);
    return 0.5f * (sorted[i] + sorted[i + 1]);
  };
  cpu.params.analysisAbove = between(lambdas, lambdas.size() - 4);  // a few past
  gpu->sweepJacobi(cs, q, cpu.pr.pinned, cpu.params);
  ASSERT_EQ(gpu->traffic().analysisSubmits, 1u);  // the first step past: all of it
  // The second step from a start pulled 5% further along x, so that its
  // rows differ from the first's (which the CPU holds).
  std::vector<Vec3f> further = cpu.pr.p;
  for (Vec3f& x : further) x.x *= 1.05f;
  cpu.step(further);
  std::vector<float> second;  // the second step's, which the threshold is applied to
  for (std::size_t c = 0; c < cpu.cs.size(); ++c)
    if (cpu.cs.valid[c]) second.push_back(cpu.cs.lambdaMax[c]);
  std::sort(second.begin(), second.end());
  cpu.params.analysisAbove = between(second, second.size() / 4);  // about three quarters past
  const std::set<uint32_t> read = rowsRead(cpu.cs, cpu.params.analysisAbove, {});
  ASSERT_GT(read.size(), 20u);
  const uint64_t before = gpu->traffic().downloadBytes;
  q = further;
  gpu->sweepJacobi(cs, q, cpu.pr.pinned, cpu.params);
  EXPECT_EQ(gpu->traffic().analysisSubmits, 2u);
  EXPECT_EQ(gpu->traffic().submits, 4u);
  const uint64_t rows = (gpu->traffic().downloadBytes - before - (nv * 12u + nc * 16u + 4u + nc * 4u)) / 48u;
  EXPECT_EQ(gpu->traffic().downloadBytes - before, nv * 12u + nc * 16u + 4u + nc * 4u + rows * 48u);
  EXPECT_GE(rows, read.size()) << "the guessed and the missing rows together";
  EXPECT_LT(rows, nc) << "not all of them";
  double normal = 0.0, centroid = 0.0;
  for (uint32_t c : read) {
    normal = std::max(normal, 1.0 - std::abs(double(dot(cs.crackNormalRest[c], cpu.cs.crackNormalRest[c]))));
    centroid = std::max(centroid, double(norm(cs.centroid[c] - cpu.cs.centroid[c])));
  }
  EXPECT_LT(normal, 1e-3);
  EXPECT_LT(centroid, 2e-5);

  // A quiet step after a quiet one: the wanted rows alone.
  cpu.params.analysisAbove = lambdas.back() + 0.5f;
  q = cpu.pr.p;
  gpu->sweepJacobi(cs, q, cpu.pr.pinned, cpu.params);  // quiet, after one past: every lambdaMax still came
  cpu.step(cpu.pr.p);
  cpu.step(cpu.pr.p);
  const std::vector<uint32_t> wanted{3, 4, 9};
  cpu.params.wantedRows = wanted;
  const uint64_t quietBefore = gpu->traffic().downloadBytes;
  q = cpu.pr.p;
  gpu->sweepJacobi(cs, q, cpu.pr.pinned, cpu.params);
  EXPECT_EQ(gpu->traffic().downloadBytes - quietBefore, nv * 12u + nc * 16u + 4u + wanted.size() * (4u + 48u));
  const float quiet = std::min(1.0f, cpu.params.analysisAbove);
  for (uint32_t c = 0; c < nc; ++c) {
    if (!cs.valid[c]) continue;
    if (std::find(wanted.begin(), wanted.end(), c) == wanted.end()) {
      ASSERT_EQ(cs.lambdaMax[c], quiet) << "cluster " << c;
      continue;
    }
    EXPECT_NEAR(cs.lambdaMax[c], cpu.cs.lambdaMax[c], 2e-5) << "cluster " << c;
    EXPECT_LT(norm(cs.centroid[c] - cpu.cs.centroid[c]), 2e-5) << "cluster " << c;
  }
}

}  // namespace
}  // namespace csmfrac
