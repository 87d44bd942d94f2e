// `csmfrac gpu list`: the Vulkan devices the GPU backend can run on, in
// the order solver.gpu and --gpu count them (docs/gpu.md).
#include <cstdio>

#include "commands.hpp"
#include "csmfrac/error.hpp"
#include "csmfrac/gpu.hpp"

namespace csmfrac::cli {

namespace {

int listMain() {
  const std::vector<GpuDevice> devices = listGpuDevices();
  if (devices.empty()) {
    std::printf("Vulkan started, but no device computes (solver.backend \"vulkan\" has nothing to run on)\n");
    return 1;
  }
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const GpuDevice& d = devices[i];
    std::printf("%zu: %s (%s, Vulkan %u.%u, driver %s)%s\n", i, oneLine(d.name).c_str(), d.type.c_str(), d.apiMajor,
                d.apiMinor, oneLine(d.driver).c_str(),
                d.type == "cpu" ? ": a CPU running GPU code (e.g. Mesa's lavapipe): correct, not fast" : "");
  }
  return 0;
}

}  // namespace

void addGpuCommand(CLI::App& app, Action& action) {
  CLI::App* gpu = app.add_subcommand("gpu", "The GPU backend's devices (solver.backend \"vulkan\", docs/gpu.md)");
  gpu->require_subcommand(1);
  CLI::App* list = gpu->add_subcommand("list", "List the Vulkan devices, numbered as solver.gpu and --gpu count them");
  list->callback([&action] { action = [] { return listMain(); }; });
}

// --backend and --gpu on run, render and view: shorthands for --set
// solver.backend=... and solver.gpu=..., validated as the scene file is.
void addBackendOptions(CLI::App& cmd, BackendOptions& options) {
  cmd.add_option("--backend", options.backend, "Where the sweeps run: cpu, vulkan or auto (overrides solver.backend)")
      ->check(CLI::IsMember({"cpu", "vulkan", "auto"}));
  cmd.add_option("--gpu", options.gpu, "The Vulkan device of --backend vulkan or auto (csmfrac gpu list; solver.gpu)")
      ->check(CLI::Range(0, 63));
}

void appendBackendOverrides(const BackendOptions& options, std::vector<std::string>& overrides) {
  if (!options.backend.empty()) overrides.push_back("solver.backend=" + options.backend);
  if (options.gpu >= 0) overrides.push_back("solver.gpu=" + std::to_string(options.gpu));
}

}  // namespace csmfrac::cli
