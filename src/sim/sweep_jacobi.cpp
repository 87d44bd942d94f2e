// Jacobi sweep (thesis §6.1, eq. 6.1): the parallel form, and the one a GPU
// backend would run (the thesis's hybrid). Two phases per iteration: (1) every cluster fits the
// same positions; (2) every vertex gathers the goals R q + c (with a
// modulus, the compliant goals of sim/compliance.hpp) of the clusters
// it belongs to, in the order of their centre vertices, and takes their mean. Both phases
// write only their own index, so any thread count gives the same bits.
//
// Chebyshev acceleration (Wang 2015, "A Chebyshev semi-iterative approach
// for accelerating projective and position-based dynamics"): from iteration
// index kChebyshevDelay on (after that many plain ones), the mean goal x^ is
// pushed past the iterate before:
// x_k+1 = omega_k+1 (x^ - x_k-1) + x_k-1, with omega from the recurrence on
// the estimate rho of plain Jacobi's spectral radius. With a modulus, what
// is accelerated is a weighted Jacobi step: each cluster's correction is
// taken at 0.9 of its size (kJacobiRelaxation in sweeps.hpp says why).
// Plain Jacobi averages a vertex's 10 to 30 goals and so moves it a
// fraction of what one Gauss-Seidel projection does; at 100 iterations it
// leaves a cantilever sagging ten times as far (docs/fracture-quality.md).
#include <algorithm>

#include "core/simd4.hpp"
#include "sim/compliance.hpp"
#include "sim/shape_match.hpp"
#include "sim/sweeps.hpp"

namespace csmfrac {

namespace {

// Clusters [8 block, 8 block + 8): their rotations side by side (see
// rotation_batch.hpp), then the goals of every member in slot order
// (contiguous, so the gather reads one Vec3f per slot).
void fitBlock(ClusterSet& cs, int64_t block, const Vec3f* pos, const SweepParams& params, Vec3f* goal, bool held) {
  uint32_t ids[kRotationBatch] = {};
  const int count = validClustersOfBlock(cs, block, ids);
  ClusterFit fits[kRotationBatch];
  fitClusterBatch(cs, ids, count, pos, params.warmRotationIterations, params.coldRotationIterations, fits, held,
                  params.beta ? params.rotationMetric : nullptr);
  for (int i = 0; i < count; ++i) {
    const uint32_t c = ids[i];
    if (params.beta) {
      const MemberGoals goals(cs, fits[i], params.shape);
      for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) simd::store3(goal[s], goals(s));
      continue;
    }
    const simd::Cols r{simd::load3(fits[i].rotation.c0), simd::load3(fits[i].rotation.c1),
                       simd::load3(fits[i].rotation.c2)};
    const simd::f4 t = simd::load3(fits[i].centroid);
    const Vec3f* q = cs.memberRestOffset.data();
    for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) simd::store3(goal[s], simd::transform(r, q[s], t));
  }
}

// With compliance (sim/compliance.hpp), the corrections L ride in a ring
// beside the positions and take the same Chebyshev step, so x - x_start
// stays the sum of the vertex's L over its clusters and the fixed point is
// the compliant one (the Gauss-Seidel sweeps' too).
struct CompliantGather {
  const float* beta = nullptr;
  const float* gain = nullptr;  // 1 / h per slot (sim/compliance.hpp)
  float relaxation = 1.0f;      // the share of each correction taken (kJacobiRelaxation when accelerated)
  const uint32_t* slotCluster = nullptr;
  Vec3f* lambdas[3] = {nullptr, nullptr, nullptr};

  // Every cluster of the vertex at x proposes dx = -(x - g + b L) / (h + b),
  // b = beta m / w = beta n (a Jacobi member weighs m over its n clusters),
  // times the relaxation; the vertex moves by their mean, each slot's L by
  // its dx over n.
  simd::f4 step(simd::f4 x, const Vec3f* goal, const uint32_t* first, const uint32_t* end, int it, int ring,
                float omega) const {
    const Vec3f* lamIn = lambdas[it % ring];
    Vec3f* lamOut = lambdas[(it + 1) % ring];
    const Vec3f* lamOld = lambdas[(it + 2) % 3];
    const float count = float(end - first);
    const float share = 1.0f / count;
    simd::f4 sum = simd::splat(0.0f);
    for (const uint32_t* k = first; k != end; ++k) {
      const uint32_t s = *k;
      const float b = std::min(beta[slotCluster[s]] * count, kMaxBeta);
      const simd::f4 l = simd::load3(lamIn[s]);
      const float h = gain[s];
      const simd::f4 dx = ((x - simd::load3(goal[s])) + l * b) * (-h * relaxation / (1.0f + h * b));
      const simd::f4 next = l + dx * share;
      if (omega == 1.0f) {
        simd::store3(lamOut[s], next);
      } else {
        const simd::f4 old = simd::load3(lamOld[s]);
        simd::store3(lamOut[s], (next - old) * omega + old);
      }
      sum += dx;
    }
    return x + sum * share;
  }
};

