// Coloured Gauss-Seidel sweep (an option; see sweeps.hpp). Clusters of one
// colour share no vertex, so fitting them side by side and writing their
// goals in any order gives the same bits as one after another: the sweep
// batches eight rotations at a time and splits a colour between threads.
#include <algorithm>
#include <bit>

#include "sim/shape_match.hpp"
#include "sim/sweeps.hpp"

namespace csmfrac {

namespace {

void setColorBits(ClusterColoring& k, const ClusterSet& cs, uint32_t c, uint64_t bit, bool on) {
  for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) {
    uint64_t& used = k.usedAt[cs.memberVertex[s]];
    used = on ? (used | bit) : (used & ~bit);
  }
}

}  // namespace

void updateColoring(ClusterColoring& k, const ClusterSet& cs, std::size_t vertexCount) {
  if (k.buildId != cs.buildId) {
    k = ClusterColoring{};
    k.buildId = cs.buildId;
  }
  k.groups.resize(ClusterColoring::kColors);
  k.usedAt.resize(vertexCount, 0);  // vertices added by cuts hold no colour yet
  if (cs.invalidCount != k.invalidSeen) {
    // Invalidated clusters leave their groups and free their colour at their
    // members (of one colour, only one cluster holds a given vertex).
    for (int color = 0; color < ClusterColoring::kColors; ++color) {
      std::vector<uint32_t>& group = k.groups[std::size_t(color)];
      std::erase_if(group, [&](uint32_t c) {
        if (cs.valid[c]) return false;
        setColorBits(k, cs, c, uint64_t(1) << color, false);
        return true;
      });
    }
    std::erase_if(k.overflow, [&](uint32_t c) { return !cs.valid[c]; });
    k.invalidSeen = cs.invalidCount;
  }
  for (std::size_t c = k.colored; c < cs.size(); ++c) {
    if (!cs.valid[c]) continue;
    uint64_t used = 0;
    for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) used |= k.usedAt[cs.memberVertex[s]];
    if (used == ~uint64_t(0)) {
      k.overflow.push_back(uint32_t(c));
      continue;
    }
    const int color = std::countr_one(used);
    k.groups[std::size_t(color)].push_back(uint32_t(c));
    setColorBits(k, cs, uint32_t(c), uint64_t(1) << color, true);
  }
  k.colored = cs.size();
}

__attribute__((target_clones("avx2", "default"))) void sweepColoredGaussSeidel(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                             const SweepParams& params, ClusterColoring& coloring) {
  checkCompliance(params);
  updateColoring(coloring, cs, p.size());
  Vec3f* pos = p.data();
  const uint8_t* pin = pinned.data();
  std::size_t placed = coloring.overflow.size();
  for (const auto& group : coloring.groups) placed += group.size();
  // A colour is one barrier per sweep for every thread: a thread needs a few
  // thousand clusters to be worth it (the thread count never changes the result).
  const int threads = sweepThreads(params, int64_t(placed), kColoredClustersPerThread);
  const int iterations = params.iterations;
  const int warm = params.warmRotationIterations, cold = params.coldRotationIterations;
  // Clusters group[first .. first + 8) of one colour, side by side.
  auto block = [&]<bool Compliant>(const std::vector<uint32_t>& group, std::size_t first, bool held) {
    const int count = int(std::min<std::size_t>(kRotationBatch, group.size() - first));
    ClusterFit fits[kRotationBatch];
    fitClusterBatch(cs, group.data() + first, count, pos, warm, cold, fits, held,
                    Compliant ? params.rotationMetric : nullptr);
    for (int i = 0; i < count; ++i) writeBack<Compliant>(cs, group[first + std::size_t(i)], fits[i], pos, pin, params);
  };
  auto overflow = [&]<bool Compliant>(bool held) {
    for (uint32_t c : coloring.overflow)
      writeBack<Compliant>(cs, c, fitCluster(cs, c, pos, warm, cold, held, Compliant ? params.rotationMetric : nullptr), pos, pin, params);
  };
  // Rigid or compliant per call, not one templated loop: the parallel
  // region has to stay in this function, whose AVX2 clone it then shares.
  auto blockOf = [&](const std::vector<uint32_t>& group, std::size_t first, bool held) {
    if (params.beta)
      block.template operator()<true>(group, first, held);
    else
      block.template operator()<false>(group, first, held);
  };
  auto overflowOf = [&](bool held) {
    if (params.beta)
      overflow.template operator()<true>(held);
    else
      overflow.template operator()<false>(held);
  };
  const bool compliant = params.beta != nullptr;
  if (threads == 1) {  // no parallel region: on a small mesh its constructs cost as much as the sweep
    for (int it = 0; it < iterations; ++it) {
      const bool held = holdsRotation(compliant, it);
      for (const std::vector<uint32_t>& group : coloring.groups)
        for (std::size_t first = 0; first < group.size(); first += kRotationBatch) blockOf(group, first, held);
      overflowOf(held);
    }
    if (params.analyze) analyzeClusters(cs, p, params);
    return;
  }
#pragma omp parallel num_threads(threads)
  for (int it = 0; it < iterations; ++it) {
    for (const std::vector<uint32_t>& group : coloring.groups) {
      const int64_t blocks = (int64_t(group.size()) + kRotationBatch - 1) / kRotationBatch;
      if (blocks == 0) continue;
#pragma omp for schedule(static)
      for (int64_t b = 0; b < blocks; ++b) blockOf(group, std::size_t(b) * kRotationBatch, holdsRotation(compliant, it));
      // (implicit barrier: a colour is done before the next one reads its goals)
    }
#pragma omp single
    overflowOf(holdsRotation(compliant, it));
  }
  if (params.analyze) analyzeClusters(cs, p, params);
}

}  // namespace csmfrac
