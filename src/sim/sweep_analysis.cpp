// The stretch analysis of every sweep, on its result (see
// sweeps.hpp): every valid cluster fitted once more to the final working
// positions, eight rotations side by side, each block writing only its own
// clusters, so the thread count never changes a bit.
#include "sim/shape_match.hpp"
#include "sim/sweeps.hpp"

namespace csmfrac {

void analyzeClusters(ClusterSet& cs, const std::vector<Vec3f>& p, const SweepParams& params) {
  const int64_t nc = int64_t(cs.size());
  const int64_t blocks = (nc + kRotationBatch - 1) / kRotationBatch;
  const int threads = sweepThreads(params, nc, kJacobiClustersPerThread);
  auto block = [&](int64_t b) {
    uint32_t ids[kRotationBatch] = {};
    const int count = validClustersOfBlock(cs, b, ids);
    ClusterFit fits[kRotationBatch];
    fitClusterBatch(cs, ids, count, p.data(), params.warmRotationIterations, params.coldRotationIterations, fits,
                    false, params.beta ? params.rotationMetric : nullptr);
    for (int i = 0; i < count; ++i) analyzeStretch(cs, ids[i], fits[i]);
  };
  if (threads == 1) {
    for (int64_t b = 0; b < blocks; ++b) block(b);
    return;
  }
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int64_t b = 0; b < blocks; ++b) block(b);
}

void analyzeClusterList(ClusterSet& cs, const std::vector<Vec3f>& p, const SweepParams& params,
                        std::span<const uint32_t> clusters) {
  uint32_t ids[kRotationBatch] = {};
  ClusterFit fits[kRotationBatch];
  for (std::size_t at = 0; at < clusters.size();) {
    int count = 0;
    for (; at < clusters.size() && count < kRotationBatch; ++at)
      if (cs.valid[clusters[at]]) ids[count++] = clusters[at];
    fitClusterBatch(cs, ids, count, p.data(), params.warmRotationIterations, params.coldRotationIterations, fits,
                    false, params.beta ? params.rotationMetric : nullptr);
    for (int i = 0; i < count; ++i) analyzeStretch(cs, ids[i], fits[i]);
  }
}

}  // namespace csmfrac
