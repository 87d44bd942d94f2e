// The GPU backend's entry points in a build without Vulkan
// (-DCSMFRAC_VULKAN=OFF, or AUTO where Vulkan or glslc was not found).
#include "csmfrac/error.hpp"
#include "gpu/gpu.hpp"

namespace csmfrac {

namespace {

[[noreturn]] void notBuilt() {
  throw Error(ErrorKind::Gpu,
              "GPU backend: this build of csmfrac has no Vulkan backend (install libvulkan-dev, "
              "mesa-vulkan-drivers and glslc, e.g. with scripts/install-deps.sh, and rebuild with "
              "-DCSMFRAC_VULKAN=ON)");
}

}  // namespace

bool gpuBackendBuilt() { return false; }
std::vector<GpuDevice> listGpuDevices() { notBuilt(); }
GpuBench benchGpuSweeps(const TetMesh&, const GpuBenchOptions&) { notBuilt(); }

namespace gpu {
std::unique_ptr<Sweeper> makeSweeper(int) { notBuilt(); }
void setInitialCapacityForTests(std::size_t) {}
void setDispatchLimitForTests(uint32_t) {}
void setMomentumChunkForTests(uint32_t) {}
void injectFaultForTests(Fault, uint64_t) {}
}  // namespace gpu

}  // namespace csmfrac
