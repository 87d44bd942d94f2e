// One Vulkan compute device for the GPU backend: the instance, the device
// and its compute queue, one command buffer and a fence. Every Vulkan call
// that fails throws Error(Gpu) naming the call and the result (device lost
// and out of memory in words).
#pragma once

#include <vulkan/vulkan.h>

#include <string>
#include <vector>

#include "gpu/gpu.hpp"

namespace csmfrac::gpu {

// Throws Error(Gpu) "<what>: <result>" unless result is VK_SUCCESS.
void check(VkResult result, const char* what);
std::string resultName(VkResult result);

// Whether the fault injected for tests (gpu.hpp, injectFaultForTests) is
// due at this call of its kind; readFaultPlan reads CSMFRAC_GPU_FAULT once
// (a VulkanDevice does, when it is made).
bool faultDue(Fault kind);
void readFaultPlan();

struct VulkanInstance {
  VkInstance instance = VK_NULL_HANDLE;
  VulkanInstance();  // throws Error(Gpu) when no Vulkan driver starts
  ~VulkanInstance();
  VulkanInstance(const VulkanInstance&) = delete;
  VulkanInstance& operator=(const VulkanInstance&) = delete;
  // Physical devices with a compute queue, in listGpuDevices()'s order.
  std::vector<VkPhysicalDevice> computeDevices() const;
};

DeviceInfo describe(VkPhysicalDevice physical);

class VulkanDevice {
 public:
  explicit VulkanDevice(int index);  // device `index` of computeDevices()
  ~VulkanDevice();
  VulkanDevice(const VulkanDevice&) = delete;
  VulkanDevice& operator=(const VulkanDevice&) = delete;

  VkDevice device() const { return m_device; }
  const DeviceInfo& info() const { return m_info; }
  const VkPhysicalDeviceLimits& limits() const { return m_limits; }
  // A memory type with all of `wanted`, else one with `fallback`.
  uint32_t memoryType(uint32_t typeBits, VkMemoryPropertyFlags wanted, VkMemoryPropertyFlags fallback) const;
  // Starts recording the one command buffer (waits for the last submit first).
  VkCommandBuffer begin();
  // Ends, submits and waits for it.
  void submitAndWait();

 private:
  void open(int index);
  void destroy();
  VulkanInstance m_instance;
  VkPhysicalDeviceLimits m_limits{};
  VkPhysicalDevice m_physical = VK_NULL_HANDLE;
  VkPhysicalDeviceMemoryProperties m_memory{};
  DeviceInfo m_info;
  VkDevice m_device = VK_NULL_HANDLE;
  VkQueue m_queue = VK_NULL_HANDLE;
  VkCommandPool m_pool = VK_NULL_HANDLE;
  VkCommandBuffer m_commands = VK_NULL_HANDLE;
  VkFence m_fence = VK_NULL_HANDLE;
};

}  // namespace csmfrac::gpu
