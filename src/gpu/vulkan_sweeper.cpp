// The GPU sweeps (gpu.hpp): one step is one submit of one command buffer:
// the step's uploads in one staging copy, then every iteration's
// dispatches with a barrier after each (Jacobi: fit, gather; coloured
// Gauss-Seidel: one per colour), the stretch analysis, and the readback of
// the result (positions, rotations, the analysis).
//
// What is uploaded. The cluster arrays are append-only between rebuilds
// (a cut invalidates clusters and appends their replacements;
// rebuildClustersAt), so after a cut only their new tails travel, plus the
// blocks of the valid flags and gather rows that changed. A new cluster set
// (buildId: a full rebuild or compaction) or a buffer that had to grow is
// uploaded whole. Positions and pins go up every step (the CPU integrates);
// rotations and warm flags only where the CPU changed them (the contact
// solve's Gauss-Seidel, a cut's copied state).
#include <algorithm>
#include <cstring>

#include "csmfrac/error.hpp"
#include "gpu/upload_plan.hpp"
#include "gpu/vulkan_compute.hpp"

namespace csmfrac::gpu {

namespace {

std::size_t g_initialCapacity = 0;  // setInitialCapacityForTests

// The cluster set's shape: when it changes, the cluster arrays are synced.
struct TopologyKey {
  uint64_t build = 0;
  std::size_t clusters = 0, members = 0, invalid = 0, vertices = 0, replacedRows = 0;
  bool operator==(const TopologyKey&) const = default;
};

TopologyKey topologyOf(const ClusterSet& cs, std::size_t vertices) {
  return {cs.buildId, cs.size(), cs.memberCount(), cs.invalidCount, vertices, cs.vertexSlots.replacedRows.size()};
}

bool isClusterData(uint32_t b) {
  return (b >= kOffsets && b <= kInvAqq) || b == kValid || b == kRows || b == kSlotItems || b == kGroupClusters;
}

// A coloured sweep's clusters for the GPU: every colour's list, then the
// overflow, in one array, and where each colour starts and ends in it.
struct ColorLayout {
  std::vector<uint32_t> clusters;
  std::vector<std::pair<uint32_t, uint32_t>> groups;  // (first, count), non-empty colours only
  uint32_t overflowFirst = 0, overflowCount = 0;
};

void layOutColors(const ClusterColoring& k, ColorLayout& out) {
  out.clusters.clear();
  out.groups.clear();
  for (const std::vector<uint32_t>& group : k.groups) {
    if (group.empty()) continue;
    out.groups.emplace_back(uint32_t(out.clusters.size()), uint32_t(group.size()));
    out.clusters.insert(out.clusters.end(), group.begin(), group.end());
  }
  out.overflowFirst = uint32_t(out.clusters.size());
  out.overflowCount = uint32_t(k.overflow.size());
  out.clusters.insert(out.clusters.end(), k.overflow.begin(), k.overflow.end());
}

class VulkanSweeper final : public Sweeper {
 public:
  explicit VulkanSweeper(int index) : m_device(index), m_compute(m_device) {
    if (g_initialCapacity == 0) return;
    m_compute.minimumBytes = g_initialCapacity;
    m_compute.headroom = false;
  }
  void sweepJacobi(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                   const SweepParams& params) override {
    sweep(cs, p, pinned, params, nullptr);
  }
  void sweepColored(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                    const SweepParams& params, const ClusterColoring& coloring) override {
    sweep(cs, p, pinned, params, &coloring);
  }
  const Traffic& traffic() const override { return m_traffic; }
  const DeviceInfo& device() const override { return m_device.info(); }

