#include "gpu/vulkan_device.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <mutex>

#include "csmfrac/error.hpp"

namespace csmfrac::gpu {

std::string resultName(VkResult result) {
  switch (result) {
    case VK_ERROR_DEVICE_LOST: return "the GPU was lost (VK_ERROR_DEVICE_LOST: a driver reset or a hang)";
    case VK_ERROR_OUT_OF_DEVICE_MEMORY: return "out of GPU memory (VK_ERROR_OUT_OF_DEVICE_MEMORY)";
    case VK_ERROR_OUT_OF_HOST_MEMORY: return "out of host memory (VK_ERROR_OUT_OF_HOST_MEMORY)";
    case VK_ERROR_INITIALIZATION_FAILED: return "VK_ERROR_INITIALIZATION_FAILED";
    case VK_ERROR_INCOMPATIBLE_DRIVER:
      return "no Vulkan driver (VK_ERROR_INCOMPATIBLE_DRIVER; install a GPU driver, or mesa-vulkan-drivers for "
             "lavapipe on the CPU)";
    case VK_ERROR_LAYER_NOT_PRESENT: return "VK_ERROR_LAYER_NOT_PRESENT";
    case VK_ERROR_EXTENSION_NOT_PRESENT: return "VK_ERROR_EXTENSION_NOT_PRESENT";
    case VK_ERROR_FEATURE_NOT_PRESENT: return "VK_ERROR_FEATURE_NOT_PRESENT";
    case VK_TIMEOUT: return "VK_TIMEOUT";
    default: return "VkResult " + std::to_string(int(result));
  }
}

void check(VkResult result, const char* what) {
  if (result != VK_SUCCESS) throw Error(ErrorKind::Gpu, std::string("GPU backend: ") + what + ": " + resultName(result));
}

VulkanInstance::VulkanInstance() {
  VkApplicationInfo app{};
  app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
  app.pApplicationName = "csmfrac";
  app.apiVersion = VK_API_VERSION_1_1;
  VkInstanceCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
  info.pApplicationInfo = &app;
  check(vkCreateInstance(&info, nullptr, &instance), "starting Vulkan (vkCreateInstance)");
}

VulkanInstance::~VulkanInstance() {
  if (instance) vkDestroyInstance(instance, nullptr);
}

namespace {

uint32_t computeFamily(VkPhysicalDevice physical) {
  uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &count, families.data());
  for (uint32_t i = 0; i < count; ++i)
    if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) return i;
  return std::numeric_limits<uint32_t>::max();
}

const char* typeName(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

}  // namespace

std::vector<VkPhysicalDevice> VulkanInstance::computeDevices() const {
  uint32_t count = 0;
  check(vkEnumeratePhysicalDevices(instance, &count, nullptr), "listing devices");
  std::vector<VkPhysicalDevice> all(count);
  const VkResult listed = vkEnumeratePhysicalDevices(instance, &count, all.data());
  if (listed != VK_INCOMPLETE) check(listed, "listing devices");
  all.resize(count);
  std::vector<VkPhysicalDevice> out;
  for (VkPhysicalDevice d : all)
    if (computeFamily(d) != std::numeric_limits<uint32_t>::max()) out.push_back(d);
  return out;
}

DeviceInfo describe(VkPhysicalDevice physical) {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical, &props);
  DeviceInfo d;
  d.name = props.deviceName;
  d.type = typeName(props.deviceType);
  d.driver = std::to_string(VK_API_VERSION_MAJOR(props.driverVersion)) + "." +
             std::to_string(VK_API_VERSION_MINOR(props.driverVersion)) + "." +
             std::to_string(VK_API_VERSION_PATCH(props.driverVersion));
  d.apiMajor = VK_API_VERSION_MAJOR(props.apiVersion);
  d.apiMinor = VK_API_VERSION_MINOR(props.apiVersion);
  return d;
}

VulkanDevice::VulkanDevice(int index) {
  readFaultPlan();
  try {
    open(index);
  } catch (...) {
    destroy();
    throw;
  }
}

void VulkanDevice::open(int index) {
  const std::vector<VkPhysicalDevice> devices = m_instance.computeDevices();
  if (devices.empty()) throw Error(ErrorKind::Gpu, "GPU backend: Vulkan found no device that computes");
  if (index < 0 || std::size_t(index) >= devices.size())
    throw Error(ErrorKind::Gpu, "GPU backend: there is no GPU " + std::to_string(index) + " (Vulkan lists " +
                                    std::to_string(devices.size()) + ", numbered from 0; see csmfrac gpu list)");
  m_physical = devices[std::size_t(index)];
  m_info = describe(m_physical);
  if (m_info.apiMajor == 1 && m_info.apiMinor < 1)
    throw Error(ErrorKind::Gpu, "GPU backend: GPU " + std::to_string(index) + " (" + m_info.name +
                                    ") has Vulkan 1.0; the shaders need 1.1");
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(m_physical, &props);
  m_limits = props.limits;
  vkGetPhysicalDeviceMemoryProperties(m_physical, &m_memory);
  const uint32_t family = computeFamily(m_physical);
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue{};
  queue.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
  queue.queueFamilyIndex = family;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;
  VkDeviceCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue;
  check(vkCreateDevice(m_physical, &info, nullptr, &m_device), "opening the device (vkCreateDevice)");
  vkGetDeviceQueue(m_device, family, 0, &m_queue);
  VkCommandPoolCreateInfo pool{};
  pool.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
  pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool.queueFamilyIndex = family;
  check(vkCreateCommandPool(m_device, &pool, nullptr, &m_pool), "vkCreateCommandPool");
  VkCommandBufferAllocateInfo alloc{};
  alloc.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  alloc.commandPool = m_pool;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  check(vkAllocateCommandBuffers(m_device, &alloc, &m_commands), "vkAllocateCommandBuffers");
  VkFenceCreateInfo fence{};
  fence.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  check(vkCreateFence(m_device, &fence, nullptr, &m_fence), "vkCreateFence");
}

