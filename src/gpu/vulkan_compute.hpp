// The GPU side of the Jacobi sweep: its storage buffers (one per binding of
// shaders/shape_match.glsl), the host-visible staging and readback buffers,
// and the compute pipelines (fit.comp, gather.comp, colored.comp, motion.comp) with their
// one descriptor set.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "gpu/vulkan_device.hpp"

namespace csmfrac::gpu {

enum Binding : uint32_t {
  kPositions, kPinned, kOffsets, kMemberVertex, kMemberWeight, kMemberRest, kInvTotalWeight, kInvAqq,
  kRotations, kValid, kWarm, kGoals, kRows, kSlotItems, kAnalysis, kGroupClusters,
  kBeta, kShapeRest, kShapeMoment, kMetric, kGain, kSlotStep, kMemberCluster, kLambda,
  kVelocity, kMass, kAccel, kMotion, kPieceList, kBindingCount
};

// The shaders' push constants (shape_match.glsl, Push), field for field.
struct PushConstants {
  uint32_t clusterCount = 0, vertexCount = 0, posIn = 0, posOut = 0, posOld = 0;
  float omega = 1.0f;
  uint32_t analyze = 0;
  int32_t warmIterations = 0, coldIterations = 0;
  uint32_t groupFirst = 0, groupCount = 0, serial = 0;
  uint32_t compliant = 0, held = 0;
  float relaxation = 1.0f;
  uint32_t lamIn = 0, lamOut = 0, lamOld = 0;
  uint32_t slotCount = 0;
  uint32_t phase = 0, pieceCount = 0;
  float gravityX = 0.0f, gravityY = 0.0f, gravityZ = 0.0f;
  float dt = 0.0f, alphaOverDt = 0.0f, keep = 1.0f, share = 0.0f;
  float above = 0.0f;  // fit.comp's analysis: count the valid clusters whose lambdaMax passes it
};
static_assert(sizeof(PushConstants) <= 128, "Vulkan guarantees 128 bytes of push constants");

// The compute pipelines, in ComputeResources' order.
enum Pipeline : int { kFitPipeline, kGatherPipeline, kColoredPipeline, kMotionPipeline, kPipelineCount };

struct DeviceBuffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize capacity = 0;
  void* mapped = nullptr;  // host-visible buffers only
};

class ComputeResources {
 public:
  explicit ComputeResources(VulkanDevice& device);
  ~ComputeResources();
  ComputeResources(const ComputeResources&) = delete;
  ComputeResources& operator=(const ComputeResources&) = delete;

  // Makes binding b hold at least `bytes`; true when it was reallocated
  // (its contents are then gone). Made with room for half as much again,
  // grown geometrically (1.5x), from at least `minimumBytes`.
  bool reserve(Binding b, VkDeviceSize bytes);
  void* staging(VkDeviceSize bytes);   // mapped, at least `bytes`
  void* readback(VkDeviceSize bytes);  // mapped, at least `bytes`
  VkBuffer buffer(Binding b) const { return m_storage[b].buffer; }
  VkBuffer stagingBuffer() const { return m_staging.buffer; }
  VkBuffer readbackBuffer() const { return m_readback.buffer; }
  VkDeviceSize minimumBytes = 4096;
  bool headroom = true;  // false: made exactly as large as asked (tests of growth)
  uint32_t groupLimit = 0;  // > 0: at most this many work groups in x (tests of split dispatches)
  uint64_t growths = 0;

  // Binds `pipeline` with the set and the push constants, and dispatches
  // one invocation per item: in rows of the device's largest x count (or
  // groupLimit), as many rows in y as it takes.
  void dispatch(VkCommandBuffer cb, Pipeline pipeline, const PushConstants& push, uint32_t items);

 private:
  void build();
  void destroy();
  void allocate(DeviceBuffer& buffer, VkDeviceSize bytes, bool host);
  void release(DeviceBuffer& buffer);
  void* hostBuffer(DeviceBuffer& buffer, VkDeviceSize bytes);  // host-visible, mapped, at least `bytes`
  void writeDescriptors();
  VulkanDevice& m_device;
  std::array<DeviceBuffer, kBindingCount> m_storage{};
  DeviceBuffer m_staging, m_readback;
  bool m_descriptorsStale = true;
  VkDescriptorSetLayout m_setLayout = VK_NULL_HANDLE;
  VkPipelineLayout m_layout = VK_NULL_HANDLE;
  VkDescriptorPool m_pool = VK_NULL_HANDLE;
  VkDescriptorSet m_set = VK_NULL_HANDLE;
  std::array<VkShaderModule, kPipelineCount> m_modules{};
  std::array<VkPipeline, kPipelineCount> m_pipelines{};
};

// Makes writes of one stage visible to reads of the next.
void barrier(VkCommandBuffer cb, VkPipelineStageFlags from, VkAccessFlags fromAccess, VkPipelineStageFlags to,
             VkAccessFlags toAccess);

}  // namespace csmfrac::gpu
