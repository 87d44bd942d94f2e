// Sub-commands of the csmfrac tool. Each registers its options on the
// CLI11 app and returns the action to run once parsing succeeded.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace csmfrac::cli {

using Action = std::function<int()>;

// Exit status of a command stopped by SIGINT or SIGTERM (128 + SIGINT, as
// shells report it); 2 is a usage error, 1 any other error, and 3 a run
// that turned unstable under --strict.
inline constexpr int kInterruptedStatus = 130;
inline constexpr int kUnstableStatus = 3;

// --size WIDTHxHEIGHT, each side in [minSide, 8192]; throws a Usage error
// naming the text and `example` otherwise.
void parseSizeOption(const std::string& text, int minSide, const char* example, int& width, int& height);

// For a command line CLI11 refused: "unknown command 'runn': did you mean
// 'run'?" or "unknown option '--output': did you mean '--out'?" when a
// command or option is close to what was typed, else "".
std::string didYouMean(const CLI::App& app, int argc, char** argv);

// --backend and --gpu (gpu_command.cpp): shorthands for --set
// solver.backend=... and solver.gpu=... on run, render and view.
struct BackendOptions {
  std::string backend;  // empty: the scene's
  int gpu = -1;         // -1: the scene's
};
void addBackendOptions(CLI::App& cmd, BackendOptions& options);
void appendBackendOverrides(const BackendOptions& options, std::vector<std::string>& overrides);

void addRunCommand(CLI::App& app, Action& action);
void addGpuCommand(CLI::App& app, Action& action);
void addMeshCommands(CLI::App& app, Action& action);
void addBenchCommand(CLI::App& app, Action& action);
void addExportCommand(CLI::App& app, Action& action);
void addRenderCommand(CLI::App& app, Action& action);
void addViewCommand(CLI::App& app, Action& action);

}  // namespace csmfrac::cli
