// The GPU backend's devices (solver.backend "vulkan", docs/gpu.md): whether
// this build has the backend, and the Vulkan devices it can run on, in the
// order solver.gpu and `--gpu N` count them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace csmfrac {

struct GpuDevice {
  std::string name;
  std::string type;    // "discrete", "integrated", "virtual", "cpu" or "other"
  std::string driver;  // the driver's version, as it reports it
  uint32_t apiMajor = 0, apiMinor = 0;
};

// Whether this build has the Vulkan backend (-DCSMFRAC_VULKAN).
bool gpuBackendBuilt();

// The Vulkan devices with a compute queue. Throws Error(Gpu) when Vulkan
// itself cannot start (no loader, no driver) or the build has no backend;
// an empty list means that none computes.
std::vector<GpuDevice> listGpuDevices();

}  // namespace csmfrac
