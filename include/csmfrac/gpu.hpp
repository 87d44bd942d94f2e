// The GPU backend's devices (solver.backend "vulkan", docs/gpu.md): whether
// this build has the backend, and the Vulkan devices it can run on, in the
// order solver.gpu and `--gpu N` count them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "csmfrac/tet_mesh.hpp"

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

// The GPU backend's micro-benchmarks on one mesh (`csmfrac bench --backend
// vulkan`, docs/gpu.md). The mesh is stretched by 20% along x, twisted
// about x and shaken (a fixed seed), and held at its x-min face; its
// clusters are built as a world builds them. Times are medians over
// `repeats` steps after one warm-up step (the first upload).
struct GpuBenchOptions {
  int device = 0;       // of listGpuDevices()
  int iterations = 100;
  int repeats = 5;
  int cpuThreads = 1;   // of the CPU Jacobi sweep timed beside the GPU's
  bool convergence = false;  // also the residual after 1 to 100 iterations of each sweep
};

struct GpuBenchConvergence {
  int iterations = 0;
  // The root-mean-square distance of the members from their clusters'
  // goals R q + c (over member slots; metres), after that many iterations.
  double jacobi = 0.0, chebyshev = 0.0, colored = 0.0;
};

struct GpuBench {
  std::string device;
  std::size_t vertices = 0, tets = 0, clusters = 0, memberSlots = 0;
  int iterations = 0;
  int colors = 0;  // of the coloured sweep (and whether some clusters found none: overflow)
  std::size_t overflow = 0;
  // One step's sweeps and stretch analysis, ms (median).
  double gpuJacobiMs = 0.0, gpuColoredMs = 0.0, cpuJacobiMs = 0.0;
  // A step with no iteration and no analysis: the positions up and the
  // result back, ms, and the bytes each way per step.
  double transferMs = 0.0;
  uint64_t uploadBytesPerStep = 0, downloadBytesPerStep = 0;
  // A local rebuild of the clusters a cut through one cluster's tets
  // touches (rebuildClustersAt at that cluster's members): the clusters
  // rebuilt, the bytes the next step uploads for them, a full re-upload of
  // the set, and that step's time over a transfer-only step (ms).
  std::size_t cutClusters = 0;
  uint64_t cutUploadBytes = 0, fullUploadBytes = 0;
  double cutUploadMs = 0.0;
  // A whole step's work after the handles: the GPU's Jacobi sweeps with the
  // momentum projection, integration and internal damping after them in
  // the same submit (positions and velocities kept on the GPU), against
  // the GPU's sweeps with those three on the CPU (cpuIntegrationMs of it
  // the CPU's part, on cpuThreads); ms (median), and the bytes each way
  // of a step of the first kind once running.
  double gpuStepMs = 0.0, gpuSweepCpuIntegrationMs = 0.0, cpuIntegrationMs = 0.0;
  uint64_t stepUploadBytes = 0, stepDownloadBytes = 0;
  std::vector<GpuBenchConvergence> convergence;
};

// Throws Error(Gpu) where the backend is not built or the device fails.
GpuBench benchGpuSweeps(const TetMesh& mesh, const GpuBenchOptions& options);

}  // namespace csmfrac