VulkanDevice::~VulkanDevice() { destroy(); }

void VulkanDevice::destroy() {
  if (!m_device) return;
  vkDeviceWaitIdle(m_device);
  if (m_fence) vkDestroyFence(m_device, m_fence, nullptr);
  if (m_pool) vkDestroyCommandPool(m_device, m_pool, nullptr);
  vkDestroyDevice(m_device, nullptr);
  m_device = VK_NULL_HANDLE;
}

uint32_t VulkanDevice::memoryType(uint32_t typeBits, VkMemoryPropertyFlags wanted,
                                  VkMemoryPropertyFlags fallback) const {
  for (VkMemoryPropertyFlags flags : {wanted, fallback})
    for (uint32_t i = 0; i < m_memory.memoryTypeCount; ++i)
      if ((typeBits & (1u << i)) && (m_memory.memoryTypes[i].propertyFlags & flags) == flags) return i;
  throw Error(ErrorKind::Gpu, "GPU backend: the device has no memory type for its buffers");
}

VkCommandBuffer VulkanDevice::begin() {
  check(vkResetCommandBuffer(m_commands, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo info{};
  info.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(m_commands, &info), "vkBeginCommandBuffer");
  return m_commands;
}

void VulkanDevice::submitAndWait() {
  check(vkEndCommandBuffer(m_commands), "recording the step (vkEndCommandBuffer)");
  if (faultDue(Fault::DeviceLost)) check(VK_ERROR_DEVICE_LOST, "submitting the step (vkQueueSubmit)");
  VkSubmitInfo submit{};
  submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &m_commands;
  check(vkQueueSubmit(m_queue, 1, &submit, m_fence), "submitting the step (vkQueueSubmit)");
  const VkResult waited = vkWaitForFences(m_device, 1, &m_fence, VK_TRUE, UINT64_MAX);
  if (waited != VK_SUCCESS) {
    // Leave the queue idle and the fence unsignalled, so that a later step
    // (if the device still works) starts clean.
    vkDeviceWaitIdle(m_device);
    vkResetFences(m_device, 1, &m_fence);
    check(waited, "waiting for the step (vkWaitForFences)");
  }
  check(vkResetFences(m_device, 1, &m_fence), "vkResetFences");
}

namespace {

struct FaultPlan {
  std::mutex lock;
  bool environmentRead = false;
  Fault kind = Fault::None;
  uint64_t at = 0, seen = 0;
};
FaultPlan g_fault;

// CSMFRAC_GPU_FAULT=device_lost[@N] | out_of_memory[@N]. A bad value is an
// Error(Gpu) at every sweeper made, as a device that cannot open is.
void readFaultEnvironment() {
  const char* text = std::getenv("CSMFRAC_GPU_FAULT");
  if (!text || !*text) {
    g_fault.environmentRead = true;
    return;
  }
  const std::string value = text;
  const std::size_t atSign = value.find('@');
  const std::string kind = value.substr(0, atSign);
  uint64_t at = 1;
  if (atSign != std::string::npos) {
    const std::string n = value.substr(atSign + 1);
    if (n.empty() || n.size() > 9 || n.find_first_not_of("0123456789") != std::string::npos || std::stoull(n) == 0)
      throw Error(ErrorKind::Gpu, "CSMFRAC_GPU_FAULT: \"" + value + "\": the count after @ must be a whole number from 1");
    at = std::stoull(n);
  }
  if (kind != "device_lost" && kind != "out_of_memory")
    throw Error(ErrorKind::Gpu, "CSMFRAC_GPU_FAULT: \"" + value +
                                      "\" is not device_lost[@N] or out_of_memory[@N] (a test hook; unset it)");
  g_fault.environmentRead = true;
  g_fault.kind = kind == "device_lost" ? Fault::DeviceLost : Fault::OutOfMemory;
  g_fault.at = at;
  g_fault.seen = 0;
}

}  // namespace

void injectFaultForTests(Fault fault, uint64_t at) {
  std::lock_guard<std::mutex> hold(g_fault.lock);
  g_fault.environmentRead = true;  // the test's plan replaces the environment's
  g_fault.kind = fault;
  g_fault.at = std::max<uint64_t>(1, at);
  g_fault.seen = 0;
}

void readFaultPlan() {
  std::lock_guard<std::mutex> hold(g_fault.lock);
  if (!g_fault.environmentRead) readFaultEnvironment();
}

bool faultDue(Fault kind) {
  std::lock_guard<std::mutex> hold(g_fault.lock);
  if (g_fault.kind != kind || ++g_fault.seen < g_fault.at) return false;
  g_fault.kind = Fault::None;
  return true;
}

}  // namespace csmfrac::gpu

namespace csmfrac {

std::vector<GpuDevice> listGpuDevices() {
  gpu::VulkanInstance vk;
  std::vector<GpuDevice> out;
  for (VkPhysicalDevice d : vk.computeDevices()) out.push_back(gpu::describe(d));
  return out;
}

}  // namespace csmfrac
