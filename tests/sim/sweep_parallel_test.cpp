// The parallel sweeps split work between threads and batch eight rotations
// at a time; neither may change a bit. Tested on the sweeps themselves with
// a thread for every cluster (the sweeps' own thresholds would keep a test
// mesh on one thread), and the coloured sweep against a plain loop over its
// colour order, one cluster after another with the scalar kernel.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <set>
#include <vector>

#include "sim/shape_match.hpp"
#include "sim/sweeps.hpp"
#include "sim/sweep_problem.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

using Problem = test::SweepProblem;
Problem makeProblem() { return test::makeSweepProblem(); }

SweepParams paramsFor(int threads) {
  SweepParams params;
  params.iterations = 6;
  params.threads = threads;
  params.minClustersPerThread = 1;
  return params;
}

bool sameBits(const std::vector<Vec3f>& a, const std::vector<Vec3f>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3f)) == 0;
}

double largestMove(const std::vector<Vec3f>& a, const std::vector<Vec3f>& b) {
  double most = 0.0;
  for (std::size_t v = 0; v < a.size(); ++v) most = std::max(most, double(norm(a[v] - b[v])));
  return most;
}

TEST(SimSweepParallel, JacobiSameBitsOnOneAndTwoThreads) {
  const Problem pr = makeProblem();
  ClusterSet one = test::clustersOf(pr.mesh, WeightMode::MassOverClusterCount), two = one;
  std::vector<Vec3f> p1 = pr.p, p2 = pr.p;
  JacobiScratch s1, s2;
  sweepJacobi(one, p1, pr.pinned, paramsFor(1), s1);
  sweepJacobi(two, p2, pr.pinned, paramsFor(2), s2);
  EXPECT_TRUE(sameBits(p1, p2));
  EXPECT_EQ(std::memcmp(one.lambdaMax.data(), two.lambdaMax.data(), one.size() * sizeof(float)), 0);
  EXPECT_GT(largestMove(p1, pr.p), 0.05);  // the sweep did move the vertices
}

// The accelerated sweep too, for iteration counts that end on each of its
// three buffers; and it moves the vertices differently from plain Jacobi
// once the acceleration starts (kChebyshevDelay), not before.
TEST(SimSweepParallel, ChebyshevJacobiSameBitsOnOneAndTwoThreads) {
  const Problem pr = makeProblem();
  for (int iterations : {kChebyshevDelay, kChebyshevDelay + 2, kChebyshevDelay + 3, kChebyshevDelay + 4}) {
    ClusterSet plain = test::clustersOf(pr.mesh, WeightMode::MassOverClusterCount), one = plain, two = plain;
    std::vector<Vec3f> p0 = pr.p, p1 = pr.p, p2 = pr.p;
    SweepParams params = paramsFor(1);
    params.iterations = iterations;
    JacobiScratch s0, s1, s2;
    sweepJacobi(plain, p0, pr.pinned, params, s0);
    params.chebyshevRho = 0.999f;
    sweepJacobi(one, p1, pr.pinned, params, s1);
    params.threads = 2;
    sweepJacobi(two, p2, pr.pinned, params, s2);
    EXPECT_TRUE(sameBits(p1, p2)) << iterations << " iterations";
    EXPECT_EQ(std::memcmp(one.lambdaMax.data(), two.lambdaMax.data(), one.size() * sizeof(float)), 0);
    if (iterations == kChebyshevDelay) {
      EXPECT_TRUE(sameBits(p0, p1)) << "accelerated before iteration " << kChebyshevDelay;
    } else {
      EXPECT_GT(largestMove(p0, p1), 1e-4) << iterations << " iterations";
    }
    for (std::size_t v = 0; v < p1.size(); ++v) {
      if (!pr.pinned[v]) continue;
      ASSERT_EQ(p1[v], pr.p[v]) << "held vertex " << v << " moved";
    }
  }
}

