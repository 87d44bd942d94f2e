// The command buffer of one GPU sweep step (vulkan_sweeper.hpp): the
// uploads in one staging copy, each iteration's dispatches with a barrier
// after each (Jacobi: fit, gather; coloured Gauss-Seidel: one per colour),
// the stretch analysis, the integration when asked (motion.comp: momentum,
// velocities, damping, positions), and the copies back. One submit.
#include <algorithm>
#include <cstring>

#include "gpu/vulkan_sweeper.hpp"
#include "sim/shape_match.hpp"  // holdsRotation

namespace csmfrac::gpu {

namespace {

constexpr VkAccessFlags kReadWrite = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
constexpr VkPipelineStageFlags kCompute = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;

void computeBarrier(VkCommandBuffer cb) { barrier(cb, kCompute, VK_ACCESS_SHADER_WRITE_BIT, kCompute, kReadWrite); }

}  // namespace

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

// Jacobi: a fit and a gather per iteration, over a ring of position slots.
// Jacobi: a fit and a gather per iteration, over a ring of position slots
// (and, compliant, a ring of the corrections L beside it).
void VulkanSweeper::recordJacobi(VkCommandBuffer cb, const SweepParams& params, PushConstants& push) {
  const uint32_t nv = push.vertexCount, nm = push.slotCount;
  const bool accelerated = params.chebyshevRho > 0.0f;
  const int ring = accelerated ? 3 : 2;
  const bool compliant = push.compliant != 0;
  // As sweep_jacobi.cpp: only a sweep past its plain iterations is relaxed.
  push.relaxation = compliant && accelerated && params.iterations > kChebyshevDelay ? kJacobiRelaxation : 1.0f;
  for (int it = 0; it < params.iterations; ++it) {
    push.posIn = uint32_t((it % ring) * nv);
    push.posOut = uint32_t(((it + 1) % ring) * nv);
    push.posOld = uint32_t(((it + 2) % 3) * nv);
    push.lamIn = uint32_t((it % ring) * nm);
    push.lamOut = uint32_t(((it + 1) % ring) * nm);
    push.lamOld = uint32_t(((it + 2) % 3) * nm);
    push.omega = m_omega[std::size_t(it)];
    push.held = holdsRotation(compliant, it) ? 1 : 0;
    dispatch(cb, kFitPipeline, push, push.clusterCount);
    computeBarrier(cb);
    dispatch(cb, kGatherPipeline, push, push.vertexCount);
    computeBarrier(cb);
  }
  push.held = 0;
}

// Coloured Gauss-Seidel: in place, one dispatch per colour, then the
// clusters of no colour one after another in one invocation (compliant:
// the corrections L in ring 0).
void VulkanSweeper::recordColored(VkCommandBuffer cb, const SweepParams& params, PushConstants& push) {
  push.posIn = push.posOut = 0;
  for (int it = 0; it < params.iterations; ++it) {
    push.serial = 0;
    push.held = holdsRotation(push.compliant != 0, it) ? 1 : 0;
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
  push.held = 0;
}

// After the sweeps and the analysis: the pieces' momentum, the velocities,
// the damping's fits (when it damps) and the new positions, into slot 0.
void VulkanSweeper::recordIntegration(VkCommandBuffer cb, const Integration& in, PushConstants& push,
                                      int resultSlot) {
  push.posIn = uint32_t(resultSlot) * push.vertexCount;
  push.analyze = 0;
  computeBarrier(cb);
  push.phase = 2;  // the momentum's partial sums, a work group per chunk
  dispatch(cb, kMotionPipeline, push, m_chunkCount * 64);
  computeBarrier(cb);
  push.phase = 3;  // and per piece
  dispatch(cb, kMotionPipeline, push, in.pieceCount);
  computeBarrier(cb);
  push.phase = 4;
  dispatch(cb, kMotionPipeline, push, push.vertexCount);
  computeBarrier(cb);
  if (push.share > 0.0f) {
    push.phase = 5;
    dispatch(cb, kMotionPipeline, push, push.clusterCount);
    computeBarrier(cb);
  }
  push.phase = 6;
  dispatch(cb, kMotionPipeline, push, push.vertexCount);
  push.phase = 0;
}

// The copies back of a step: its end (integrating: the new positions, slot
// 0, and velocities; else the sweeps' result), the rotations, the
// analysis or its count, and the coloured sweep's corrections L.
void VulkanSweeper::recordReadback(VkCommandBuffer cb, const ClusterSet& cs, std::size_t nv, const SweepParams& params,
                                   bool colored, int resultSlot, const Integration* then) {
  const uint64_t posBytes = nv * sizeof(Vec3f), velBytes = then ? posBytes : 0;
  const uint64_t rotBytes = cs.size() * sizeof(RestQuat);
  // The whole analysis when asked, or (analysisRows false) when the last
  // step had a cluster past analysisAbove (stretch lasts: this one likely
  // has too); else the count of clusters past it (4 bytes) and the rows
  // planned (vulkan_analysis.cpp).
  m_fullAnalysis = params.fullAnalysis || (!params.analysisRows && m_lastAbove);
  planRows(cs, params);
  const uint64_t nc = cs.size();
  const uint64_t analysisBytes = params.analyze && m_fullAnalysis ? nc * 13 * 4 : 0;
  const uint64_t rowBytes = (m_lambdasInStep ? nc : m_rowsIn.size()) * 4 + m_rowsIn.size() * 12 * 4;
  const uint64_t countBytes = params.analyze ? 4 : 0;
  // The coloured sweep's corrections L go on into the contact solve's
  // Gauss-Seidel (contact_stage.cpp), so they come back too.
  const uint64_t lambdaBytes = params.beta != nullptr && colored ? cs.memberCount() * sizeof(Vec3f) : 0;
  const uint64_t vectors = posBytes + velBytes;
  m_countAt = vectors + rotBytes + analysisBytes + rowBytes;
  m_lamAt = m_countAt + countBytes;
  m_mainBytes = m_lamAt + lambdaBytes;
  // Room past the step's own data for the whole analysis, should the step
  // need it (sweep() then copies it, or the rows it lacks, there before
  // anything is taken).
  const uint64_t rest = params.analyze && !m_fullAnalysis ? nc * 13 * 4 : 0;
  m_compute.readback(std::max<uint64_t>(16, m_mainBytes + rest));
  const VkBufferCopy pos{then ? 0 : resultSlot * posBytes, 0, posBytes};
  const VkBufferCopy vel{0, posBytes, velBytes};
  const VkBufferCopy rot{0, vectors, rotBytes};
  const VkBufferCopy ana{0, vectors + rotBytes, analysisBytes};
  const VkBufferCopy count{nc * 13 * 4, m_countAt, countBytes};
  const VkBufferCopy lam{0, m_lamAt, lambdaBytes};
  if (posBytes) vkCmdCopyBuffer(cb, m_compute.buffer(kPositions), m_compute.readbackBuffer(), 1, &pos);
  if (velBytes) vkCmdCopyBuffer(cb, m_compute.buffer(kVelocity), m_compute.readbackBuffer(), 1, &vel);
  if (rotBytes) vkCmdCopyBuffer(cb, m_compute.buffer(kRotations), m_compute.readbackBuffer(), 1, &rot);
  if (analysisBytes) vkCmdCopyBuffer(cb, m_compute.buffer(kAnalysis), m_compute.readbackBuffer(), 1, &ana);
  if (rowBytes) recordRows(cb, cs, vectors + rotBytes);
  if (countBytes) vkCmdCopyBuffer(cb, m_compute.buffer(kAnalysis), m_compute.readbackBuffer(), 1, &count);
  if (lambdaBytes) vkCmdCopyBuffer(cb, m_compute.buffer(kLambda), m_compute.readbackBuffer(), 1, &lam);
}

void VulkanSweeper::record(const ClusterSet& cs, std::size_t nv, const SweepParams& params, bool colored,
                           int resultSlot, const Integration* then) {
  VkCommandBuffer cb = m_device.begin();
  m_recorded = 0;
  recordUploads(cb);
  // The corrections L start every step at 0 (prepareCompliance zeroes the
  // CPU's); the other rings are written before they are read.
  const bool compliant = params.beta != nullptr;
  if (compliant && cs.memberCount() > 0)
    vkCmdFillBuffer(cb, m_compute.buffer(kLambda), 0, cs.memberCount() * sizeof(Vec3f), 0);
  // The analysis counts the clusters past analysisAbove from 0 (fit.comp).
  if (params.analyze) vkCmdFillBuffer(cb, m_compute.buffer(kAnalysis), cs.size() * 13 * 4, 4, 0);
  barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, kCompute, kReadWrite);
  PushConstants push;
  push.clusterCount = uint32_t(cs.size());
  push.vertexCount = uint32_t(nv);
  push.warmIterations = params.warmRotationIterations;
  push.coldIterations = params.coldRotationIterations;
  push.slotCount = uint32_t(cs.memberCount());
  push.compliant = compliant ? 1 : 0;
  push.above = params.analysisAbove;
  if (then) {
    push.pieceCount = then->pieceCount;
    push.gravityX = then->gravity.x;
    push.gravityY = then->gravity.y;
    push.gravityZ = then->gravity.z;
    push.dt = then->dt;
    push.alphaOverDt = then->alphaOverDt;
    push.keep = then->keep;
    push.share = then->damping;
    // Where each vertex starts, before the sweeps overwrite ring slot 0.
    push.phase = 1;
    dispatch(cb, kMotionPipeline, push, push.vertexCount);
    push.phase = 0;
    computeBarrier(cb);
  }
  if (colored)
    recordColored(cb, params, push);
  else
    recordJacobi(cb, params, push);
  if (params.analyze) {
    push.posIn = uint32_t(resultSlot * nv);
    push.analyze = 1;
    dispatch(cb, kFitPipeline, push, push.clusterCount);
  }
  if (then) recordIntegration(cb, *then, push, resultSlot);
  barrier(cb, kCompute, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
  recordReadback(cb, cs, nv, params, colored, resultSlot, then);
  barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
          VK_ACCESS_HOST_READ_BIT);
  m_device.submitAndWait();
  ++m_traffic.submits;
  m_traffic.dispatches += m_recorded;
  m_traffic.downloadBytes += m_mainBytes;
}

}  // namespace csmfrac::gpu
