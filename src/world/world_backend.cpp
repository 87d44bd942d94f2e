// solver.backend: the GPU sweeper a world runs its Jacobi and coloured
// Gauss-Seidel sweeps on, or why it runs on the CPU (docs/gpu.md).
#include "csmfrac/error.hpp"
#include "world/world_state.hpp"

namespace csmfrac {

namespace {

// Whether some cluster is compliant: an object's own modulus, or the
// scene's where no object sets one (or for vertices outside every object).
bool anyModulus(const WorldSettings& settings, std::size_t vertexCount) {
  const double global = settings.material.youngsModulus;
  std::size_t covered = 0;
  for (const ObjectMotion& o : settings.objectMotions) {
    const double own = o.material.youngsModulus >= 0.0 ? o.material.youngsModulus : global;
    if (own > 0.0) return true;
    covered += o.endVertex - o.firstVertex;
  }
  return global > 0.0 && covered < vertexCount;
}

// Why the GPU cannot run these settings ("" where it can).
std::string gpuCannotRun(const WorldSettings& settings, std::size_t vertexCount) {
  if (settings.solver.sweep == SweepType::GaussSeidel)
    return "the GPU runs the \"jacobi\" and \"gauss_seidel_colored\" sweeps, not the sequential \"gauss_seidel\"";
  if (anyModulus(settings, vertexCount))
    return "the GPU runs the rigid model only so far (no material.youngs_modulus)";
  return "";
}

}  // namespace

void World::State::openGpu() {
  sim.gpuOpenTried = true;
  if (settings.solver.backend == Backend::Vulkan) {
    sim.gpu = gpu::makeSweeper(settings.solver.gpu);
    return;
  }
  try {
    sim.gpu = gpu::makeSweeper(settings.solver.gpu);
    sim.gpuFallback.clear();
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Gpu) throw;
    sim.gpuFallback = std::string("solver.backend \"auto\" runs on the CPU: ") + e.what();
  }
}

void World::State::setUpBackend() {
  const SolverSettings& solver = settings.solver;
  if (solver.backend == Backend::Cpu) return;
  const std::string cannot = gpuCannotRun(settings, sim.mesh.vertexCount());
  if (!cannot.empty()) {
    if (solver.backend == Backend::Vulkan) throw Error(ErrorKind::Usage, "solver.backend \"vulkan\": " + cannot);
    // "auto" opens the GPU later if the settings change to what it runs.
    sim.gpuFallback = "solver.backend \"auto\" runs on the CPU: " + cannot;
    return;
  }
  openGpu();
}

// Settings can change live (the viewer's panel, set_live_settings): a
// sweep or model the GPU does not run goes to the CPU for as long as it is
// set, and an "auto" world that started on the CPU opens the GPU (once)
// when they change to what it runs.
bool World::State::sweepsOnGpu() {
  if (settings.solver.backend == Backend::Cpu || settings.solver.sweep == SweepType::GaussSeidel ||
      sim.compliance.enabled())
    return false;
  if (!sim.gpu && !sim.gpuOpenTried && gpuCannotRun(settings, sim.mesh.vertexCount()).empty()) openGpu();
  return sim.gpu != nullptr;
}

BackendReport World::backendReport() const {
  const SimState& sim = m_state->sim;
  BackendReport r;
  r.fallback = sim.gpuFallback;
  if (!sim.gpu) return r;
  const std::string cannot = gpuCannotRun(m_state->settings, sim.mesh.vertexCount());
  if (cannot.empty()) {
    r.backend = "vulkan";
  } else {
    r.fallback = "the sweeps run on the CPU while the settings say so: " + cannot;
  }
  r.device = sim.gpu->device().name;
  const gpu::Traffic& t = sim.gpu->traffic();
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