// The Gauss-Seidel sweeps measure the stretch on their result, not on the
// half-updated positions of their last sweep (analyzeClusters): against a
// plain loop that analyses each cluster as its last sweep fits it, the
// result's stretch is the fit to the final positions, and it differs from
// the last sweep's reading on this twisted, stretched box.
TEST(SimSweepParallel, GaussSeidelAnalysisIsOfTheResult) {
  const Problem pr = makeProblem();
  const SweepParams params = paramsFor(1);
  ClusterSet cs = test::clustersOf(pr.mesh, WeightMode::Mass);
  std::vector<Vec3f> p = pr.p;
  sweepGaussSeidel(cs, p, pr.pinned, params);

  ClusterSet lastSweep = test::clustersOf(pr.mesh, WeightMode::Mass);  // fresh: index order is the sweep's
  std::vector<Vec3f> q = pr.p;
  for (int it = 0; it < params.iterations; ++it)
    for (uint32_t c = 0; c < lastSweep.size(); ++c) {
      if (!lastSweep.valid[c]) continue;
      ClusterFit fit = fitCluster(lastSweep, c, q.data(), params.warmRotationIterations, params.coldRotationIterations);
      if (it + 1 == params.iterations) analyzeStretch(lastSweep, c, fit);
      writeGoals(lastSweep, c, fit, q.data(), pr.pinned.data());
    }
  ASSERT_TRUE(sameBits(p, q));  // the same sweeps
  ClusterSet result = lastSweep;
  analyzeClusters(result, q, params);
  EXPECT_EQ(std::memcmp(cs.lambdaMax.data(), result.lambdaMax.data(), cs.size() * sizeof(float)), 0);
  double largest = 0.0;
  for (uint32_t c = 0; c < cs.size(); ++c)
    if (cs.valid[c]) largest = std::max(largest, double(std::abs(lastSweep.lambdaMax[c] - cs.lambdaMax[c])));
  test::measured("largest last-sweep minus result stretch", largest);
  EXPECT_GT(largest, 1e-3);
  ClusterSet two = lastSweep;
  analyzeClusters(two, q, paramsFor(2));
  EXPECT_EQ(std::memcmp(two.lambdaMax.data(), result.lambdaMax.data(), cs.size() * sizeof(float)), 0);
}

// The Jacobi sweep, plain and accelerated, measures the stretch on its
// result as well: its analysis is analyzeClusters of the positions it ends
// with, bit for bit, on any thread count (with the acceleration the result
// lies past the configuration the last iteration's fits read).
TEST(SimSweepParallel, JacobiAnalysisIsOfTheResult) {
  const Problem pr = makeProblem();
  for (float rho : {0.0f, 0.999f}) {
    SCOPED_TRACE(rho);
    SweepParams params = paramsFor(2);
    params.iterations = 14;  // past the plain iterations the acceleration waits for
    params.chebyshevRho = rho;
    ClusterSet cs = test::clustersOf(pr.mesh, WeightMode::MassOverClusterCount);
    ClusterSet warm = cs;
    std::vector<Vec3f> p = pr.p;
    JacobiScratch scratch;
    sweepJacobi(cs, p, pr.pinned, params, scratch);
    // The same sweeps without their analysis, then the analysis on one thread.
    SweepParams noAnalysis = params;
    noAnalysis.analyze = false;
    std::vector<Vec3f> q = pr.p;
    JacobiScratch other;
    sweepJacobi(warm, q, pr.pinned, noAnalysis, other);
    ASSERT_TRUE(sameBits(p, q));
    analyzeClusters(warm, q, paramsFor(1));
    EXPECT_EQ(std::memcmp(cs.lambdaMax.data(), warm.lambdaMax.data(), cs.size() * sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(cs.crackNormalRest.data(), warm.crackNormalRest.data(), cs.size() * sizeof(Vec3f)), 0);
    double largest = 0.0;
    for (uint32_t c = 0; c < cs.size(); ++c) largest = std::max(largest, double(cs.lambdaMax[c]));
    EXPECT_GT(largest, 1.01);  // the box is stretched: the comparison is not of rest shapes
  }
}

// Every valid cluster placed exactly once, and no two of one colour sharing
// a vertex.
void expectProperColoring(const ClusterColoring& k, const ClusterSet& cs) {
  std::vector<int> placed(cs.size(), 0);
  for (const std::vector<uint32_t>& group : k.groups) {
    std::set<uint32_t> seen;
    for (uint32_t c : group) {
      ++placed[c];
      ASSERT_TRUE(cs.valid[c]) << "cluster " << c;
      for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s)
        ASSERT_TRUE(seen.insert(cs.memberVertex[s]).second) << "vertex " << cs.memberVertex[s] << " twice in a colour";
    }
  }
  for (uint32_t c : k.overflow) ++placed[c];
  for (std::size_t c = 0; c < cs.size(); ++c) ASSERT_EQ(placed[c], cs.valid[c] ? 1 : 0) << "cluster " << c;
}

int colorsUsed(const ClusterColoring& k) {
  int used = 0;
  for (const std::vector<uint32_t>& group : k.groups) used += group.empty() ? 0 : 1;
  return used;
}