 private:
  void forget(uint32_t b) {
    m_uploaded[b] = 0;
    m_shadow[b].clear();
    if (isClusterData(b)) m_clusterDataLost = true;
  }
  void layOutRows(const ClusterSet& cs, std::size_t nv);
  void reserveAll(const ClusterSet& cs, std::size_t nv);
  void planUploads(const ClusterSet& cs, const std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned, bool topo,
                   bool colored);
  void appendTail(uint32_t b, const void* data, uint64_t bytes);
  void sweep(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned, const SweepParams& params,
             const ClusterColoring* coloring);
  void countTraffic(const ClusterSet& cs, bool colored);
  void record(const ClusterSet& cs, std::size_t nv, const SweepParams& params, bool colored, int resultSlot);
  void recordUploads(VkCommandBuffer cb);
  void recordJacobi(VkCommandBuffer cb, const SweepParams& params, PushConstants& push);
  void recordColored(VkCommandBuffer cb, const SweepParams& params, PushConstants& push);
  void dispatch(VkCommandBuffer cb, Pipeline pipeline, const PushConstants& push, uint32_t items);
  void readBack(ClusterSet& cs, std::vector<Vec3f>& p, bool fitted, bool analyze);

  VulkanDevice m_device;
  ComputeResources m_compute;
  Traffic m_traffic;
  UploadPlan m_plan;
  TopologyKey m_key{};
  std::array<uint64_t, kBindingCount> m_uploaded{};              // append-only bindings: bytes the GPU holds
  std::array<std::vector<uint8_t>, kBindingCount> m_shadow{};    // compared bindings: what the GPU holds
  std::vector<uint32_t> m_rows, m_items;  // cs.vertexSlots laid out for the GPU: (first, end) per vertex, items
  std::vector<float> m_omega;
  ColorLayout m_colors;
  uint64_t m_recorded = 0;  // dispatches recorded this step (counted once it ran)
  bool m_clusterDataLost = false;  // a cluster binding was regrown: sync them all this step
};

// Rows that were never replaced point into the built items; a replaced row
// keeps its place while its content is the same, else it is appended.
void VulkanSweeper::layOutRows(const ClusterSet& cs, std::size_t nv) {
  const Csr& csr = cs.vertexSlots;
  if (m_rows.empty()) m_items = csr.items;
  m_rows.resize(2 * nv, 0);
  const std::size_t built = csr.offsets.size() - 1;
  for (std::size_t v = 0; v < nv; ++v) {
    const bool replaced = v < csr.replaced.size() && csr.replaced[v];
    if (!replaced) {
      m_rows[2 * v] = v < built ? csr.offsets[v] : 0;
      m_rows[2 * v + 1] = v < built ? csr.offsets[v + 1] : 0;
      continue;
    }
    const std::vector<uint32_t>& row = csr.replacedRows[csr.replaced[v] - 1];
    const uint32_t first = m_rows[2 * v], end = m_rows[2 * v + 1];
    if (end - first == row.size() && end <= m_items.size() &&
        std::equal(row.begin(), row.end(), m_items.begin() + first))
      continue;
    m_rows[2 * v] = uint32_t(m_items.size());
    m_items.insert(m_items.end(), row.begin(), row.end());
    m_rows[2 * v + 1] = uint32_t(m_items.size());
  }
}

void VulkanSweeper::reserveAll(const ClusterSet& cs, std::size_t nv) {
  const uint64_t nc = cs.size(), nm = cs.memberCount();
  const std::array<uint64_t, kBindingCount> need = {
      3 * nv * sizeof(Vec3f), nv, (nc + 1) * 4, nm * 4, nm * 4, nm * sizeof(Vec3f), nc * 4, nc * 36,
      nc * sizeof(RestQuat), nc, nc, nm * sizeof(Vec3f), 2 * nv * 4, m_items.size() * 4, nc * 13 * 4,
      m_colors.clusters.size() * 4};
  for (uint32_t b = 0; b < kBindingCount; ++b)
    if (m_compute.reserve(Binding(b), std::max<uint64_t>(need[b], 16))) forget(b);
  m_traffic.growths = m_compute.growths;
}

void VulkanSweeper::appendTail(uint32_t b, const void* data, uint64_t bytes) {
  if (m_uploaded[b] > bytes) m_uploaded[b] = 0;
  m_plan.add(b, m_uploaded[b], static_cast<const uint8_t*>(data) + m_uploaded[b], bytes - m_uploaded[b]);
  m_uploaded[b] = bytes;
}

void VulkanSweeper::planUploads(const ClusterSet& cs, const std::vector<Vec3f>& p,
                                      const std::vector<uint8_t>& pinned, bool topo, bool colored) {
  m_plan.clear();
  const uint64_t nc = cs.size(), nm = cs.memberCount();
  if (topo || m_clusterDataLost) {
    appendTail(kOffsets, cs.offsets.data(), (nc + 1) * 4);
    appendTail(kMemberVertex, cs.memberVertex.data(), nm * 4);
    appendTail(kMemberWeight, cs.memberWeight.data(), nm * 4);
    appendTail(kMemberRest, cs.memberRestOffset.data(), nm * sizeof(Vec3f));
    appendTail(kInvTotalWeight, cs.invTotalWeight.data(), nc * 4);
    appendTail(kInvAqq, cs.invAqq.data(), nc * 36);
    appendTail(kSlotItems, m_items.data(), m_items.size() * 4);
    addChanged(m_plan, kRows, m_rows.data(), m_rows.size() * 4, m_shadow[kRows]);
  }
  m_clusterDataLost = false;
  if (colored)
    addChanged(m_plan, kGroupClusters, m_colors.clusters.data(), m_colors.clusters.size() * 4,
               m_shadow[kGroupClusters]);
  addChanged(m_plan, kValid, cs.valid.data(), nc, m_shadow[kValid]);
  addChanged(m_plan, kWarm, cs.rotationWarm.data(), nc, m_shadow[kWarm]);
  addChanged(m_plan, kRotations, cs.rotation.data(), nc * sizeof(RestQuat), m_shadow[kRotations]);
  addChanged(m_plan, kPinned, pinned.data(), p.size(), m_shadow[kPinned]);
  m_plan.add(kPositions, 0, p.data(), p.size() * sizeof(Vec3f));
}


void VulkanSweeper::dispatch(VkCommandBuffer cb, Pipeline pipeline, const PushConstants& push, uint32_t items) {
  m_compute.dispatch(cb, pipeline, push, items);
  ++m_recorded;
}

void VulkanSweeper::recordUploads(VkCommandBuffer cb) {
  if (m_plan.total() == 0) return;
  std::memcpy(m_compute.staging(m_plan.total()), m_plan.bytes.data(), m_plan.total());
  for (uint32_t b = 0; b < kBindingCount; ++b) {
    std::vector<VkBufferCopy> copies;
    for (const UploadRegion& r : m_plan.regions)
      if (r.binding == b) copies.push_back({r.srcOffset, r.dstOffset, r.size});
    if (!copies.empty())
      vkCmdCopyBuffer(cb, m_compute.stagingBuffer(), m_compute.buffer(Binding(b)), uint32_t(copies.size()),
                      copies.data());
  }
}

constexpr VkAccessFlags kReadWrite = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
constexpr VkPipelineStageFlags kCompute = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;

void computeBarrier(VkCommandBuffer cb) { barrier(cb, kCompute, VK_ACCESS_SHADER_WRITE_BIT, kCompute, kReadWrite); }

// Jacobi: a fit and a gather per iteration, over a ring of position slots.
void VulkanSweeper::recordJacobi(VkCommandBuffer cb, const SweepParams& params, PushConstants& push) {
  const uint32_t nv = push.vertexCount;
  const int ring = params.chebyshevRho > 0.0f ? 3 : 2;
  for (int it = 0; it < params.iterations; ++it) {
    push.posIn = uint32_t((it % ring) * nv);
    push.posOut = uint32_t(((it + 1) % ring) * nv);
    push.posOld = uint32_t(((it + 2) % 3) * nv);
    push.omega = m_omega[std::size_t(it)];
    dispatch(cb, kFitPipeline, push, push.clusterCount);
    computeBarrier(cb);
    dispatch(cb, kGatherPipeline, push, push.vertexCount);
    computeBarrier(cb);
  }
}

// Coloured Gauss-Seidel: in place, one dispatch per colour, then the
// clusters of no colour one after another in one invocation.
void VulkanSweeper::recordColored(VkCommandBuffer cb, const SweepParams& params, PushConstants& push) {
  push.posIn = push.posOut = 0;
  for (int it = 0; it < params.iterations; ++it) {
    push.serial = 0;
    for (const auto& [first, count] : m_colors.groups) {
      push.groupFirst = first;
      push.groupCount = count;
      dispatch(cb, kColoredPipeline, push, count);
      computeBarrier(cb);
    }
    if (m_colors.overflowCount == 0) continue;
    push.serial = 1;
    push.groupFirst = m_colors.overflowFirst;
    push.groupCount = m_colors.overflowCount;
    dispatch(cb, kColoredPipeline, push, 1);
    computeBarrier(cb);
  }
  push.serial = 0;
}

void VulkanSweeper::record(const ClusterSet& cs, std::size_t nv, const SweepParams& params, bool colored,
                           int resultSlot) {
  VkCommandBuffer cb = m_device.begin();
  m_recorded = 0;
  recordUploads(cb);
  barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, kCompute, kReadWrite);
  PushConstants push;
  push.clusterCount = uint32_t(cs.size());
  push.vertexCount = uint32_t(nv);
  push.warmIterations = params.warmRotationIterations;
  push.coldIterations = params.coldRotationIterations;
  if (colored)
    recordColored(cb, params, push);
  else
    recordJacobi(cb, params, push);
  if (params.analyze) {
    push.posIn = uint32_t(resultSlot * nv);
    push.analyze = 1;
    dispatch(cb, kFitPipeline, push, push.clusterCount);
  }
  barrier(cb, kCompute, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
  const uint64_t posBytes = nv * sizeof(Vec3f), rotBytes = cs.size() * sizeof(RestQuat);
  const uint64_t analysisBytes = params.analyze ? cs.size() * 13 * 4 : 0;
  m_compute.readback(std::max<uint64_t>(16, posBytes + rotBytes + analysisBytes));
  const VkBufferCopy pos{resultSlot * posBytes, 0, posBytes};
  const VkBufferCopy rot{0, posBytes, rotBytes};
  const VkBufferCopy ana{0, posBytes + rotBytes, analysisBytes};
  if (posBytes) vkCmdCopyBuffer(cb, m_compute.buffer(kPositions), m_compute.readbackBuffer(), 1, &pos);
  if (rotBytes) vkCmdCopyBuffer(cb, m_compute.buffer(kRotations), m_compute.readbackBuffer(), 1, &rot);
  if (analysisBytes) vkCmdCopyBuffer(cb, m_compute.buffer(kAnalysis), m_compute.readbackBuffer(), 1, &ana);
  barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
          VK_ACCESS_HOST_READ_BIT);
  m_device.submitAndWait();
  ++m_traffic.submits;
  m_traffic.dispatches += m_recorded;
  m_traffic.downloadBytes += posBytes + rotBytes + analysisBytes;
}

void VulkanSweeper::readBack(ClusterSet& cs, std::vector<Vec3f>& p, bool fitted, bool analyze) {
  const uint8_t* data = static_cast<const uint8_t*>(m_compute.readback(0));
  const std::size_t nc = cs.size();
  std::memcpy(p.data(), data, p.size() * sizeof(Vec3f));
  data += p.size() * sizeof(Vec3f);
  std::memcpy(cs.rotation.data(), data, nc * sizeof(RestQuat));
  std::memcpy(m_shadow[kRotations].data(), data, nc * sizeof(RestQuat));
  data += nc * sizeof(RestQuat);
  // Every valid cluster was fitted, so every one is warm now (fit.comp set
  // the GPU's flags alike).
  if (fitted)
    for (std::size_t c = 0; c < nc; ++c)
      if (cs.valid[c]) cs.rotationWarm[c] = m_shadow[kWarm][c] = 1;
  if (!analyze) return;
  const float* a = reinterpret_cast<const float*>(data);
  for (std::size_t c = 0; c < nc; ++c, a += 13) {
    if (!cs.valid[c]) continue;
    cs.lambdaMax[c] = a[0];
    cs.crackNormalRest[c] = {a[1], a[2], a[3]};
    cs.stretch[c] = {a[4], a[5], a[6], a[7], a[8], a[9]};
    cs.centroid[c] = {a[10], a[11], a[12]};
  }
}

// The bytes of this step's plan, and of its cluster data against a full
// re-upload of the set.
void VulkanSweeper::countTraffic(const ClusterSet& cs, bool colored) {
  uint64_t clusterBytes = 0;
  for (const UploadRegion& r : m_plan.regions)
    if (isClusterData(r.binding)) clusterBytes += r.size;
  if (clusterBytes > 0) {
    m_traffic.fullClusterBytes += (cs.size() + 1) * 4 + cs.memberCount() * (8 + sizeof(Vec3f)) +
                                  cs.size() * (4 + 36 + 1) + m_rows.size() * 4 + m_items.size() * 4 +
                                  (colored ? m_colors.clusters.size() * 4 : 0);
    ++m_traffic.clusterUploads;
  }
  m_traffic.clusterBytes += clusterBytes;
  m_traffic.uploadBytes += m_plan.total();
  ++m_traffic.steps;
}

void VulkanSweeper::sweep(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                          const SweepParams& params, const ClusterColoring* coloring) {
  if (params.beta)
    throw Error(ErrorKind::Usage, "GPU backend: the compliant model (material.youngs_modulus) runs on the CPU only");
  const std::size_t nv = p.size();
  const TopologyKey key = topologyOf(cs, nv);
  const int ring = params.chebyshevRho > 0.0f ? 3 : 2;
  // The coloured sweep works in place, in slot 0.
  const int resultSlot = coloring ? 0 : std::max(0, params.iterations) % ring;
  try {
    const bool topo = !(key == m_key);
    if (key.build != m_key.build) {
      m_rows.clear();
      m_items.clear();
      for (uint32_t b = 0; b < kBindingCount; ++b) forget(b);
    }
    m_key = key;
    if (topo) layOutRows(cs, nv);
    if (coloring) layOutColors(*coloring, m_colors);
    reserveAll(cs, nv);
    planUploads(cs, p, pinned, topo, coloring != nullptr);
    chebyshevOmegas(params.chebyshevRho, params.iterations, m_omega);
    record(cs, nv, params, coloring != nullptr, resultSlot);
  } catch (...) {
    // What the GPU holds is unknown now (a buffer may have failed to grow
    // or the submit may have failed): the next step uploads it all again.
    for (uint32_t b = 0; b < kBindingCount; ++b) forget(b);
    m_key = TopologyKey{};
    m_rows.clear();
    m_items.clear();
    throw;
  }
  countTraffic(cs, coloring != nullptr);
  readBack(cs, p, params.analyze || params.iterations > 0, params.analyze);
}

}  // namespace

std::unique_ptr<Sweeper> makeSweeper(int index) { return std::make_unique<VulkanSweeper>(index); }
void setInitialCapacityForTests(std::size_t bytes) { g_initialCapacity = bytes; }

}  // namespace csmfrac::gpu

namespace csmfrac {
bool gpuBackendBuilt() { return true; }
}  // namespace csmfrac
