// Jacobi sweep (thesis §6.1, eq. 6.1): the parallel form, and the one the
// GPU backend mirrors. Two phases per iteration: (1) every cluster fits the
// same positions; (2) every vertex gathers the goals R q + c of the clusters
// it belongs to, in ascending slot order, and takes their mean. Both phases
// write only their own index, so any thread count gives the same bits.
#include "sim/shape_match.hpp"
#include "sim/sweeps.hpp"

namespace csmfrac {

void sweepJacobi(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                 const SweepParams& params, JacobiScratch& scratch) {
  const int64_t nc = int64_t(cs.size());
  const int64_t nv = int64_t(p.size());
  scratch.rotation.resize(cs.size());
  scratch.centroid.resize(cs.size());
  scratch.next.resize(p.size());
  const uint32_t* slotCluster = cs.memberCluster.data();
  const Vec3f* q = cs.memberRestOffset.data();
  const uint32_t* slotOffsets = cs.vertexSlots.offsets.data();
  const uint32_t* slots = cs.vertexSlots.items.data();
  const uint8_t* valid = cs.valid.data();

  const Mat3f* rot = scratch.rotation.data();
  const Vec3f* cen = scratch.centroid.data();
  const uint8_t* pin = pinned.data();
  // Ping-pong between p and scratch.next inside one parallel region: a
  // region per phase would pay a thread fork/join 2 * iterations times.
  Vec3f* buffers[2] = {p.data(), scratch.next.data()};
  const int iterations = params.iterations;
#pragma omp parallel num_threads(params.threads)
  for (int it = 0; it < iterations; ++it) {
    const bool last = params.analyze && it + 1 == iterations;
    const Vec3f* pos = buffers[it & 1];
    Vec3f* next = buffers[(it + 1) & 1];
#pragma omp for schedule(static)
    for (int64_t c = 0; c < nc; ++c) {
      if (!valid[c]) continue;
      ClusterFit fit = fitCluster(cs, uint32_t(c), pos, params.warmRotationIterations, params.coldRotationIterations);
      if (last) analyzeStretch(cs, uint32_t(c), fit);
      scratch.rotation[c] = fit.rotation;
      scratch.centroid[c] = fit.centroid;
    }
    // (implicit barrier: every cluster is fitted before any vertex gathers)
#pragma omp for schedule(static)
    for (int64_t v = 0; v < nv; ++v) {
      Vec3f sum{};
      uint32_t count = 0;
      if (!pin[v]) {
        for (uint32_t k = slotOffsets[v]; k < slotOffsets[v + 1]; ++k) {
          uint32_t s = slots[k];
          uint32_t c = slotCluster[s];
          if (!valid[c]) continue;
          sum += rot[c] * q[s] + cen[c];
          ++count;
        }
      }
      next[v] = count > 0 ? sum * (1.0f / float(count)) : pos[v];
    }
  }
  if (iterations % 2 == 1) p.swap(scratch.next);
}

}  // namespace csmfrac
