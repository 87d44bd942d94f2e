// Jacobi sweep (thesis §6.1, eq. 6.1): the parallel form, and the one a GPU
// backend would run (the thesis's hybrid). Two phases per iteration: (1) every cluster fits the
// same positions; (2) every vertex gathers the goals R q + c of the clusters
// it belongs to, in the order of their centre vertices, and takes their mean. Both phases
// write only their own index, so any thread count gives the same bits.
#include <algorithm>

#include "core/simd4.hpp"
#include "sim/shape_match.hpp"
#include "sim/sweeps.hpp"

namespace csmfrac {

void sweepJacobi(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                 const SweepParams& params, JacobiScratch& scratch) {
  const int64_t nc = int64_t(cs.size());
  const int64_t nv = int64_t(p.size());
  scratch.goal.resize(cs.memberCount());
  scratch.next.resize(p.size());
  const Vec3f* q = cs.memberRestOffset.data();
  const Csr& slotRows = cs.vertexSlots;
  const uint8_t* valid = cs.valid.data();
  Vec3f* goal = scratch.goal.data();
  const uint32_t* offsets = cs.offsets.data();
  const uint8_t* pin = pinned.data();
  // Ping-pong between p and scratch.next inside one parallel region: a
  // region per phase would pay a thread fork/join 2 * iterations times.
  Vec3f* buffers[2] = {p.data(), scratch.next.data()};
  const int iterations = params.iterations;
  const int64_t blocks = (nc + kRotationBatch - 1) / kRotationBatch;
  // A thread needs a few thousand clusters to outweigh the two barriers per
  // iteration (on cube494's 495 clusters, 2 threads were slower than 1);
  // the thread count never changes the result.
  const int64_t perThread = params.minClustersPerThread > 0 ? params.minClustersPerThread : kJacobiClustersPerThread;
  const int threads = int(std::max<int64_t>(1, std::min<int64_t>(params.threads, nc / perThread)));
  // Clusters [8 block, 8 block + 8): their rotations side by side (see
  // rotation_batch.hpp), then the goals of every member in slot order
  // (contiguous, so the gather reads one Vec3f per slot).
  auto fitBlock = [&](int64_t block, const Vec3f* pos, bool last) {
    uint32_t ids[kRotationBatch];
    int count = 0;
    const int64_t end = std::min(nc, (block + 1) * kRotationBatch);
    for (int64_t c = block * kRotationBatch; c < end; ++c)
      if (valid[c]) ids[count++] = uint32_t(c);
    ClusterFit fits[kRotationBatch];
    fitClusterBatch(cs, ids, count, pos, params.warmRotationIterations, params.coldRotationIterations, fits);
    for (int i = 0; i < count; ++i) {
      const uint32_t c = ids[i];
      if (last) analyzeStretch(cs, c, fits[i]);
      const simd::Cols r{simd::load3(fits[i].rotation.c0), simd::load3(fits[i].rotation.c1),
                         simd::load3(fits[i].rotation.c2)};
      const simd::f4 t = simd::load3(fits[i].centroid);
      for (uint32_t s = offsets[c]; s < offsets[c + 1]; ++s) simd::store3(goal[s], simd::transform(r, q[s], t));
    }
  };
  // Vertex v's mean goal. Its row holds valid clusters' slots only
  // (buildClusters and rebuildClustersAt keep it so), in centre-vertex order.
  auto gather = [&](int64_t v, const Vec3f* pos, Vec3f* next) {
    const uint32_t* first = slotRows.begin(std::size_t(v));
    const uint32_t* end = slotRows.end(std::size_t(v));
    if (pin[v] || first == end) {
      next[v] = pos[v];
      return;
    }
    simd::f4 sum = simd::splat(0.0f);
    for (const uint32_t* k = first; k != end; ++k) sum += simd::load3(goal[*k]);
    simd::store3(next[v], sum * (1.0f / float(end - first)));
  };
  if (threads == 1) {  // no parallel region: on a small mesh its constructs cost as much as the sweep
    for (int it = 0; it < iterations; ++it) {
      const bool last = params.analyze && it + 1 == iterations;
      const Vec3f* pos = buffers[it & 1];
      Vec3f* next = buffers[(it + 1) & 1];
      for (int64_t block = 0; block < blocks; ++block) fitBlock(block, pos, last);
      for (int64_t v = 0; v < nv; ++v) gather(v, pos, next);
    }
  } else {
#pragma omp parallel num_threads(threads)
    for (int it = 0; it < iterations; ++it) {
      const bool last = params.analyze && it + 1 == iterations;
      const Vec3f* pos = buffers[it & 1];
      Vec3f* next = buffers[(it + 1) & 1];
#pragma omp for schedule(static)
      for (int64_t block = 0; block < blocks; ++block) fitBlock(block, pos, last);
      // (implicit barrier: every cluster is fitted before any vertex gathers)
#pragma omp for schedule(static)
      for (int64_t v = 0; v < nv; ++v) gather(v, pos, next);
    }
  }
  if (iterations % 2 == 1) p.swap(scratch.next);
}

}  // namespace csmfrac
