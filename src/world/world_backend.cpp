// solver.backend: the GPU sweeper a world runs its Jacobi and coloured
// Gauss-Seidel sweeps on, or why it runs on the CPU (docs/gpu.md).
#include "csmfrac/error.hpp"
#include "world/world_state.hpp"

namespace csmfrac {

namespace {

// Whether the GPU runs these settings' sweep (all but the sequential one),
// and why not where it does not.
bool gpuRunsSweep(const WorldSettings& settings) { return settings.solver.sweep != SweepType::GaussSeidel; }
std::string gpuCannotRun(const WorldSettings& settings) {
  if (gpuRunsSweep(settings)) return "";
  return "the GPU runs the \"jacobi\" and \"gauss_seidel_colored\" sweeps, not the sequential \"gauss_seidel\"";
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
  const std::string cannot = gpuCannotRun(settings);
  if (!cannot.empty()) {
    if (solver.backend == Backend::Vulkan) throw Error(ErrorKind::Usage, "solver.backend \"vulkan\": " + cannot);
    // "auto" opens the GPU later if the settings change to what it runs.
    sim.gpuFallback = "solver.backend \"auto\" runs on the CPU: " + cannot;
    return;
  }
  openGpu();
}

// Settings can change live (the viewer's panel, set_live_settings): the
// sequential sweep, which the GPU does not run, goes to the CPU for as long
// as it is set, and an "auto" world that started on the CPU opens the GPU (once)
// when they change to what it runs.
// (An "auto" world not opened yet started on the sequential sweep, the only
// reason setUpBackend waits; its fallback already says so.)
bool World::State::sweepsOnGpu() {
  const bool runs = settings.solver.backend != Backend::Cpu && gpuRunsSweep(settings);
  if (runs && !sim.gpu && !sim.gpuOpenTried) openGpu();
  sim.sweptOnGpu = runs && sim.gpu;
  return sim.sweptOnGpu;
}

BackendReport World::backendReport() const {
  const SimState& sim = m_state->sim;
  BackendReport r;
  r.fallback = sim.gpuFallback;
  if (!sim.gpu) return r;
  // Where the last step's sweeps ran; the figures are the GPU's since the
  // world was made.
  if (sim.sweptOnGpu || m_state->steps == 0) {
    r.backend = "vulkan";
  } else {
    const std::string why = gpuCannotRun(m_state->settings);
    r.fallback = "the last step swept on the CPU" + (why.empty() ? std::string() : ": " + why);
  }
  r.device = sim.gpu->device().name;
  const gpu::Traffic& t = sim.gpu->traffic();
  r.steps = t.steps;
  r.uploadBytes = t.uploadBytes;
  r.downloadBytes = t.downloadBytes;
  r.clusterBytes = t.clusterBytes;
  r.clusterUploads = t.clusterUploads;
  r.integratedSteps = t.integratedSteps;
  r.analysisSteps = t.analysisSteps;
  r.analysisSubmits = t.analysisSubmits;
  r.analysisRows = t.analysisRows;
  r.fullClusterBytes = t.fullClusterBytes;
  r.dispatches = t.dispatches;
  r.submits = t.submits;
  r.growths = t.growths;
  return r;
}

}  // namespace csmfrac