TEST(SimSweepParallel, ColoringIsProperAndFollowsRebuiltClusters) {
  const Problem pr = makeProblem();
  ClusterSet cs = test::clustersOf(pr.mesh, WeightMode::Mass);
  ClusterColoring k;
  updateColoring(k, cs, pr.mesh.vertexCount());
  expectProperColoring(k, cs);
  test::measured("colours", colorsUsed(k));
  EXPECT_GE(colorsUsed(k), 8);  // a grid cluster meets dozens of others
  EXPECT_LE(colorsUsed(k), 40);
  EXPECT_TRUE(k.overflow.empty());

  // Rebuild the clusters of a band of vertices (as a cut does): they leave
  // their colours and come back, appended, with colours of their own.
  std::vector<uint32_t> centers;
  for (uint32_t v = 0; v < pr.mesh.vertexCount(); ++v)
    if (std::abs(pr.mesh.restPos[v].x - 1.0f) < 0.3f) centers.push_back(v);
  const std::size_t before = cs.size();
  rebuildClustersAt(cs, pr.mesh, buildVertexTets(pr.mesh), centers, WeightMode::Mass);
  ASSERT_EQ(cs.size(), before + centers.size());
  updateColoring(k, cs, pr.mesh.vertexCount());
  expectProperColoring(k, cs);
  EXPECT_LE(colorsUsed(k), 40);

  // The colouring after the rebuild still splits between threads without
  // changing a bit (clusters sharing a vertex in one colour would race).
  {
    ClusterSet one = cs, two = cs;
    ClusterColoring k1 = k, k2 = k;
    std::vector<Vec3f> p1 = pr.p, p2 = pr.p;
    sweepColoredGaussSeidel(one, p1, pr.pinned, paramsFor(1), k1);
    sweepColoredGaussSeidel(two, p2, pr.pinned, paramsFor(2), k2);
    EXPECT_TRUE(sameBits(p1, p2));
    EXPECT_GT(largestMove(p1, pr.p), 0.05);
  }

  // A set from buildClusters is coloured afresh.
  cs = test::clustersOf(pr.mesh, WeightMode::Mass);
  updateColoring(k, cs, pr.mesh.vertexCount());
  expectProperColoring(k, cs);
}

TEST(SimSweepParallel, ColoredGaussSeidelIsItsColourOrderOneByOne) {
  const Problem pr = makeProblem();
  ClusterSet reference = test::clustersOf(pr.mesh, WeightMode::Mass);
  ClusterColoring order;
  updateColoring(order, reference, pr.mesh.vertexCount());

  // The plain loop: scalar fits, one cluster after another, in colour
  // order; then every cluster's analysis on the result, one by one.
  std::vector<Vec3f> expected = pr.p;
  const SweepParams params = paramsFor(1);
  for (int it = 0; it < params.iterations; ++it) {
    auto one = [&](uint32_t c) {
      ClusterFit fit = fitCluster(reference, c, expected.data(), params.warmRotationIterations,
                                  params.coldRotationIterations);
      writeGoals(reference, c, fit, expected.data(), pr.pinned.data());
    };
    for (const std::vector<uint32_t>& group : order.groups)
      for (uint32_t c : group) one(c);
    for (uint32_t c : order.overflow) one(c);
  }
  for (uint32_t c = 0; c < reference.size(); ++c) {
    if (!reference.valid[c]) continue;
    const ClusterFit fit =
        fitCluster(reference, c, expected.data(), params.warmRotationIterations, params.coldRotationIterations);
    analyzeStretch(reference, c, fit);
  }
  EXPECT_GT(largestMove(expected, pr.p), 0.05);

  for (int threads : {1, 2}) {
    ClusterSet cs = test::clustersOf(pr.mesh, WeightMode::Mass);
    ClusterColoring k;
    std::vector<Vec3f> p = pr.p;
    sweepColoredGaussSeidel(cs, p, pr.pinned, paramsFor(threads), k);
    EXPECT_TRUE(sameBits(p, expected)) << threads << " threads";
    EXPECT_EQ(std::memcmp(cs.lambdaMax.data(), reference.lambdaMax.data(), cs.size() * sizeof(float)), 0)
        << threads << " threads";
    EXPECT_EQ(std::memcmp(cs.rotation.data(), reference.rotation.data(), cs.size() * sizeof(RestQuat)), 0)
        << threads << " threads";
  }
}

}  // namespace
}  // namespace csmfrac
