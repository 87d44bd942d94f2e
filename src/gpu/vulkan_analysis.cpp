// The stretch analysis's way back (vulkan_sweeper.hpp; docs/gpu.md, "One
// step"): which of its rows come back with a step, the rows a step finds
// it lacks, and the rest when something asks for it.
//
// A row is a cluster's lambdaMax, crack normal, stretch and centroid (52
// bytes; the buffer holds every lambdaMax, then twelve floats a cluster,
// then the count past analysisAbove). Fracture reads the rows of the
// clusters past analysisAbove (detection, the running crack: its next
// clusters are past the running threshold, which is at least analysisAbove)
// and of the clusters centred at their members (a crack's normal is their
// mean), and the rows of a crack front's clusters (SweepParams::wantedRows).
// So a step brings back the count and the wanted rows; where the count is
// above 0, every lambdaMax and the rows of those clusters too. Those are
// known only after the step, so a step copies the rows the last one needed
// (stretch lasts), and fetches what it lacks in one more submit; the first
// step past (no guess yet) fetches all of it. The rows that stay on the GPU
// come back with fetchAnalysis, except those the CPU analysed since
// (keepRows: the contact solve's).
#include <algorithm>
#include <cstring>
#include <iterator>

#include "gpu/vulkan_sweeper.hpp"

namespace csmfrac::gpu {

namespace {

constexpr uint64_t kRowBytes = 12 * 4;  // a row less its lambdaMax

// Runs of consecutive ids in a sorted list: f(index of the first, first id, length).
template <typename F>
void forRuns(const std::vector<uint32_t>& ids, F&& f) {
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i + 1;
    while (j < ids.size() && ids[j] == ids[j - 1] + 1) ++j;
    f(i, ids[i], uint32_t(j - i));
    i = j;
  }
}

// Cluster c and the valid clusters centred at its members, onto `out`.
void addRing(const ClusterSet& cs, uint32_t c, std::size_t nc, std::vector<uint32_t>& out) {
  out.push_back(c);
  for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) {
    const uint32_t v = cs.memberVertex[s];
    const uint32_t k = v < cs.clusterOfVertex.size() ? cs.clusterOfVertex[v] : kInvalidIndex;
    if (k < nc && cs.valid[k]) out.push_back(k);
  }
}

void sortUnique(std::vector<uint32_t>& ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
}

// The rows fracture reads (the file's comment), by the step's lambdaMax.
void neededRows(const ClusterSet& cs, const float* lambda, std::size_t nc, float above,
                std::span<const uint32_t> wanted, std::vector<uint32_t>& out) {
  out.clear();
  for (uint32_t c = 0; c < nc; ++c)
    if (cs.valid[c] && lambda[c] > above) addRing(cs, c, nc, out);
  for (uint32_t c : wanted)
    if (c < nc) out.push_back(c);
  sortUnique(out);
}

void unpackRow(ClusterSet& cs, uint32_t c, const float* a) {
  cs.crackNormalRest[c] = {a[0], a[1], a[2]};
  cs.stretch[c] = {a[3], a[4], a[5], a[6], a[7], a[8]};
  cs.centroid[c] = {a[9], a[10], a[11]};
}

}  // namespace

// Before the step is recorded: the rows its readback copies. After a step
// with a cluster past analysisAbove, every lambdaMax and the rows that
// step needed; always the wanted rows.
void VulkanSweeper::planRows(const ClusterSet& cs, const SweepParams& params) {
  const std::size_t nc = cs.size();
  m_rowsIn.clear();
  m_missing.clear();
  m_lambdasInStep = params.analyze && !m_fullAnalysis && params.analysisRows && m_lastAbove;
  if (!params.analyze || m_fullAnalysis) return;
  if (m_lambdasInStep)
    for (uint32_t c : m_lastRows)
      if (c < nc) m_rowsIn.push_back(c);
  for (uint32_t c : params.wantedRows)
    if (c < nc) m_rowsIn.push_back(c);
  std::sort(m_rowsIn.begin(), m_rowsIn.end());
  m_rowsIn.erase(std::unique(m_rowsIn.begin(), m_rowsIn.end()), m_rowsIn.end());
}

