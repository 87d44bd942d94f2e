// `csmfrac bench --backend vulkan`: the GPU backend's micro-benchmarks
// (csmfrac/gpu.hpp, benchGpuSweeps) on cube494 and on grids of about 10k,
// 100k and 1M tets: one step's sweeps on the GPU (Jacobi and coloured
// Gauss-Seidel) beside the CPU's Jacobi, what crosses the bus per step and
// per cut, and on cube494 each sweep's convergence.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "bench_gpu.hpp"
#include "csmfrac/error.hpp"
#include "csmfrac/generators.hpp"
#include "csmfrac/gpu.hpp"
#include "csmfrac/mesh_io.hpp"

namespace csmfrac::cli {

namespace {

struct MicroMesh {
  std::string name;
  TetMesh mesh;
  int iterations;
};

// A cube of n^3 cells (6 tets each) closest to `tets` tetrahedra.
MicroMesh gridOf(long tets) {
  const int n = std::max(1, int(std::lround(std::cbrt(double(tets) / 6.0))));
  MicroMesh m{"grid " + std::to_string(n) + "^3", buildTetMesh(makeGridBox({0, 0, 0}, {1, 1, 1}, n, n, n), 1000.0),
              10};
  return m;
}

nlohmann::json jsonOf(const std::string& name, const GpuBench& b) {
  nlohmann::json conv = nlohmann::json::array();
  for (const GpuBenchConvergence& c : b.convergence)
    conv.push_back({{"iterations", c.iterations}, {"jacobi", c.jacobi}, {"jacobi_chebyshev", c.chebyshev},
                    {"gauss_seidel_colored", c.colored}});
  nlohmann::json j = {{"benchmark", "gpu_sweep"},
                      {"mesh", name},
                      {"device", b.device},
                      {"vertices", b.vertices},
                      {"tets", b.tets},
                      {"clusters", b.clusters},
                      {"member_slots", b.memberSlots},
                      {"iterations", b.iterations},
                      {"colors", b.colors},
                      {"overflow_clusters", b.overflow},
                      {"gpu_jacobi_ms", b.gpuJacobiMs},
                      {"gpu_colored_ms", b.gpuColoredMs},
                      {"cpu_jacobi_ms", b.cpuJacobiMs},
                      {"transfer_ms", b.transferMs},
                      {"upload_bytes_per_step", b.uploadBytesPerStep},
                      {"download_bytes_per_step", b.downloadBytesPerStep},
                      {"cut_clusters", b.cutClusters},
                      {"cut_upload_bytes", b.cutUploadBytes},
                      {"full_upload_bytes", b.fullUploadBytes},
                      {"cut_upload_ms", b.cutUploadMs},
                      {"gpu_step_ms", b.gpuStepMs},
                      {"gpu_sweep_cpu_integration_ms", b.gpuSweepCpuIntegrationMs},
                      {"cpu_integration_ms", b.cpuIntegrationMs},
                      {"step_upload_bytes", b.stepUploadBytes},
                      {"step_download_bytes", b.stepDownloadBytes}};
  if (!conv.empty()) j["convergence"] = conv;
  return j;
}

void printMicro(const std::vector<std::pair<std::string, GpuBench>>& rows, int cpuThreads) {
  if (rows.empty()) return;
  std::printf("\nGPU micro-benchmarks on %s (one step: the sweeps and the stretch analysis; ms, median)\n",
              rows.front().second.device.c_str());
  std::printf("%-12s %9s %9s %5s %8s %8s %8s %8s %9s %9s %8s %12s\n", "mesh", "vertices", "tets", "iters", "jacobi",
              "colored", "cpu jac", "colors", "up B/st", "down B/st", "xfer ms", "cut B/full B");
  for (const auto& [name, b] : rows)
    std::printf("%-12s %9zu %9zu %5d %8.2f %8.2f %8.2f %8d %9llu %9llu %8.2f %5llu/%llu\n", name.c_str(), b.vertices,
                b.tets, b.iterations, b.gpuJacobiMs, b.gpuColoredMs, b.cpuJacobiMs, b.colors,
                (unsigned long long)b.uploadBytesPerStep, (unsigned long long)b.downloadBytesPerStep, b.transferMs,
                (unsigned long long)b.cutUploadBytes, (unsigned long long)b.fullUploadBytes);
  std::printf("cpu jac: the CPU's Jacobi sweep on %d thread%s; xfer: a step with no iteration (positions up, result "
              "back); cut: the upload after one cluster's members are rebuilt, against the whole set\n",
              cpuThreads, cpuThreads == 1 ? "" : "s");
  std::printf("\nA whole step (sweeps, momentum, integration, damping; ms, median)\n");
  std::printf("%-12s %10s %10s %10s %10s %10s\n", "mesh", "all gpu", "gpu + cpu", "cpu part", "up B/st", "down B/st");
  for (const auto& [name, b] : rows)
    std::printf("%-12s %10.2f %10.2f %10.2f %10llu %10llu\n", name.c_str(), b.gpuStepMs, b.gpuSweepCpuIntegrationMs,
                b.cpuIntegrationMs, (unsigned long long)b.stepUploadBytes, (unsigned long long)b.stepDownloadBytes);
  std::printf("all gpu: the integration after the sweeps in the same submit, positions and velocities kept there; "
              "gpu + cpu: the sweeps on the GPU, the rest on the CPU (cpu part)\n");
  for (const auto& [name, b] : rows) {
    if (b.convergence.empty()) continue;
    std::printf("\nConvergence on %s: RMS distance of the members from their goals (m) after k iterations\n",
                name.c_str());
    std::printf("%5s %12s %12s %12s\n", "k", "jacobi", "chebyshev", "colored GS");
    for (const GpuBenchConvergence& c : b.convergence)
      std::printf("%5d %12.3e %12.3e %12.3e\n", c.iterations, c.jacobi, c.chebyshev, c.colored);
  }
}

}  // namespace

constexpr const char* kCube = "data/cube494.node";

void requireMicroMeshes() {
  if (!std::filesystem::exists(kCube))
    throw Error(ErrorKind::Usage, std::string(kCube) + ": not found; run `csmfrac bench --backend vulkan` from the "
                                                       "repository root");
}

void runGpuMicroBenchmarks(const GpuMicroArgs& args, nlohmann::json& report) {
  requireMicroMeshes();
  std::vector<MicroMesh> meshes;
  const std::string cube = kCube;
  meshes.push_back({"cube494", buildTetMesh(readMeshFile(cube), 1000.0), 100});
  for (long tets : args.gridTets) meshes.push_back(gridOf(tets));
  std::vector<std::pair<std::string, GpuBench>> rows;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const MicroMesh& m = meshes[i];
    std::fprintf(stderr, "csmfrac bench: GPU [%zu/%zu] %s, %zu tets, %d iterations\n", i + 1, meshes.size(),
                 m.name.c_str(), m.mesh.tetCount(), m.iterations);
    GpuBenchOptions o;
    o.device = args.device;
    o.iterations = m.iterations;
    o.repeats = args.repeats;
    o.cpuThreads = args.cpuThreads;
    o.convergence = i == 0;
    rows.emplace_back(m.name, benchGpuSweeps(m.mesh, o));
    report.push_back(jsonOf(m.name, rows.back().second));
  }
  printMicro(rows, args.cpuThreads);
}

}  // namespace csmfrac::cli
