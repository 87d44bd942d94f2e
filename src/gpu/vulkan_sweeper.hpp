// The GPU sweeper (gpu.hpp, Sweeper) on Vulkan: its state and its parts,
// implemented in vulkan_sweeper.cpp (what is uploaded, the readback) and
// vulkan_sweeper_record.cpp (the command buffer of a step).
#pragma once

#include <array>
#include <span>
#include <cstdint>
#include <utility>
#include <vector>

#include "gpu/gpu.hpp"
#include "gpu/upload_plan.hpp"
#include "gpu/vulkan_compute.hpp"

namespace csmfrac::gpu {

// The momentum projection's chunks: a work group sums at most this many of
// a piece's vertices (motion.comp), so that a big piece is summed by many
// (setMomentumChunkForTests changes it).
inline constexpr uint32_t kMomentumChunk = 1024;

// The cluster set's shape: when it changes, the cluster arrays are synced.
struct TopologyKey {
  uint64_t build = 0;
  std::size_t clusters = 0, members = 0, invalid = 0, vertices = 0, replacedRows = 0;
  bool operator==(const TopologyKey&) const = default;
};

inline TopologyKey topologyOf(const ClusterSet& cs, std::size_t vertices) {
  return {cs.buildId, cs.size(), cs.memberCount(), cs.invalidCount, vertices, cs.vertexSlots.replacedRows.size()};
}

// Data the CPU's clusters hold (uploaded after cuts), as opposed to each
// step's positions, pins and rotations and the GPU's own scratch.
inline bool isClusterData(uint32_t b) {
  return (b >= kOffsets && b <= kInvAqq) || b == kValid || b == kRows || b == kSlotItems || b == kGroupClusters ||
         (b >= kBeta && b <= kMemberCluster);
}
inline bool isComplianceData(uint32_t b) { return b >= kBeta && b <= kMemberCluster; }

// A coloured sweep's clusters for the GPU: every colour's list, then the
// overflow, in one array, and where each colour starts and ends in it.
struct ColorLayout {
  std::vector<uint32_t> clusters;
  std::vector<std::pair<uint32_t, uint32_t>> groups;  // (first, count), non-empty colours only
  uint32_t overflowFirst = 0, overflowCount = 0;
};

void layOutColors(const ClusterColoring& k, ColorLayout& out);

class VulkanSweeper final : public Sweeper {
 public:
  explicit VulkanSweeper(int index);
  void sweepJacobi(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                   const SweepParams& params, const Integration* then = nullptr) override {
    sweep(cs, p, pinned, params, nullptr, then);
  }
  void sweepColored(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                    const SweepParams& params, const ClusterColoring& coloring,
                    const Integration* then = nullptr) override {
    sweep(cs, p, pinned, params, &coloring, then);
  }
  void fetchAnalysis(ClusterSet& cs) override;
  void keepRows(std::span<const uint32_t> clusters) override;
  bool analysisPending() const override { return m_analysisPending; }
  const Traffic& traffic() const override { return m_traffic; }
  const DeviceInfo& device() const override { return m_device.info(); }

