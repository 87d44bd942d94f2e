// `csmfrac bench [SCENE...]`: runs the thesis experiments with both sweeps,
// writes nothing but the optional JSON report, and prints ms/frame per stage
// and the runs beside the thesis's own figures (DESIGN.md §6); the tables
// themselves are in bench_table.hpp. With --backend vulkan the scenes run
// on the GPU, and the GPU's micro-benchmarks follow (bench_gpu.cpp).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_gpu.hpp"
#include "bench_table.hpp"
#include "commands.hpp"
#include "csmfrac/error.hpp"
#include "csmfrac/export.hpp"
#include "csmfrac/run.hpp"

namespace csmfrac::cli {

namespace {

struct BenchArgs {
  std::vector<std::string> scenes;
  std::string json;
  std::vector<std::string> sweeps{"gauss_seidel", "jacobi"};
  int threads = 0;  // threads of the parallel sweeps; 0: every hardware thread
  int frames = 0;
  std::vector<std::string> sets;
  std::string backend = "cpu";  // "vulkan": the scenes on the GPU, and the GPU micro-benchmarks
  int gpu = 0;
  bool backendGiven = false, gpuGiven = false;
  bool microOnly = false;
  GpuMicroArgs micro;
};

// The sweeps to run: the ones asked for, or the defaults of the backend.
std::vector<std::string> sweepsOf(const BenchArgs& args, bool sweepsGiven) {
  if (args.backend != "vulkan") return args.sweeps;
  if (!sweepsGiven) return {"jacobi", "gauss_seidel_colored"};
  for (const std::string& sweep : args.sweeps)
    if (sweep == "gauss_seidel")
      throw Error(ErrorKind::Usage, "--sweeps: \"gauss_seidel\" (the sequential sweep) runs on the CPU only; with "
                                    "--backend vulkan run \"jacobi\" or \"gauss_seidel_colored\"");
  return args.sweeps;
}

// The thesis's figures (ms/frame) for the scenes that reproduce its
// experiments; the GPU hybrid is its headline, the CPU-only run beside it.
struct ThesisFigures {
  const char* scene;
  double beforeFracture;  // 0: not reported
  double mean, max;
  const char* source;
};
constexpr ThesisFigures kThesis[] = {
    {"single_tet", 0.0, 2.7, 25.5, "thesis §7.1.1"},
    {"cube_pull", 26.38, 34.55, 137.729, "thesis §7.1.2, GPU hybrid (CPU only: 67.46 before, 562.184 mean, 13159.5 max)"},
};

const ThesisFigures* thesisFor(const std::string& scene) {
  for (const ThesisFigures& t : kThesis)
    if (scene == t.scene) return &t;
  return nullptr;
}

std::vector<std::string> defaultScenes() {
  std::vector<std::string> out;
  for (const char* name : {"scenes/single_tet.json", "scenes/cube_pull.json", "scenes/cube_pull_side.json"}) {
    if (!std::filesystem::exists(name))
      throw Error(ErrorKind::Usage, std::string(name) +
                                        ": not found; run `csmfrac bench` from the repository root or name the scene files");
    out.push_back(name);
  }
  return out;
}

// One run as the tables show it.
BenchRun benchRunOf(const std::string& scene, const std::string& sweep, int threads, const RunSummary& s,
                    const ThesisFigures* t) {
  BenchRun run;
  run.scene = oneLine(scene);
  run.sweep = sweep;
  run.threads = threads;
  run.cuts = static_cast<unsigned long long>(s.fractureEvents);
  run.pieces = s.pieces;
  run.beforeFirstCut = s.msPerFrameBeforeFirstFracture;
  run.frame = s.msPerFrame;
  run.stages = s.stages;
  run.fractureParts = s.fractureParts;
  run.stateHash = stateHashText(s.stateHash);
  if (t) run.thesis = BenchThesis{t->beforeFracture, t->mean, t->max, t->source};
  return run;
}

// The run's entry in the --json report: its own summary fields (as in
// summary.json), less the per-cut log, and the thesis's figures.
nlohmann::json reportEntryOf(const std::string& scene, const std::string& sweep, int threads, const RunSummary& s,
                             const ThesisFigures* t) {
  const nlohmann::json summary = nlohmann::json::parse(summaryJsonText(s));
  nlohmann::json entry = {{"benchmark", "scene"}, {"scene", scene}, {"sweep", sweep}, {"threads", threads}};
  for (const char* key : {"frames", "fracture_events", "pieces", "vertices", "tets", "ms_per_frame_before_first_fracture",
                          "ms_per_frame", "stages_ms_per_frame", "fracture_parts_ms_per_frame", "state_hash", "backend"})
    entry[key] = summary.at(key);
  if (t) {
    entry["thesis"] = {{"source", t->source}, {"mean", t->mean}, {"max", t->max}, {"unit", "ms/frame"}};
    if (t->beforeFracture > 0.0) entry["thesis"]["before_first_fracture"] = t->beforeFracture;
  }
  return entry;
}

// The timings table, and the runs beside the thesis's figures where it has them.
void printTables(const std::vector<BenchRun>& runs) {
  if (runs.empty()) return;
  std::fputs(benchTableText(runs).c_str(), stdout);
  std::printf("ms/frame: simulation time per frame (before cut: mean over the frames before the first cut);\n"
              "a stage's row: that stage's time per frame\n");
  const std::string thesis = thesisTableText(runs);
  if (thesis.empty()) return;
  std::printf("\n%s", thesis.c_str());
  std::vector<std::string> sources;  // one line per scene, in the runs' order
  for (const BenchRun& run : runs) {
    if (!run.thesis) continue;
    const std::string line = run.scene + ": " + run.thesis->source;
    if (std::find(sources.begin(), sources.end(), line) == sources.end()) sources.push_back(line);
  }
  for (const std::string& line : sources) std::printf("%s\n", line.c_str());
}

int benchMain(const BenchArgs& args, bool sweepsGiven) {
  const std::vector<std::string> scenes =
      args.microOnly ? std::vector<std::string>{} : args.scenes.empty() ? defaultScenes() : args.scenes;
  const int parallelThreads = args.threads > 0 ? args.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  if (args.microOnly && args.backend != "vulkan")
    throw Error(ErrorKind::Usage, "--micro-only: the micro-benchmarks are the GPU's; add --backend vulkan");
  const std::vector<std::string> sweeps = sweepsOf(args, sweepsGiven);
  for (const std::string& sweep : sweeps)
    if (sweep != "gauss_seidel" && sweep != "jacobi" && sweep != "gauss_seidel_colored")
      throw Error(ErrorKind::Usage, "--sweeps: \"" + sweep +
                                        "\" is not one of \"gauss_seidel\", \"jacobi\" or \"gauss_seidel_colored\"");

  // Every scene is loaded (and so checked) before the first run.
  struct Job {
    Scene scene;
    std::string sweep;
    int threads;
  };
  std::vector<Job> jobs;
  for (const std::string& path : scenes) {
    for (const std::string& sweep : sweeps) {
      const int threads = sweep == "gauss_seidel" ? 1 : parallelThreads;
      std::vector<std::string> overrides = args.sets;
      // Only where given: else the scenes' own (or --set's) backend.
      if (args.backendGiven) overrides.push_back("solver.backend=" + args.backend);
      if (args.gpuGiven) overrides.push_back("solver.gpu=" + std::to_string(args.gpu));
      overrides.push_back("solver.sweep=" + sweep);
      overrides.push_back("solver.threads=" + std::to_string(threads));
      if (args.frames > 0) overrides.push_back("frames=" + std::to_string(args.frames));
      jobs.push_back({loadScene(path, overrides), sweep, threads});
    }
  }

  if (!args.json.empty()) requireWritableFile(args.json);  // before the benchmarks, not after
  if (args.backend == "vulkan") requireMicroMeshes();
  nlohmann::json report = nlohmann::json::array();
  // The table's widths come from every cell, so it is printed once the runs
  // are done (progress goes to stderr meanwhile).
  std::vector<BenchRun> runs;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Job& job = jobs[i];
    std::fprintf(stderr, "csmfrac bench: [%zu/%zu] %s, %s, %d thread%s, %d frames\n", i + 1, jobs.size(),
                 oneLine(job.scene.name).c_str(), job.sweep.c_str(), job.threads, job.threads == 1 ? "" : "s",
                 job.scene.frames);
    RunOptions options;
    options.writeFiles = false;
    const RunSummary s = runScene(job.scene, options);
    if (s.interrupted) {
      printTables(runs);  // the runs that finished
      throw Error(ErrorKind::Interrupted, "bench stopped: interrupted (nothing written)");
    }
    const ThesisFigures* t = thesisFor(job.scene.name);
    // Equal state hashes, equal results: a change of the simulation shows there first.
    runs.push_back(benchRunOf(job.scene.name, job.sweep, job.threads, s, t));
    report.push_back(reportEntryOf(job.scene.name, job.sweep, job.threads, s, t));
  }
  printTables(runs);
  if (args.backend == "vulkan") {
    GpuMicroArgs micro = args.micro;
    micro.device = args.gpu;
    micro.cpuThreads = parallelThreads;
    try {
      runGpuMicroBenchmarks(micro, report);
    } catch (const Error&) {
      if (!args.json.empty()) writeFileAtomic(args.json, report.dump(2) + "\n");  // the runs that finished
      throw;
    }
  }
  if (!args.json.empty()) {
    writeFileAtomic(args.json, report.dump(2) + "\n");
    std::printf("csmfrac bench: report written to %s\n", oneLine(args.json).c_str());
  }
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* bench = app.add_subcommand(
      "bench", "Run the thesis experiments with both sweeps and print ms/frame per stage beside the thesis's figures");
  bench->add_option("scenes", args->scenes,
                    "Scene files (default: scenes/single_tet.json, scenes/cube_pull.json, scenes/cube_pull_side.json)");
  bench->add_option("--json", args->json, "Also write the results to this JSON file");
  bench->add_option("--sweeps", args->sweeps, "Sweeps to run: gauss_seidel, jacobi, gauss_seidel_colored (default: gauss_seidel jacobi)")->delimiter(',');
  bench->add_option("--threads", args->threads, "Threads of the jacobi and gauss_seidel_colored runs (default: every hardware thread)")
      ->check(CLI::Range(1, 256));
  bench->add_option("--frames", args->frames, "Frames per run (overrides the scenes)")->check(CLI::Range(1, 10000000));
  bench->add_option("--set", args->sets, "Override a scene value in every run: key.path=value (repeatable)");
  bench->add_option("--backend", args->backend,
                    "Where the sweeps run: cpu, or vulkan (the scenes with jacobi and gauss_seidel_colored on the GPU, "
                    "then the GPU micro-benchmarks)")
      ->check(CLI::IsMember({"cpu", "vulkan"}));
  bench->add_option("--gpu", args->gpu, "The GPU of --backend vulkan (see csmfrac gpu list; default 0)")
      ->check(CLI::Range(0, 63));
  bench->add_flag("--micro-only", args->microOnly, "With --backend vulkan: the micro-benchmarks only, no scenes");
  bench->add_option("--grids", args->micro.gridTets,
                    "With --backend vulkan: the grids' sizes in tets (default 10000,100000,1000000)")
      ->delimiter(',')
      ->check(CLI::Range(6L, 3000000L));
  bench->add_option("--repeats", args->micro.repeats, "With --backend vulkan: timed steps per micro-benchmark (default 5)")
      ->check(CLI::Range(1, 1000));
  CLI::Option* sweeps = bench->get_option("--sweeps");
  bench->callback([args, sweeps, bench, &action] {
    const bool given = sweeps->count() > 0;
    args->backendGiven = bench->get_option("--backend")->count() > 0;
    args->gpuGiven = bench->get_option("--gpu")->count() > 0;
    action = [args, given] { return benchMain(*args, given); };
  });
}

}  // namespace csmfrac::cli
