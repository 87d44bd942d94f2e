// solver.backend: the GPU sweeper a world runs its Jacobi sweeps on, or
// why it runs on the CPU (docs/gpu.md).
#include "csmfrac/error.hpp"
#include "world/world_state.hpp"

namespace csmfrac {

namespace {

bool anyModulus(const WorldSettings& settings) {
  bool compliant = settings.material.youngsModulus > 0.0;
  for (const ObjectMotion& o : settings.objectMotions) compliant = compliant || o.material.youngsModulus > 0.0;
  return compliant;
}

// Why the GPU cannot run these settings ("" where it can).
std::string gpuCannotRun(const WorldSettings& settings) {
  if (settings.solver.sweep != SweepType::Jacobi)
    return std::string("the GPU runs the \"jacobi\" sweep only so far, not \"") + toString(settings.solver.sweep) +
           "\"";
  if (anyModulus(settings)) return "the GPU runs the rigid model only so far (no material.youngs_modulus)";
  return "";
}

}  // namespace

void World::State::setUpBackend() {
  const SolverSettings& solver = settings.solver;
  if (solver.backend == Backend::Cpu) return;
  const std::string cannot = gpuCannotRun(settings);
  if (solver.backend == Backend::Vulkan) {
    if (!cannot.empty()) throw Error(ErrorKind::Usage, "solver.backend \"vulkan\": " + cannot);
    sim.gpu = gpu::makeJacobiSweeper(solver.gpu);
    return;
  }
  if (!cannot.empty()) {
    sim.gpuFallback = "solver.backend \"auto\" runs on the CPU: " + cannot;
    return;
  }
  try {
    sim.gpu = gpu::makeJacobiSweeper(solver.gpu);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Gpu) throw;
    sim.gpuFallback = std::string("solver.backend \"auto\" runs on the CPU: ") + e.what();
  }
}

BackendReport World::backendReport() const {
  const SimState& sim = m_state->sim;
  BackendReport r;
  r.fallback = sim.gpuFallback;
  if (!sim.gpu) return r;
  const gpu::Traffic& t = sim.gpu->traffic();
  r.backend = "vulkan";
  r.device = sim.gpu->device().name;
  r.steps = t.steps;
  r.uploadBytes = t.uploadBytes;
  r.downloadBytes = t.downloadBytes;
  r.clusterBytes = t.clusterBytes;
  r.clusterUploads = t.clusterUploads;
  r.fullClusterBytes = t.fullClusterBytes;
  r.dispatches = t.dispatches;
  r.submits = t.submits;
  r.growths = t.growths;
  return r;
}

}  // namespace csmfrac
