// The GPU backend (solver.backend "vulkan", docs/gpu.md): the thesis's
// hybrid of chapter 6 on Vulkan compute. The iterations of the Jacobi and
// the coloured Gauss-Seidel sweeps and the stretch analysis run on the
// GPU, and after them the momentum projection, the integration and the
// internal damping too (Integration); handles, contact and fracture stay
// on the CPU. Buffers are sized ahead and grow
// geometrically; clusters die by their valid flag, and after a cut only
// what it appended or changed is uploaded.
//
// Built with -DCSMFRAC_VULKAN=ON (or AUTO where Vulkan and glslc are
// found); without it every entry point here throws Error(Gpu) saying so.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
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
  uint64_t integratedSteps = 0;  // steps the GPU integrated after its sweeps (Integration)
  uint64_t analysisSteps = 0;    // steps whose analysis came back (else only the count past analysisAbove did)
  uint64_t analysisSubmits = 0;  // of those, by a submit of its own (fetchAnalysis)
  uint64_t analysisRows = 0;     // rows of the analysis (a cluster's lambdaMax, normal, stretch, centroid) brought back
  uint64_t uploadBytes = 0;     // everything host -> device
  uint64_t downloadBytes = 0;   // everything device -> host
  uint64_t clusterBytes = 0;    // the part of uploadBytes that was cluster data (after cuts, rebuilds)
  uint64_t clusterUploads = 0;  // steps that uploaded cluster data
  uint64_t fullClusterBytes = 0;  // what re-uploading every cluster array at those steps would have cost
  uint64_t dispatches = 0;
  uint64_t submits = 0;
  uint64_t growths = 0;         // buffer reallocations past the preallocation
};

// The rest of a step after the sweeps (src/world/step.cpp, the momentum and
// integrate stages), given to a sweep to run on the GPU in the same
// command buffer: the sweeps' result p is not read back then; the new
// positions and velocities are, into pos and vel. The GPU keeps both
// between steps, so what goes up is only the blocks the CPU changed since
// (handles, contact, cuts). Not for a step with load shifts in the solve
// or one that relaxes a cut's release (World keeps those on the CPU).
struct Integration {
  std::vector<Vec3f>* pos = nullptr;  // in: where the step starts (= p); out: where it ends
  std::vector<Vec3f>* vel = nullptr;  // in, out
  const std::vector<float>* mass = nullptr;
  const std::vector<Vec3f>* accel = nullptr;     // loads acting after the solve, per vertex
  const std::vector<uint8_t>* valid = nullptr;   // mesh.vertexValid
  const std::vector<uint32_t>* vertexPiece = nullptr;
  uint32_t pieceCount = 0;
  uint64_t pieceVersion = 0;  // differs whenever vertexPiece may have changed
  Vec3f gravity{};
  float dt = 0.0f, alphaOverDt = 0.0f;
  float keep = 1.0f;     // 1 - solver.damping dt, clamped at 0
  float damping = 0.0f;  // the internal damping's share per step (dampingShare)
};

// The sweeps of src/sim/sweep_jacobi.cpp (rigid goals, plain or
// Chebyshev-accelerated) and src/sim/sweep_colored.cpp (rigid goals) on one
// GPU: the same arguments, the same result within float rounding (the GPU's
// sqrt, sin, cos and acos, and its contractions, round differently), and
// bit-identical from run to run.
class Sweeper {
 public:
  virtual ~Sweeper() = default;
  // With `then`, the step's integration follows on the GPU (Integration).
  virtual void sweepJacobi(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                           const SweepParams& params, const Integration* then = nullptr) = 0;
  // `coloring` must be up to date with cs (updateColoring): one dispatch
  // per colour and iteration, the clusters of no colour in one more.
  virtual void sweepColored(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                            const SweepParams& params, const ClusterColoring& coloring,
                            const Integration* then = nullptr) = 0;
  // The last step's analysis, where it stayed on the GPU
  // (SweepParams::fullAnalysis false and no lambdaMax past analysisAbove):
  // one more copy back, into cs. Nothing when it came back already.
  // A cluster a cut made since takes the row of the one it copied its
  // state from (ClusterSet::analysisRow).
  virtual void fetchAnalysis(ClusterSet& cs) = 0;
  // The CPU analysed these clusters since the step (the contact solve): a
  // later fetchAnalysis leaves their rows as the CPU wrote them.
  virtual void keepRows(std::span<const uint32_t> clusters) = 0;
  virtual bool analysisPending() const = 0;
  virtual const Traffic& traffic() const = 0;
  virtual const DeviceInfo& device() const = 0;
};

// A sweeper on device `index` of listGpuDevices(). Throws Error(Gpu) naming
// the device count when there is no such device, or why Vulkan failed.
std::unique_ptr<Sweeper> makeSweeper(int index);

// Test hook for the error paths (tests/gpu/, docs/gpu.md): makes the
// `at`-th Vulkan submit from now on (DeviceLost) or the `at`-th device
// memory allocation (OutOfMemory) fail as a driver reports it, before the
// call is made; one fault, then none. The environment variable
// CSMFRAC_GPU_FAULT=device_lost[@N] or out_of_memory[@N], read when the
// first sweeper is made, does the same for the command-line tool.
enum class Fault { None, DeviceLost, OutOfMemory };
void injectFaultForTests(Fault fault, uint64_t at = 1);

// Test hook: sweepers made from now on make their buffers at least `bytes`
// and without headroom, so that they regrow whenever the set grows (0: the
// default, 4 KiB and half as much again as asked).
void setInitialCapacityForTests(std::size_t bytes);

// Test hook: sweepers made from now on dispatch at most `groups` work
// groups in x (0: the device's limit), so that a small mesh takes the path
// of a dispatch past the device's limit (rows in y).
void setDispatchLimitForTests(uint32_t groups);

// Test hook: sweepers made from now on sum a piece's momentum in chunks of
// at most `vertices` (0: the default, 1024), so that a small mesh takes the
// path of a piece summed by several work groups.
void setMomentumChunkForTests(uint32_t vertices);

}  // namespace csmfrac::gpu
