// The GPU sweeps (gpu.hpp, vulkan_sweeper.hpp): one step is one submit of
// one command buffer (vulkan_sweeper_record.cpp), then the readback of the
// result (positions, rotations, the analysis).
//
// What is uploaded. The cluster arrays are append-only between rebuilds
// (a cut invalidates clusters and appends their replacements;
// rebuildClustersAt), so after a cut only their new tails travel, plus the
// blocks of the valid flags and gather rows that changed. A new cluster set
// (buildId: a full rebuild or compaction) or a buffer that had to grow is
// uploaded whole. Positions go up in the blocks that differ from what the
// GPU holds: after a step the GPU integrated (Integration), the blocks the
// handles, the contact stage or a cut changed; after one the CPU
// integrated, all of them. Velocities, masses, loads and the pieces' lists
// (integrating) and pins, rotations and warm flags go up where the CPU
// changed them (rotations: the contact solve's Gauss-Seidel, a cut's
// copied state). The compliant model's arrays
// (beta, shape offsets, metric, gains) go up in the blocks that changed,
// only when the CPU recomputed them (SweepParams::complianceVersion).
#include <algorithm>
#include <cstring>

#include "csmfrac/error.hpp"
#include "gpu/vulkan_sweeper.hpp"

namespace csmfrac::gpu {

namespace {
std::size_t g_initialCapacity = 0;  // setInitialCapacityForTests
uint32_t g_groupLimit = 0;          // setDispatchLimitForTests
uint32_t g_momentumChunk = 0;       // setMomentumChunkForTests
}  // namespace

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


VulkanSweeper::VulkanSweeper(int index) : m_device(index), m_compute(m_device) {
  m_compute.groupLimit = g_groupLimit;
  if (g_momentumChunk > 0) m_chunk = g_momentumChunk;
  if (g_initialCapacity == 0) return;
  m_compute.minimumBytes = g_initialCapacity;
  m_compute.headroom = false;
}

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

// The pieces' vertex lists for the momentum projection (shape_match.glsl,
// PieceList), made again when the labels may have changed. True then.
bool VulkanSweeper::layOutPieces(const Integration& in) {
  const std::size_t nv = in.vertexPiece->size();
  const uint32_t pieces = in.pieceCount;
  if (in.pieceVersion != 0 && in.pieceVersion == m_pieceVersion && m_pieceVertices == nv &&
      m_pieceList.size() > pieces && m_pieceCount == pieces)
    return false;
  m_pieceList.assign(pieces + 1, 0);
  for (uint32_t p : *in.vertexPiece)
    if (p < pieces) ++m_pieceList[p + 1];
  for (uint32_t p = 0; p < pieces; ++p) m_pieceList[p + 1] += m_pieceList[p];
  const uint32_t items = m_pieceList[pieces];
  m_pieceList.resize(pieces + 1 + items + nv);
  std::vector<uint32_t> next(m_pieceList.begin(), m_pieceList.begin() + pieces);
  for (uint32_t v = 0; v < nv; ++v) {
    const uint32_t p = (*in.vertexPiece)[v];
    m_pieceList[pieces + 1 + items + v] = p < pieces ? p : kInvalidIndex;
    if (p < pieces) m_pieceList[pieces + 1 + next[p]++] = v;
  }
  // Each piece's list in chunks of at most kMomentumChunk vertices, a work
  // group each: their ranges per piece, then (piece, first, end).
  std::vector<uint32_t> chunks;
  m_pieceList.push_back(0);
  for (uint32_t p = 0; p < pieces; ++p) {
    for (uint32_t first = m_pieceList[p]; first < m_pieceList[p + 1]; first += m_chunk)
      chunks.insert(chunks.end(), {p, first, std::min(first + m_chunk, m_pieceList[p + 1])});
    m_pieceList.push_back(uint32_t(chunks.size() / 3));
  }
  m_chunkCount = uint32_t(chunks.size() / 3);
  m_pieceList.insert(m_pieceList.end(), chunks.begin(), chunks.end());
  m_pieceVersion = in.pieceVersion;
  m_pieceVertices = nv;
  m_pieceCount = pieces;
  return true;
}

void VulkanSweeper::reserveAll(const ClusterSet& cs, std::size_t nv, bool compliant, const Integration* then) {
  const uint64_t nc = cs.size(), nm = cs.memberCount();
  const uint64_t cc = compliant ? nc : 0, cm = compliant ? nm : 0;  // the compliant model's clusters and slots
  const uint64_t iv = then ? nv : 0, ic = then ? nc : 0, ip = then ? then->pieceCount : 0;  // integrating
  const std::array<uint64_t, kBindingCount> need = {
      3 * nv * sizeof(Vec3f), nv, (nc + 1) * 4, nm * 4, nm * 4, nm * sizeof(Vec3f), nc * 4, nc * 36,
      nc * sizeof(RestQuat), nc, nc, nm * sizeof(Vec3f), 2 * nv * 4, m_items.size() * 4, nc * 13 * 4 + 4,
      m_colors.clusters.size() * 4,
      // beta, shape rest, shape moment, metric, gain, step, slot cluster, three rings of L
      cc * 4, cm * sizeof(Vec3f), cm * sizeof(Vec3f), cc * 36, cm * 4, cm * 4, (then ? nm : cm) * 4,
      3 * cm * sizeof(Vec3f),
      // velocities, masses, loads, the scratch (starts, cluster velocities, piece motion, chunk sums), the pieces' lists
      iv * sizeof(Vec3f), iv * 4, iv * sizeof(Vec3f),
      (iv + 3 * ic + 3 * ip + (then ? 5 * uint64_t(m_chunkCount) : 0)) * 16, (then ? m_pieceList.size() : 0) * 4};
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
                                const std::vector<uint8_t>& pinned, bool topo, bool colored,
                                const SweepParams& params, const Integration* then) {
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
  addChanged(m_plan, kPositions, p.data(), p.size() * sizeof(Vec3f), m_shadow[kPositions]);
  if (then)
    planIntegration(cs, pinned, *then);
  else
    addChanged(m_plan, kPinned, pinned.data(), p.size(), m_shadow[kPinned]);
  if (params.beta) planCompliance(cs, params);
}

// Integrating: the flags (pinned, not valid) in the pins' place, the slots'
// clusters (the damping's gather), and the per-vertex arrays and the
// pieces' lists where they changed.
void VulkanSweeper::planIntegration(const ClusterSet& cs, const std::vector<uint8_t>& pinned,
                                    const Integration& in) {
  const std::size_t nv = in.pos->size();
  m_flags.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) m_flags[v] = uint8_t((pinned[v] ? 1 : 0) | ((*in.valid)[v] ? 0 : 2));
  addChanged(m_plan, kPinned, m_flags.data(), nv, m_shadow[kPinned]);
  appendTail(kMemberCluster, cs.memberCluster.data(), cs.memberCount() * 4);
  addChanged(m_plan, kVelocity, in.vel->data(), nv * sizeof(Vec3f), m_shadow[kVelocity]);
  addChanged(m_plan, kMass, in.mass->data(), nv * 4, m_shadow[kMass]);
  addChanged(m_plan, kAccel, in.accel->data(), nv * sizeof(Vec3f), m_shadow[kAccel]);
  if (m_piecesChanged || m_shadow[kPieceList].empty())
    addChanged(m_plan, kPieceList, m_pieceList.data(), m_pieceList.size() * 4, m_shadow[kPieceList]);
}

