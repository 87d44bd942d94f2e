// `csmfrac run SCENE`: simulate a scene and write its output directory.
#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "csmfrac/error.hpp"
#include "csmfrac/run.hpp"
#include "progress_bar.hpp"

namespace csmfrac::cli {

namespace {

struct RunArgs {
  std::string scene;
  std::string out;
  int frames = 0;
  int threads = 0;
  BackendOptions backend;
  std::vector<std::string> sets;
  bool quiet = false;
  bool strict = false;
};

int runMain(const RunArgs& args) {
  std::vector<std::string> overrides = args.sets;
  // --frames and --threads are shorthands for --set, so they are validated
  // by the same rules as the scene file.
  if (args.frames > 0) overrides.push_back("frames=" + std::to_string(args.frames));
  if (args.threads > 0) overrides.push_back("solver.threads=" + std::to_string(args.threads));
  appendBackendOverrides(args.backend, overrides);
  Scene scene = loadScene(args.scene, overrides);

  ProgressBar progress(!args.quiet);
  RunOptions options;
  options.outDir = args.out;
  options.onFrame = [&](int frame, int frames) { progress.update(frame, frames); };
  // Shown even with --quiet: a run that blew up must say so.
  options.onWarning = [&](const std::string& warning) {
    progress.finish();  // the warning on a line of its own; the bar goes on below
    std::fprintf(stderr, "csmfrac: warning: %s\n", csmfrac::oneLine(scene.path + ": " + warning).c_str());
  };
  RunSummary s = runScene(scene, options);
  progress.finish();
  if (s.interrupted) {
    std::fprintf(stderr, "csmfrac: %s: interrupted after frame %d; summary.json in %s says so\n",
                 csmfrac::oneLine(scene.path).c_str(), s.frames, csmfrac::oneLine(s.outputDir).c_str());
    return kInterruptedStatus;
  }
  if (s.reorientedTets > 0)
    std::fprintf(stderr, "csmfrac: note: %s: %zu inverted tets in the mesh were re-oriented\n",
                 csmfrac::oneLine(scene.path).c_str(), s.reorientedTets);

  if (!args.quiet) {
    std::printf("csmfrac: %s: %d frames simulated, %d written to %s (frames/, series.pvd, summary.json, timings.csv)\n",
                csmfrac::oneLine(s.scene).c_str(), s.frames, s.framesWritten, csmfrac::oneLine(s.outputDir).c_str());
    std::printf("  %zu vertices, %zu tets, %zu clusters, %u piece%s, %llu fracture events\n", s.vertices, s.tets,
                s.clusters, s.pieces, s.pieces == 1 ? "" : "s", static_cast<unsigned long long>(s.fractureEvents));
    std::printf("  %.3f ms/frame mean (p95 %.3f, max %.3f), %.3f before first fracture; rest volume %.6g -> %.6g\n",
                s.msPerFrame.mean, s.msPerFrame.p95, s.msPerFrame.max, s.msPerFrameBeforeFirstFracture,
                s.restVolumeInitial, s.restVolumeFinal);
  }
  return args.strict && s.health.unstableFrame != 0 ? kUnstableStatus : 0;
}

}  // namespace

void addRunCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand("run", "Simulate a scene and write frames, summary.json and timings.csv");
  run->add_option("scene", args->scene, "Scene file (JSON, see docs/scenes.md)")->required();
  run->add_option("--out,-o", args->out, "Output directory (default: the scene's output.dir)");
  run->add_option("--frames", args->frames, "Number of frames (overrides the scene)")->check(CLI::Range(1, 10000000));
  run->add_option("--threads", args->threads, "Worker threads (overrides solver.threads)")->check(CLI::Range(1, 256));
  addBackendOptions(*run, args->backend);
  run->add_option("--set", args->sets, "Override a scene value: key.path=value (repeatable)");
  run->add_flag("--quiet,-q", args->quiet, "No progress bar and no summary");
  run->add_flag("--strict", args->strict,
                "Exit with status 3 when the run turned unstable (the warning; summary.json health.unstable)");
  run->callback([args, &action] { action = [args] { return runMain(*args); }; });
}

}  // namespace csmfrac::cli