 private:
  void forget(uint32_t b) {
    m_uploaded[b] = 0;
    m_shadow[b].clear();
    if (isClusterData(b)) m_clusterDataLost = true;
    if (isComplianceData(b)) m_complianceVersion = 0;
  }
  void layOutRows(const ClusterSet& cs, std::size_t nv);
  bool layOutPieces(const Integration& in);
  void reserveAll(const ClusterSet& cs, std::size_t nv, bool compliant, const Integration* then);
  void planUploads(const ClusterSet& cs, const std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned, bool topo,
                   bool colored, const SweepParams& params, const Integration* then);
  void planIntegration(const ClusterSet& cs, const std::vector<uint8_t>& pinned, const Integration& in);
  void planCompliance(const ClusterSet& cs, const SweepParams& params);
  void appendTail(uint32_t b, const void* data, uint64_t bytes);
  void sweep(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned, const SweepParams& params,
             const ClusterColoring* coloring, const Integration* then);
  void countTraffic(const ClusterSet& cs, bool colored, bool compliant);
  void record(const ClusterSet& cs, std::size_t nv, const SweepParams& params, bool colored, int resultSlot,
              const Integration* then);
  void recordIntegration(VkCommandBuffer cb, const Integration& in, PushConstants& push, int resultSlot);
  void recordUploads(VkCommandBuffer cb);
  void recordReadback(VkCommandBuffer cb, const ClusterSet& cs, std::size_t nv, const SweepParams& params, bool colored,
                      int resultSlot, const Integration* then);
  void recordJacobi(VkCommandBuffer cb, const SweepParams& params, PushConstants& push);
  void recordColored(VkCommandBuffer cb, const SweepParams& params, PushConstants& push);
  void dispatch(VkCommandBuffer cb, Pipeline pipeline, const PushConstants& push, uint32_t items);
  void readBack(ClusterSet& cs, std::vector<Vec3f>& p, const SweepParams& params, bool colored,
                const Integration* then);
  // The analysis's readback (vulkan_analysis.cpp).
  void unpackAnalysis(ClusterSet& cs, const float* analysis, std::size_t count);
  void unpackRows(ClusterSet& cs, const SweepParams& params, const uint8_t* data);
  void forgetAll();
  void copyAnalysis(uint64_t clusters, uint64_t at);
  void countAnalysisSubmit(uint64_t clusters);
  bool anyPast();
  void planRows(const ClusterSet& cs, const SweepParams& params);
  uint64_t recordRows(VkCommandBuffer cb, const ClusterSet& cs, uint64_t at);
  void fetchMissingRows(const ClusterSet& cs, const SweepParams& params);

  VulkanDevice m_device;
  ComputeResources m_compute;
  Traffic m_traffic;
  UploadPlan m_plan;
  TopologyKey m_key{};
  std::array<uint64_t, kBindingCount> m_uploaded{};              // append-only bindings: bytes the GPU holds
  std::array<std::vector<uint8_t>, kBindingCount> m_shadow{};    // compared bindings: what the GPU holds
  std::vector<uint32_t> m_rows, m_items;  // cs.vertexSlots laid out for the GPU: (first, end) per vertex, items
  std::vector<float> m_omega;
  std::vector<uint8_t> m_flags;       // per vertex: 1 pinned, 2 not valid (the pinned binding, integrating)
  std::vector<uint32_t> m_pieceList;  // the pieces' vertex lists (shape_match.glsl, PieceList)
  uint64_t m_pieceVersion = 0;        // Integration::pieceVersion of m_pieceList (0: none)
  bool m_piecesChanged = false;       // m_pieceList was made again this step
  bool m_analysisPending = false;     // the last step's analysis is on the GPU only
  bool m_fullAnalysis = false;        // this step's came back whole
  bool m_lastAbove = false;           // the last step had a cluster past SweepParams::analysisAbove
  bool m_restInStep = false;          // this step's rest of the analysis came in its own submit
  // The rows of the analysis fracture reads (docs/gpu.md, "One step"):
  // those a step's readback copies (m_rowsIn, sorted), those the step then
  // found it needs and lacked (m_missing, one more submit), those it
  // needed (m_lastRows: the next step copies them ahead), and per cluster
  // of the step whether the CPU holds its row (m_fresh).
  std::vector<uint32_t> m_rowsIn, m_missing, m_lastRows;
  std::vector<uint8_t> m_fresh;
  bool m_lambdasInStep = false;       // the step's readback has every lambdaMax
  bool m_stepCounted = false;         // the step is in Traffic::analysisSteps already
  uint64_t m_lambdaAt = 0, m_rowsAt = 0;  // where they and the rows are in it
  uint64_t m_lamAt = 0;               // where the coloured sweep's corrections L are in it
  uint64_t m_countAt = 0, m_mainBytes = 0;  // the step's readback: where its count past analysisAbove is, its size
  uint64_t m_analysisBuild = 0;       // the cluster set (buildId) and its size at that step
  std::size_t m_analysisClusters = 0;
  std::size_t m_pieceVertices = 0;    // the vertex count and pieces it was made for
  uint32_t m_pieceCount = 0, m_chunkCount = 0;
  uint32_t m_chunk = kMomentumChunk;
  ColorLayout m_colors;
  uint64_t m_recorded = 0;  // dispatches recorded this step (counted once it ran)
  bool m_clusterDataLost = false;  // a cluster binding was regrown: sync them all this step
  uint64_t m_complianceVersion = 0;  // SweepParams::complianceVersion of what the GPU holds (0: none)
};

}  // namespace csmfrac::gpu