// The compliant model's arrays: the slots' clusters as a tail, the rest in
// the blocks that changed, compared only when the CPU recomputed them (a
// version of 0 is compared every step).
void VulkanSweeper::planCompliance(const ClusterSet& cs, const SweepParams& params) {
  const uint64_t nc = cs.size(), nm = cs.memberCount();
  appendTail(kMemberCluster, cs.memberCluster.data(), nm * 4);
  if (params.complianceVersion != 0 && params.complianceVersion == m_complianceVersion) return;
  addChanged(m_plan, kBeta, params.beta, nc * 4, m_shadow[kBeta]);
  addChanged(m_plan, kShapeRest, params.shape.rest, nm * sizeof(Vec3f), m_shadow[kShapeRest]);
  addChanged(m_plan, kShapeMoment, params.shape.moment, nm * sizeof(Vec3f), m_shadow[kShapeMoment]);
  addChanged(m_plan, kMetric, params.rotationMetric, nc * sizeof(RotationMetric), m_shadow[kMetric]);
  addChanged(m_plan, kGain, params.shapeGain, nm * 4, m_shadow[kGain]);
  addChanged(m_plan, kSlotStep, params.shapeStep, nm * 4, m_shadow[kSlotStep]);
  m_complianceVersion = params.complianceVersion;
}


void VulkanSweeper::readBack(ClusterSet& cs, std::vector<Vec3f>& p, const SweepParams& params, bool colored,
                             const Integration* then) {
  const bool fitted = params.analyze || params.iterations > 0, analyze = params.analyze;
  const uint8_t* data = static_cast<const uint8_t*>(m_compute.readback(0));
  const std::size_t nc = cs.size(), posBytes = p.size() * sizeof(Vec3f);
  if (then) {
    // The step's end, which the GPU keeps: its shadows say so, and only
    // what the CPU changes before the next step goes up again.
    std::memcpy(then->pos->data(), data, posBytes);
    std::memcpy(m_shadow[kPositions].data(), data, posBytes);
    data += posBytes;
    std::memcpy(then->vel->data(), data, posBytes);
    std::memcpy(m_shadow[kVelocity].data(), data, posBytes);
  } else {
    // The sweeps overwrote ring slot 0: the next step uploads it whole.
    std::memcpy(p.data(), data, posBytes);
    m_shadow[kPositions].clear();
  }
  data += posBytes;
  std::memcpy(cs.rotation.data(), data, nc * sizeof(RestQuat));
  std::memcpy(m_shadow[kRotations].data(), data, nc * sizeof(RestQuat));
  data += nc * sizeof(RestQuat);
  // Every valid cluster was fitted, so every one is warm now (fit.comp set
  // the GPU's flags alike).
  if (fitted)
    for (std::size_t c = 0; c < nc; ++c)
      if (cs.valid[c]) cs.rotationWarm[c] = m_shadow[kWarm][c] = 1;
  m_analysisPending = false;
  const uint8_t* base = static_cast<const uint8_t*>(m_compute.readback(0));
  if (analyze)
    for (std::size_t c = 0; c < nc; ++c) cs.analysisRow[c] = uint32_t(c);
  if (analyze) {
    if (m_fullAnalysis || m_restInStep) {  // the whole analysis came back
      m_fresh.assign(nc, 0);
      m_stepCounted = false;
      unpackAnalysis(cs, reinterpret_cast<const float*>(m_fullAnalysis ? data : base + m_mainBytes), nc);
    } else {
      unpackRows(cs, params, base);
    }
  }
  if (params.beta && colored) std::memcpy(params.lambda, base + m_lamAt, cs.memberCount() * sizeof(Vec3f));
}

