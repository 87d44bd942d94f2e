// What one step uploads, gathered on the host before it is recorded: byte
// ranges of host arrays bound for ranges of the GPU's buffers. Arrays the
// GPU mirrors are compared with a shadow of what it holds, in blocks, so
// that only what changed travels. Host-only (no Vulkan): tested alone.
#pragma once

#include <cstdint>
#include <algorithm>
#include <cstring>
#include <vector>

namespace csmfrac::gpu {

struct UploadRegion {
  uint32_t binding = 0;
  uint64_t dstOffset = 0;
  uint64_t srcOffset = 0;  // into UploadPlan::bytes
  uint64_t size = 0;
};

struct UploadPlan {
  std::vector<uint8_t> bytes;
  std::vector<UploadRegion> regions;

  void clear() {
    bytes.clear();
    regions.clear();
  }
  // `size` bytes at `src` go to `dstOffset` of `binding`.
  void add(uint32_t binding, uint64_t dstOffset, const void* src, uint64_t size) {
    if (size == 0) return;
    const uint64_t at = bytes.size();
    bytes.resize(at + size);
    std::memcpy(bytes.data() + at, src, size);
    regions.push_back({binding, dstOffset, at, size});
  }
  uint64_t total() const { return bytes.size(); }
};

// The block size of shadow comparisons: a changed byte uploads its block.
inline constexpr uint64_t kDiffBlock = 256;

// Adds to `plan` the blocks of `now` (size bytes) that differ from
// `shadow`, merged into runs, and makes shadow equal to now. A shadow
// shorter than now counts its missing tail as changed; a longer one is cut.
inline void addChanged(UploadPlan& plan, uint32_t binding, const void* now, uint64_t size, std::vector<uint8_t>& shadow) {
  const uint8_t* src = static_cast<const uint8_t*>(now);
  const uint64_t known = std::min<uint64_t>(shadow.size(), size);
  shadow.resize(size);
  uint64_t runStart = 0;
  bool inRun = false;
  for (uint64_t at = 0; at < size; at += kDiffBlock) {
    const uint64_t len = std::min(kDiffBlock, size - at);
    const bool changed = at + len > known || std::memcmp(src + at, shadow.data() + at, len) != 0;
    if (changed && !inRun) runStart = at;
    if (!changed && inRun) plan.add(binding, runStart, src + runStart, at - runStart);
    inRun = changed;
  }
  if (inRun) plan.add(binding, runStart, src + runStart, size - runStart);
  if (size > 0) std::memcpy(shadow.data(), src, size);
}

}  // namespace csmfrac::gpu