// The copies of the planned rows into the readback at `at` (reserved):
// the lambdaMax (all, or the rows'), then the rows. Returns their bytes.
uint64_t VulkanSweeper::recordRows(VkCommandBuffer cb, const ClusterSet& cs, uint64_t at) {
  const uint64_t nc = cs.size(), rows = m_rowsIn.size();
  std::vector<VkBufferCopy> copies;
  m_lambdaAt = at;
  if (m_lambdasInStep)
    copies.push_back({0, at, nc * 4});
  else
    forRuns(m_rowsIn, [&](std::size_t i, uint32_t first, uint32_t count) {
      copies.push_back({uint64_t(first) * 4, at + i * 4, uint64_t(count) * 4});
    });
  m_rowsAt = at + (m_lambdasInStep ? nc : rows) * 4;
  forRuns(m_rowsIn, [&](std::size_t i, uint32_t first, uint32_t count) {
    copies.push_back({(nc + 12 * uint64_t(first)) * 4, m_rowsAt + i * kRowBytes, uint64_t(count) * kRowBytes});
  });
  if (!copies.empty())
    vkCmdCopyBuffer(cb, m_compute.buffer(kAnalysis), m_compute.readbackBuffer(), uint32_t(copies.size()),
                    copies.data());
  return m_rowsAt + rows * kRowBytes - at;
}

// After the step's submit, where a cluster passed analysisAbove and every
// lambdaMax came: the rows fracture needs that the step did not copy, in
// one more submit (into the readback past the step's own data), and the
// guess for the next step.
void VulkanSweeper::fetchMissingRows(const ClusterSet& cs, const SweepParams& params) {
  const std::size_t nc = cs.size();
  const float* lambda = reinterpret_cast<const float*>(static_cast<const uint8_t*>(m_compute.readback(0)) + m_lambdaAt);
  std::vector<uint32_t> needed;
  neededRows(cs, lambda, nc, params.analysisAbove, params.wantedRows, needed);
  // The next step copies these and the ring round them: the stretch
  // spreads from step to step, and a row the guess misses costs a submit.
  m_lastRows.clear();
  for (uint32_t c : needed) addRing(cs, c, nc, m_lastRows);
  sortUnique(m_lastRows);
  m_missing.clear();
  if (m_restInStep) return;  // it came whole
  std::set_difference(needed.begin(), needed.end(), m_rowsIn.begin(), m_rowsIn.end(), std::back_inserter(m_missing));
  if (m_missing.empty()) return;
  std::vector<VkBufferCopy> copies;
  forRuns(m_missing, [&](std::size_t i, uint32_t first, uint32_t count) {
    copies.push_back({(nc + 12 * uint64_t(first)) * 4, m_mainBytes + i * kRowBytes, uint64_t(count) * kRowBytes});
  });
  VkCommandBuffer cb = m_device.begin();
  vkCmdCopyBuffer(cb, m_compute.buffer(kAnalysis), m_compute.readbackBuffer(), uint32_t(copies.size()),
                  copies.data());
  barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
          VK_ACCESS_HOST_READ_BIT);
  m_device.submitAndWait();
}

// The step's rows into cs (readBack): the lambdaMax (every one where a
// cluster passed analysisAbove; else the rows', and the others read
// min(1, analysisAbove)), the rows copied and the rows fetched after.
void VulkanSweeper::unpackRows(ClusterSet& cs, const SweepParams& params, const uint8_t* base) {
  const std::size_t nc = cs.size();
  const float* lambda = reinterpret_cast<const float*>(base + m_lambdaAt);
  const float* rows = reinterpret_cast<const float*>(base + m_rowsAt);
  const float* fetched = reinterpret_cast<const float*>(base + m_mainBytes);
  m_fresh.assign(nc, 0);
  if (m_lastAbove) {
    for (std::size_t c = 0; c < nc; ++c)
      if (cs.valid[c]) cs.lambdaMax[c] = lambda[c];
  } else {
    const float quiet = std::min(1.0f, params.analysisAbove);
    for (std::size_t c = 0; c < nc; ++c)
      if (cs.valid[c]) cs.lambdaMax[c] = quiet;
    for (std::size_t i = 0; i < m_rowsIn.size(); ++i)
      if (cs.valid[m_rowsIn[i]]) cs.lambdaMax[m_rowsIn[i]] = lambda[m_lambdasInStep ? m_rowsIn[i] : i];
  }
  for (std::size_t i = 0; i < m_rowsIn.size(); ++i)
    if (cs.valid[m_rowsIn[i]]) unpackRow(cs, m_rowsIn[i], rows + 12 * i), m_fresh[m_rowsIn[i]] = 1;
  for (std::size_t i = 0; i < m_missing.size(); ++i)
    if (cs.valid[m_missing[i]]) unpackRow(cs, m_missing[i], fetched + 12 * i), m_fresh[m_missing[i]] = 1;
  m_traffic.analysisRows += m_rowsIn.size() + m_missing.size();
  m_stepCounted = m_lastAbove;
  if (m_stepCounted) ++m_traffic.analysisSteps;
  m_analysisPending = false;
  for (std::size_t c = 0; c < nc && !m_analysisPending; ++c) m_analysisPending = cs.valid[c] && !m_fresh[c];
  m_analysisBuild = cs.buildId;
  m_analysisClusters = nc;
}

