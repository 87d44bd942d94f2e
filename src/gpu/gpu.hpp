// The GPU backend (solver.backend "vulkan", docs/gpu.md): the thesis's
// hybrid of chapter 6 on Vulkan compute. The Jacobi sweep's iterations and
// the stretch analysis run on the GPU; handles, integration, contact and
// fracture stay on the CPU. Buffers are sized ahead and grow
// geometrically; clusters die by their valid flag, and after a cut only
// what it appended or changed is uploaded.
//
// Built with -DCSMFRAC_VULKAN=ON (or AUTO where Vulkan and glslc are
// found); without it every entry point here throws Error(Gpu) saying so.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/mat3.hpp"
#include "csmfrac/gpu.hpp"
#include "sim/clusters.hpp"
#include "sim/sweeps.hpp"

namespace csmfrac::gpu {

// The devices and whether the backend is built: include/csmfrac/gpu.hpp.
using DeviceInfo = GpuDevice;

// What crossed the bus, counted since the sweeper was made.
struct Traffic {
  uint64_t steps = 0;
  uint64_t uploadBytes = 0;     // everything host -> device
  uint64_t downloadBytes = 0;   // everything device -> host
  uint64_t clusterBytes = 0;    // the part of uploadBytes that was cluster data (after cuts, rebuilds)
  uint64_t clusterUploads = 0;  // steps that uploaded cluster data
  uint64_t fullClusterBytes = 0;  // what re-uploading every cluster array at those steps would have cost
  uint64_t dispatches = 0;
  uint64_t submits = 0;
  uint64_t growths = 0;         // buffer reallocations past the preallocation
};

// The Jacobi sweep of src/sim/sweep_jacobi.cpp (rigid goals, plain or
// Chebyshev-accelerated) on one GPU: the same arguments, the same result
// within float rounding (the GPU's sqrt, sin, cos and acos, and its
// contractions, round differently), and bit-identical from run to run.
class JacobiSweeper {
 public:
  virtual ~JacobiSweeper() = default;
  virtual void sweep(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                     const SweepParams& params) = 0;
  virtual const Traffic& traffic() const = 0;
  virtual const DeviceInfo& device() const = 0;
};

// A sweeper on device `index` of listGpuDevices(). Throws Error(Gpu) naming
// the device count when there is no such device, or why Vulkan failed.
std::unique_ptr<JacobiSweeper> makeJacobiSweeper(int index);

// Test hook: sweepers made from now on make their buffers at least `bytes`
// and without headroom, so that they regrow whenever the set grows (0: the
// default, 4 KiB and half as much again as asked).
void setInitialCapacityForTests(std::size_t bytes);

}  // namespace csmfrac::gpu
