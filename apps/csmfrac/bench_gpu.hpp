// `csmfrac bench --backend vulkan`'s micro-benchmarks (bench_gpu.cpp).
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

namespace csmfrac::cli {

struct GpuMicroArgs {
  int device = 0;
  int repeats = 5;
  int cpuThreads = 1;
  std::vector<long> gridTets{10000, 100000, 1000000};
};

// Throws Error(Usage) unless their meshes are there (run from the repository root).
void requireMicroMeshes();

// Runs them, prints their tables, and appends one entry per mesh to `report`.
void runGpuMicroBenchmarks(const GpuMicroArgs& args, nlohmann::json& report);

}  // namespace csmfrac::cli
