#include "gpu/vulkan_compute.hpp"

#include <algorithm>
#include <utility>

#include "csmfrac/error.hpp"

namespace csmfrac::gpu {

namespace {

// The shaders, compiled by glslc at build time (cmake/EmbedShaders.cmake).
const uint32_t kFitSpirv[] =
#include "fit.spv.inc"
    ;
const uint32_t kGatherSpirv[] =
#include "gather.spv.inc"
    ;
const uint32_t kColoredSpirv[] =
#include "colored.spv.inc"
    ;
const uint32_t kMotionSpirv[] =
#include "motion.spv.inc"
    ;

VkShaderModule makeModule(VkDevice device, const uint32_t* code, std::size_t bytes) {
  VkShaderModuleCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
  info.codeSize = bytes;
  info.pCode = code;
  VkShaderModule module = VK_NULL_HANDLE;
  check(vkCreateShaderModule(device, &info, nullptr, &module), "loading a shader (vkCreateShaderModule)");
  return module;
}

}  // namespace

void barrier(VkCommandBuffer cb, VkPipelineStageFlags from, VkAccessFlags fromAccess, VkPipelineStageFlags to,
             VkAccessFlags toAccess) {
  VkMemoryBarrier b{};
  b.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  b.srcAccessMask = fromAccess;
  b.dstAccessMask = toAccess;
  vkCmdPipelineBarrier(cb, from, to, 0, 1, &b, 0, nullptr, 0, nullptr);
}

ComputeResources::ComputeResources(VulkanDevice& device) : m_device(device) {
  try {
    build();
  } catch (...) {
    destroy();
    throw;
  }
}

void ComputeResources::build() {
  VkDevice d = m_device.device();
  const VkPhysicalDeviceLimits& limits = m_device.limits();
  const uint32_t allowed = std::min(limits.maxPerStageDescriptorStorageBuffers, limits.maxDescriptorSetStorageBuffers);
  if (allowed < kBindingCount)
    throw Error(ErrorKind::Gpu, "GPU backend: the shaders bind " + std::to_string(kBindingCount) +
                                    " storage buffers, and this GPU allows " + std::to_string(allowed));
  std::array<VkDescriptorSetLayoutBinding, kBindingCount> bindings{};
  for (uint32_t i = 0; i < kBindingCount; ++i)
    bindings[i] = {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo setInfo{};
  setInfo.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
  setInfo.bindingCount = kBindingCount;
  setInfo.pBindings = bindings.data();
  check(vkCreateDescriptorSetLayout(d, &setInfo, nullptr, &m_setLayout), "vkCreateDescriptorSetLayout");
  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(PushConstants)};
  VkPipelineLayoutCreateInfo layoutInfo{};
  layoutInfo.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
  layoutInfo.setLayoutCount = 1;
  layoutInfo.pSetLayouts = &m_setLayout;
  layoutInfo.pushConstantRangeCount = 1;
  layoutInfo.pPushConstantRanges = &range;
  check(vkCreatePipelineLayout(d, &layoutInfo, nullptr, &m_layout), "vkCreatePipelineLayout");
  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kBindingCount};
  VkDescriptorPoolCreateInfo poolInfo{};
  poolInfo.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  poolInfo.maxSets = 1;
  poolInfo.poolSizeCount = 1;
  poolInfo.pPoolSizes = &size;
  check(vkCreateDescriptorPool(d, &poolInfo, nullptr, &m_pool), "vkCreateDescriptorPool");
  VkDescriptorSetAllocateInfo alloc{};
  alloc.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  alloc.descriptorPool = m_pool;
  alloc.descriptorSetCount = 1;
  alloc.pSetLayouts = &m_setLayout;
  check(vkAllocateDescriptorSets(d, &alloc, &m_set), "vkAllocateDescriptorSets");
  m_modules[kFitPipeline] = makeModule(d, kFitSpirv, sizeof(kFitSpirv));
  m_modules[kGatherPipeline] = makeModule(d, kGatherSpirv, sizeof(kGatherSpirv));
  m_modules[kColoredPipeline] = makeModule(d, kColoredSpirv, sizeof(kColoredSpirv));
  m_modules[kMotionPipeline] = makeModule(d, kMotionSpirv, sizeof(kMotionSpirv));
  for (int i = 0; i < kPipelineCount; ++i) {
    VkComputePipelineCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
    info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = m_modules[std::size_t(i)];
    info.stage.pName = "main";
    info.layout = m_layout;
    check(vkCreateComputePipelines(d, VK_NULL_HANDLE, 1, &info, nullptr, &m_pipelines[std::size_t(i)]),
          "building a compute pipeline (vkCreateComputePipelines)");
  }
}

ComputeResources::~ComputeResources() { destroy(); }

void ComputeResources::destroy() {
  VkDevice d = m_device.device();
  vkDeviceWaitIdle(d);
  for (DeviceBuffer& b : m_storage) release(b);
  release(m_staging);
  release(m_readback);
  for (VkPipeline& p : m_pipelines)
    if (p) vkDestroyPipeline(d, std::exchange(p, VK_NULL_HANDLE), nullptr);
  for (VkShaderModule& m : m_modules)
    if (m) vkDestroyShaderModule(d, std::exchange(m, VK_NULL_HANDLE), nullptr);
  if (m_pool) vkDestroyDescriptorPool(d, std::exchange(m_pool, VK_NULL_HANDLE), nullptr);
  if (m_layout) vkDestroyPipelineLayout(d, std::exchange(m_layout, VK_NULL_HANDLE), nullptr);
  if (m_setLayout) vkDestroyDescriptorSetLayout(d, std::exchange(m_setLayout, VK_NULL_HANDLE), nullptr);
}