// What the GPU holds is unknown after a failure (a buffer may have failed to
// grow, a submit may have failed): the next step uploads it all again.
void VulkanSweeper::forgetAll() {
  for (uint32_t b = 0; b < kBindingCount; ++b) forget(b);
  m_key = TopologyKey{};
  m_rows.clear();
  m_items.clear();
  m_pieceVersion = 0;
  m_analysisPending = false;
  m_lastAbove = false;
  m_lastRows.clear();
  m_fresh.clear();
}

// The bytes of this step's plan, and of its cluster data against a full
// re-upload of the set.
void VulkanSweeper::countTraffic(const ClusterSet& cs, bool colored, bool compliant) {
  uint64_t clusterBytes = 0;
  for (const UploadRegion& r : m_plan.regions)
    if (isClusterData(r.binding)) clusterBytes += r.size;
  if (clusterBytes > 0) {
    m_traffic.fullClusterBytes += (cs.size() + 1) * 4 + cs.memberCount() * (8 + sizeof(Vec3f)) +
                                  cs.size() * (4 + 36 + 1) + m_rows.size() * 4 + m_items.size() * 4 +
                                  (colored ? m_colors.clusters.size() * 4 : 0) +
                                  (compliant ? cs.size() * (4 + 36) + cs.memberCount() * (12 + 12 + 4 + 4 + 4) : 0);
    ++m_traffic.clusterUploads;
  }
  m_traffic.clusterBytes += clusterBytes;
  m_traffic.uploadBytes += m_plan.total();
  ++m_traffic.steps;
}

void VulkanSweeper::sweep(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                          const SweepParams& params, const ClusterColoring* coloring, const Integration* then) {
  checkCompliance(params);
  const bool compliant = params.beta != nullptr;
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
    m_piecesChanged = then && layOutPieces(*then);
    reserveAll(cs, nv, compliant, then);
    planUploads(cs, p, pinned, topo, coloring != nullptr, params, then);
    chebyshevOmegas(params.chebyshevRho, params.iterations, m_omega);
    record(cs, nv, params, coloring != nullptr, resultSlot, then);
    // A cluster past analysisAbove is one fracture reads: the rest of the
    // analysis comes back in this step, if it did not with it, before the
    // step's results are taken (a failure leaves nothing half taken).
    // With every lambdaMax copied, only the rows fracture needs and the
    // step lacks (vulkan_analysis.cpp); else the whole analysis, which also
    // tells the next step which rows to copy.
    const bool above = params.analyze && anyPast();
    m_restInStep = above && !m_fullAnalysis && !m_lambdasInStep;
    m_lastAbove = above;
    if (m_restInStep) copyAnalysis(cs.size(), m_mainBytes);
    if (above && !m_fullAnalysis && params.analysisRows) {
      if (m_restInStep) m_lambdaAt = m_mainBytes;  // the next step's guess, from these lambdaMax
      fetchMissingRows(cs, params);
    } else {
      m_lastRows.clear();
    }
  } catch (...) {
    forgetAll();
    throw;
  }
  countTraffic(cs, coloring != nullptr, compliant);
  if (m_restInStep) countAnalysisSubmit(cs.size());
  if (!m_missing.empty()) {
    ++m_traffic.submits;
    ++m_traffic.analysisSubmits;
    m_traffic.downloadBytes += m_missing.size() * 12 * 4;
  }
  if (then) ++m_traffic.integratedSteps;
  readBack(cs, p, params, coloring != nullptr, then);
}

std::unique_ptr<Sweeper> makeSweeper(int index) { return std::make_unique<VulkanSweeper>(index); }
void setInitialCapacityForTests(std::size_t bytes) { g_initialCapacity = bytes; }
void setDispatchLimitForTests(uint32_t groups) { g_groupLimit = groups; }
void setMomentumChunkForTests(uint32_t vertices) { g_momentumChunk = vertices; }

}  // namespace csmfrac::gpu

namespace csmfrac {
bool gpuBackendBuilt() { return true; }
}  // namespace csmfrac
