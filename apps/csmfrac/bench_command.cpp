// `csmfrac bench [SCENE...]`: runs the thesis experiments with both sweeps,
// writes nothing but the optional JSON report, and prints ms/frame per stage
// beside the thesis's own figures (DESIGN.md §6).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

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
};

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

std::string ratioText(double thesis, double ours) {
  if (!(thesis > 0.0) || !(ours > 0.0)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1fx", thesis / ours);
  return buf;
}

int benchMain(const BenchArgs& args) {
  const std::vector<std::string> scenes = args.scenes.empty() ? defaultScenes() : args.scenes;
  const int parallelThreads = args.threads > 0 ? args.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  for (const std::string& sweep : args.sweeps)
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
    for (const std::string& sweep : args.sweeps) {
      const int threads = sweep == "gauss_seidel" ? 1 : parallelThreads;
      std::vector<std::string> overrides = args.sets;
      overrides.push_back("solver.sweep=" + sweep);
      overrides.push_back("solver.threads=" + std::to_string(threads));
      if (args.frames > 0) overrides.push_back("frames=" + std::to_string(args.frames));
      jobs.push_back({loadScene(path, overrides), sweep, threads});
    }
  }

  if (!args.json.empty()) requireWritableFile(args.json);  // before the benchmarks, not after
  nlohmann::json report = nlohmann::json::array();
  std::printf("%-16s %-13s %3s %5s %6s | %9s %9s %9s %9s | %-9s %-9s %-9s\n", "scene", "sweep", "thr", "cuts", "pieces",
              "before", "mean", "p95", "max", "thesis", "before", "mean/max");
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Job& job = jobs[i];
    std::fprintf(stderr, "csmfrac bench: [%zu/%zu] %s, %s, %d thread%s, %d frames\n", i + 1, jobs.size(),
                 oneLine(job.scene.name).c_str(), job.sweep.c_str(), job.threads, job.threads == 1 ? "" : "s",
                 job.scene.frames);
    RunOptions options;
    options.writeFiles = false;
    const RunSummary s = runScene(job.scene, options);
    if (s.interrupted) throw Error(ErrorKind::Interrupted, "bench stopped: interrupted (nothing written)");
    const ThesisFigures* t = thesisFor(job.scene.name);
    std::printf("%-16s %-13s %3d %5llu %6u | %9.3f %9.3f %9.3f %9.3f | %-9s %-9s %-9s\n", oneLine(job.scene.name).c_str(),
                job.sweep.c_str(), job.threads, static_cast<unsigned long long>(s.fractureEvents), s.pieces,
                s.msPerFrameBeforeFirstFracture, s.msPerFrame.mean, s.msPerFrame.p95, s.msPerFrame.max,
                t ? "faster by" : "", t ? ratioText(t->beforeFracture, s.msPerFrameBeforeFirstFracture).c_str() : "",
                t ? (ratioText(t->mean, s.msPerFrame.mean) + "/" + ratioText(t->max, s.msPerFrame.max)).c_str() : "");
    for (const auto& [name, stats] : s.stages)
      std::printf("%-16s   %-30s | %9s %9.3f %9.3f %9.3f |\n", "", name.c_str(), "", stats.mean, stats.p95, stats.max);
    for (const auto& [name, stats] : s.fractureParts)
      std::printf("%-16s     fracture %-21s | %9s %9.3f %9.3f %9.3f |\n", "", name.c_str(), "", stats.mean, stats.p95,
                  stats.max);
    // Equal hashes, equal results: a change of the simulation shows here first.
    std::printf("%-16s   state hash %s\n", "", stateHashText(s.stateHash).c_str());

    // The run's own summary fields (as in summary.json), less the per-cut log.
    const nlohmann::json summary = nlohmann::json::parse(summaryJsonText(s));
    nlohmann::json entry = {{"scene", job.scene.name}, {"sweep", job.sweep}, {"threads", job.threads}};
    for (const char* key : {"frames", "fracture_events", "pieces", "vertices", "tets",
                            "ms_per_frame_before_first_fracture", "ms_per_frame", "stages_ms_per_frame",
                            "fracture_parts_ms_per_frame", "state_hash"})
      entry[key] = summary.at(key);
    if (t) {
      entry["thesis"] = {{"source", t->source}, {"mean", t->mean}, {"max", t->max}};
      if (t->beforeFracture > 0.0) entry["thesis"]["before_first_fracture"] = t->beforeFracture;
    }
    report.push_back(entry);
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
  bench->callback([args, &action] { action = [args] { return benchMain(*args); }; });
}

}  // namespace csmfrac::cli