void ComputeResources::allocate(DeviceBuffer& b, VkDeviceSize bytes, bool host) {
  VkDevice d = m_device.device();
  VkBufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  info.size = bytes;
  info.usage = host ? VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT
                    : VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                          VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  check(vkCreateBuffer(d, &info, nullptr, &b.buffer), "vkCreateBuffer");
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(d, b.buffer, &req);
  VkMemoryAllocateInfo alloc{};
  alloc.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  alloc.allocationSize = req.size;
  const VkMemoryPropertyFlags hostFlags = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  alloc.memoryTypeIndex = host ? m_device.memoryType(req.memoryTypeBits, hostFlags | VK_MEMORY_PROPERTY_HOST_CACHED_BIT,
                                                     hostFlags)
                               : m_device.memoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0);
  const std::string what = "allocating " + std::to_string(bytes) + " bytes of GPU memory (vkAllocateMemory)";
  if (!host && faultDue(Fault::OutOfMemory)) check(VK_ERROR_OUT_OF_DEVICE_MEMORY, what.c_str());
  check(vkAllocateMemory(d, &alloc, nullptr, &b.memory), what.c_str());
  check(vkBindBufferMemory(d, b.buffer, b.memory, 0), "vkBindBufferMemory");
  if (host) check(vkMapMemory(d, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
  b.capacity = bytes;
}

void ComputeResources::release(DeviceBuffer& b) {
  VkDevice d = m_device.device();
  if (b.buffer) vkDestroyBuffer(d, b.buffer, nullptr);
  if (b.memory) vkFreeMemory(d, b.memory, nullptr);
  b = DeviceBuffer{};
}

namespace {

// A buffer is made for half as much again as asked (so that the clusters a
// few cuts append fit), grows by half as much again, and is a multiple of
// 256 bytes: the shaders read the byte arrays (pins, flags) a word at a
// time, and a word must not straddle the end.
VkDeviceSize grown(VkDeviceSize capacity, VkDeviceSize bytes, VkDeviceSize minimum, bool headroom) {
  const VkDeviceSize size = std::max({bytes + (headroom ? bytes / 2 : 0), capacity + capacity / 2, minimum});
  return (size + 255) / 256 * 256;
}

}  // namespace

bool ComputeResources::reserve(Binding b, VkDeviceSize bytes) {
  DeviceBuffer& buffer = m_storage[b];
  if (buffer.buffer && buffer.capacity >= bytes) return false;
  if (bytes > m_device.limits().maxStorageBufferRange)
    throw Error(ErrorKind::Gpu, "GPU backend: the mesh needs a buffer of " + std::to_string(bytes) +
                                    " bytes, more than this GPU's maxStorageBufferRange (" +
                                    std::to_string(m_device.limits().maxStorageBufferRange) + ")");
  if (buffer.buffer) ++growths;
  const VkDeviceSize size = grown(buffer.capacity, bytes, minimumBytes, headroom);
  release(buffer);
  allocate(buffer, size, false);
  m_descriptorsStale = true;
  return true;
}

void* ComputeResources::hostBuffer(DeviceBuffer& buffer, VkDeviceSize bytes) {
  if (!buffer.buffer || buffer.capacity < bytes) {
    const VkDeviceSize size = grown(buffer.capacity, bytes, minimumBytes, true);
    release(buffer);
    allocate(buffer, size, true);
  }
  return buffer.mapped;
}

void* ComputeResources::staging(VkDeviceSize bytes) { return hostBuffer(m_staging, bytes); }
void* ComputeResources::readback(VkDeviceSize bytes) { return hostBuffer(m_readback, bytes); }

void ComputeResources::writeDescriptors() {
  std::array<VkDescriptorBufferInfo, kBindingCount> infos{};
  std::array<VkWriteDescriptorSet, kBindingCount> writes{};
  for (uint32_t i = 0; i < kBindingCount; ++i) {
    infos[i] = {m_storage[i].buffer, 0, VK_WHOLE_SIZE};
    writes[i] = VkWriteDescriptorSet{};
    writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    writes[i].dstSet = m_set;
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[i].pBufferInfo = &infos[i];
  }
  vkUpdateDescriptorSets(m_device.device(), kBindingCount, writes.data(), 0, nullptr);
  m_descriptorsStale = false;
}

void ComputeResources::dispatch(VkCommandBuffer cb, Pipeline pipeline, const PushConstants& push, uint32_t items) {
  if (m_descriptorsStale) writeDescriptors();
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, m_pipelines[std::size_t(pipeline)]);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, m_layout, 0, 1, &m_set, 0, nullptr);
  vkCmdPushConstants(cb, m_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(PushConstants), &push);
  constexpr uint32_t kGroup = 64;  // local_size_x of every shader
  const uint64_t groups = (uint64_t(items) + kGroup - 1) / kGroup;
  // Past the device's count in x (at least 65,535 groups, 4.2M items), the
  // groups go on in y; the shaders' invocationIndex() reads them so, and
  // the extra invocations of the last row find no item.
  const uint64_t deviceX = m_device.limits().maxComputeWorkGroupCount[0];
  const uint64_t maxX = groupLimit > 0 ? std::min<uint64_t>(groupLimit, deviceX) : deviceX;
  const uint64_t x = std::min(groups, maxX);
  const uint64_t y = x == 0 ? 1 : (groups + x - 1) / x;
  if (y > m_device.limits().maxComputeWorkGroupCount[1])
    throw Error(ErrorKind::Gpu, "GPU backend: " + std::to_string(items) + " clusters or vertices need " +
                                    std::to_string(groups) + " work groups, more than this GPU dispatches");
  vkCmdDispatch(cb, uint32_t(x), uint32_t(y), 1);
}

}  // namespace csmfrac::gpu