// The analysis of the first `count` clusters as fit.comp lays it out, into
// the rows the CPU does not hold yet (all after a step that brought it
// whole, which resets m_fresh first).
void VulkanSweeper::unpackAnalysis(ClusterSet& cs, const float* analysis, std::size_t count) {
  if (!m_stepCounted) ++m_traffic.analysisSteps;  // a step counts once, its rows and a fetch of the rest
  m_stepCounted = true;
  m_fresh.resize(std::max(m_fresh.size(), count), 0);
  const float* a = analysis + count;
  for (std::size_t c = 0; c < count; ++c, a += 12) {
    if (!cs.valid[c] || m_fresh[c]) continue;
    cs.lambdaMax[c] = analysis[c];
    unpackRow(cs, uint32_t(c), a);
    m_fresh[c] = 1;
  }
  m_traffic.analysisRows += count;
}

// The rows the CPU does not hold of the last step's analysis, in one more
// submit. A cluster takes the row its state came from (analysisRow: its
// own, or through a cut or a rebuild its parent's, which the GPU holds
// until the next step), unless that row was on the CPU already, as its
// copy then is.
void VulkanSweeper::fetchAnalysis(ClusterSet& cs) {
  if (!m_analysisPending) return;
  m_analysisPending = false;
  const uint64_t nc = m_analysisClusters;
  if (nc == 0) return;
  try {
    copyAnalysis(nc, 0);
  } catch (...) {
    forgetAll();
    throw;
  }
  countAnalysisSubmit(nc);
  if (!m_stepCounted) ++m_traffic.analysisSteps;
  m_stepCounted = true;
  m_traffic.analysisRows += nc;
  const float* analysis = static_cast<const float*>(m_compute.readback(0));
  m_fresh.resize(nc, 0);
  for (std::size_t n = 0; n < cs.size() && n < cs.analysisRow.size(); ++n) {
    const uint32_t k = cs.analysisRow[n];
    if (!cs.valid[n] || k >= nc || m_fresh[k]) continue;
    cs.lambdaMax[n] = analysis[k];
    unpackRow(cs, uint32_t(n), analysis + nc + 12 * uint64_t(k));
  }
  std::fill(m_fresh.begin(), m_fresh.end(), 1);
}

void VulkanSweeper::keepRows(std::span<const uint32_t> clusters) {
  for (uint32_t c : clusters)
    if (c < m_fresh.size()) m_fresh[c] = 1;
}

// The analysis of `nc` clusters into the readback buffer at `at`, in a
// submit of its own.
void VulkanSweeper::copyAnalysis(uint64_t nc, uint64_t at) {
  const uint64_t bytes = nc * 13 * 4;
  m_compute.readback(at + bytes);
  VkCommandBuffer cb = m_device.begin();
  const VkBufferCopy all{0, at, bytes};
  vkCmdCopyBuffer(cb, m_compute.buffer(kAnalysis), m_compute.readbackBuffer(), 1, &all);
  barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
          VK_ACCESS_HOST_READ_BIT);
  m_device.submitAndWait();
}

void VulkanSweeper::countAnalysisSubmit(uint64_t nc) {
  ++m_traffic.submits;
  ++m_traffic.analysisSubmits;
  m_traffic.downloadBytes += nc * 13 * 4;
}

// Whether a valid cluster's lambdaMax passed analysisAbove in the step just
// run: fit.comp's count, in the step's readback.
bool VulkanSweeper::anyPast() {
  uint32_t count = 0;
  std::memcpy(&count, static_cast<const uint8_t*>(m_compute.readback(0)) + m_countAt, 4);
  return count > 0;
}

}  // namespace csmfrac::gpu
