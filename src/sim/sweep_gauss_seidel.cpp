// Gauss-Seidel style sweep (thesis §4.2, Fig. 4.4): later clusters see the
// goals written by earlier ones, so a deformation travels across the object
// within one sweep and more sweeps make the object stiffer. Inherently
// sequential; it is the thesis's CPU method and our reference.
#include "sim/shape_match.hpp"
#include "sim/sweeps.hpp"

namespace csmfrac {

namespace {

// The sweeps proper, rigid or compliant (inlined into both clones below).
template <bool Compliant>
[[gnu::always_inline]] inline void gaussSeidelIterations(ClusterSet& cs, Vec3f* pos, const uint8_t* pin, const SweepParams& params) {
  // Clusters in the order of their centre vertices, which is the order
  // buildClusters makes them in; clusters rebuilt after a cut are appended
  // to the arrays but keep their centre's place in the sweep (the order
  // changes how a Gauss-Seidel sweep converges, so it must not depend on
  // which clusters were rebuilt when).
  const std::vector<uint32_t>& byVertex = cs.clusterOfVertex;
  const uint32_t count = byVertex.empty() ? uint32_t(cs.size()) : uint32_t(byVertex.size());
  for (int it = 0; it < params.iterations; ++it) {
    const bool held = holdsRotation(Compliant, it);
    for (uint32_t i = 0; i < count; ++i) {
      const uint32_t c = byVertex.empty() ? i : byVertex[i];
      if (c == kInvalidIndex || !cs.valid[c]) continue;
      const ClusterFit fit =
          fitCluster(cs, c, pos, params.warmRotationIterations, params.coldRotationIterations, held,
                     Compliant ? params.rotationMetric : nullptr);
      writeBack<Compliant>(cs, c, fit, pos, pin, params);
    }
  }
}

// The same over a list of clusters, in the list's order.
template <bool Compliant>
[[gnu::always_inline]] inline void listIterations(ClusterSet& cs, Vec3f* pos, const uint8_t* pin, const SweepParams& params,
                                                  std::span<const uint32_t> clusters) {
  for (int it = 0; it < params.iterations; ++it) {
    const bool held = holdsRotation(Compliant, it);
    for (uint32_t c : clusters) {
      if (!cs.valid[c]) continue;
      const ClusterFit fit = fitCluster(cs, c, pos, params.warmRotationIterations, params.coldRotationIterations, held,
                                        Compliant ? params.rotationMetric : nullptr);
      writeBack<Compliant>(cs, c, fit, pos, pin, params);
    }
  }
}

}  // namespace

__attribute__((target_clones("avx2", "default"))) void sweepGaussSeidel(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                      const SweepParams& params) {
  checkCompliance(params);
  if (params.beta)
    gaussSeidelIterations<true>(cs, p.data(), pinned.data(), params);
  else
    gaussSeidelIterations<false>(cs, p.data(), pinned.data(), params);
  if (params.analyze) analyzeClusters(cs, p, params);
}

__attribute__((target_clones("avx2", "default"))) void sweepGaussSeidelClusters(
    ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned, const SweepParams& params,
    std::span<const uint32_t> clusters) {
  checkCompliance(params);
  if (params.beta)
    listIterations<true>(cs, p.data(), pinned.data(), params, clusters);
  else
    listIterations<false>(cs, p.data(), pinned.data(), params, clusters);
  if (params.analyze) analyzeClusterList(cs, p, params, clusters);
}

}  // namespace csmfrac