CompliantGather compliantGather(const ClusterSet& cs, const SweepParams& params, JacobiScratch& scratch,
                                bool accelerated) {
  CompliantGather g;
  if (!params.beta) return g;
  scratch.lambdaNext.assign(cs.memberCount(), Vec3f{});
  scratch.lambdaBefore.assign(accelerated ? cs.memberCount() : 0, Vec3f{});
  g.beta = params.beta;
  g.gain = params.shapeGain;
  // Only a sweep that runs past its plain iterations is accelerated.
  g.relaxation = accelerated && params.iterations > kChebyshevDelay ? kJacobiRelaxation : 1.0f;
  g.slotCluster = cs.memberCluster.data();
  g.lambdas[0] = params.lambda;
  g.lambdas[1] = scratch.lambdaNext.data();
  g.lambdas[2] = scratch.lambdaBefore.data();
  return g;
}

}  // namespace

void chebyshevOmegas(float rho, int iterations, std::vector<float>& omega) {
  static_assert(kChebyshevDelay >= 1);
  omega.assign(std::size_t(std::max(0, iterations)), 1.0f);
  if (rho <= 0.0f) return;
  for (int it = kChebyshevDelay; it < iterations; ++it)
    omega[std::size_t(it)] = it == kChebyshevDelay ? 2.0f / (2.0f - rho * rho)
                                                   : 4.0f / (4.0f - rho * rho * omega[std::size_t(it - 1)]);
}

void sweepJacobi(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                 const SweepParams& params, JacobiScratch& scratch) {
  checkCompliance(params);
  const int64_t nc = int64_t(cs.size());
  const int64_t nv = int64_t(p.size());
  scratch.goal.resize(cs.memberCount());
  scratch.next.resize(p.size());
  const bool accelerated = params.chebyshevRho > 0.0f;
  if (accelerated) scratch.before.resize(p.size());
  chebyshevOmegas(params.chebyshevRho, params.iterations, scratch.omega);
  const float* omegas = scratch.omega.data();
  const Csr& slotRows = cs.vertexSlots;
  Vec3f* goal = scratch.goal.data();
  const uint8_t* pin = pinned.data();
  // Rotate between p, scratch.next and (accelerated) scratch.before inside
  // one parallel region: a region per phase would pay a thread fork/join
  // 2 * iterations times. Plain Jacobi ping-pongs between the first two.
  Vec3f* buffers[3] = {p.data(), scratch.next.data(), scratch.before.data()};
  const int ring = accelerated ? 3 : 2;
  const int iterations = params.iterations;
  const int64_t blocks = (nc + kRotationBatch - 1) / kRotationBatch;
  // A thread needs a few thousand clusters to outweigh the two barriers per
  // iteration (on cube494's 495 clusters, 2 threads were slower than 1);
  // the thread count never changes the result.
  const int threads = sweepThreads(params, nc, kJacobiClustersPerThread);
  const bool compliant = params.beta != nullptr;
  const CompliantGather lambdaRing = compliantGather(cs, params, scratch, accelerated);
  auto meanGoal = [&](const uint32_t* first, const uint32_t* end) {
    simd::f4 sum = simd::splat(0.0f);
    for (const uint32_t* k = first; k != end; ++k) sum += simd::load3(goal[*k]);
    return sum * (1.0f / float(end - first));
  };
  auto compliantStep = [&](int64_t v, int it, const uint32_t* first, const uint32_t* end) {
    return lambdaRing.step(simd::load3(buffers[it % ring][v]), goal, first, end, it, ring, omegas[it]);
  };
  // Vertex v's mean goal (pushed on from the iterate before when omega is
  // not 1). Its row holds valid clusters' slots only (buildClusters and
  // rebuildClustersAt keep it so), in centre-vertex order.
  auto gather = [&](int64_t v, int it) {
    const Vec3f* pos = buffers[it % ring];
    Vec3f* next = buffers[(it + 1) % ring];
    const uint32_t* first = slotRows.begin(std::size_t(v));
    const uint32_t* end = slotRows.end(std::size_t(v));
    if (pin[v] || first == end) {
      next[v] = pos[v];
      return;
    }
    const simd::f4 mean = compliant ? compliantStep(v, it, first, end) : meanGoal(first, end);
    if (omegas[it] == 1.0f) {
      simd::store3(next[v], mean);
    } else {
      const simd::f4 old = simd::load3(buffers[(it + 2) % 3][v]);
      simd::store3(next[v], (mean - old) * omegas[it] + old);
    }
  };
  if (threads == 1) {  // no parallel region: on a small mesh its constructs cost as much as the sweep
    for (int it = 0; it < iterations; ++it) {
      for (int64_t block = 0; block < blocks; ++block)
        fitBlock(cs, block, buffers[it % ring], params, goal, holdsRotation(compliant, it));
      for (int64_t v = 0; v < nv; ++v) gather(v, it);
    }
  } else {
#pragma omp parallel num_threads(threads)
    for (int it = 0; it < iterations; ++it) {
#pragma omp for schedule(static)
      for (int64_t block = 0; block < blocks; ++block)
        fitBlock(cs, block, buffers[it % ring], params, goal, holdsRotation(compliant, it));
      // (implicit barrier: every cluster is fitted before any vertex gathers)
#pragma omp for schedule(static)
      for (int64_t v = 0; v < nv; ++v) gather(v, it);
    }
  }
  // The result is in buffers[iterations % ring].
  const int resultAt = iterations % ring;
  if (resultAt == 1) p.swap(scratch.next);
  if (resultAt == 2) p.swap(scratch.before);
  if (params.analyze) analyzeClusters(cs, p, params);
}

}  // namespace csmfrac
