// csmfrac_soak: the soak run of the reliability issue (make soak; a short
// version is a ctest). Two long runs, each checked every --check-every
// frames:
//
//   1. scenes/cube_pull.json for --frames frames (10,000: 167 s of
//      simulated time, 40 times the scene's own length) with seeded random
//      mouse-like drags on top of its handles (soak_drags.hpp);
//   2. a generated grid bar of about --big-tets tets (bench/scenes/
//      soak_bar.json) pulled apart and sheared by two scripted handles.
//
// What is asserted and what is reported is the line between bugs and
// physics. A broken invariant (brokenInvariant: conservation, positive
// rest volumes, finite state, pieces and clusters consistent, closed
// pieces), an exception, or a frame that does not finish in time is a bug
// in the engine's bookkeeping and fails the run at once. Health (speed,
// escapes, inverted tets) measures how well the physics holds up over a
// long run; the physics issue owns it, so it is printed at every
// checkpoint and fails the run only with --strict.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "csmfrac/error.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"
#include "io/run_health.hpp"
#include "soak_drags.hpp"
#include "world/world_invariants.hpp"

namespace csmfrac::soak {

namespace {

struct Options {
  std::string scene = CSMFRAC_SOURCE_DIR "/scenes/cube_pull.json";
  std::string bigScene = CSMFRAC_SOURCE_DIR "/bench/scenes/soak_bar.json";
  int frames = 10000;
  uint64_t seed = 1;
  int bigTets = 100000;  // 0: no big run
  int bigFrames = 300;
  int checkEvery = 100;
  double dragSpeed = 0.5;
  double hangSeconds = 600.0;
  bool strict = false;
};

const char* const kFooter =
    "Asserted (exit 1 at the first, one line naming the run, the frame and what): at every checkpoint the "
    "world invariants of the fracture tests (rest volume and mass conserved to a relative 1e-6, every valid "
    "tet of positive rest volume, every position and velocity finite, piece labels and clusters consistent, "
    "every piece's boundary closed); no exception; no frame or checkpoint longer than --hang-seconds.\n"
    "Reported (printed at every checkpoint, exit 0): the run's health as summary.json has it: fastest vertex "
    "and the speed limit, inverted tets, escaped and non-finite vertices, the worst tet stretch, and the first "
    "frame the health watch found unstable (a non-finite, escaped or too fast vertex, over 0.1% of the volume "
    "in inverted tets, or a tet edge over 100x). With --strict that first unstable frame fails the run too.\n"
    "The drags (seeded by --seed) pull free surface vertices outward at up to --drag-speed and stay inside the "
    "box where the health watch counts a vertex as escaped, so that what health finds is the simulation's doing.";

// Ends the process when no frame finishes for too long: a hang fails the
// soak with one line instead of stalling `make soak` or ctest.
class Watchdog {
 public:
  explicit Watchdog(double seconds) : m_seconds(seconds), m_thread([this] { watch(); }) {}
  ~Watchdog() {
    {
      std::lock_guard<std::mutex> lock(m_mutex);
      m_stop = true;
    }
    m_wake.notify_one();
    m_thread.join();
  }
  void progress(const std::string& where) {
    std::lock_guard<std::mutex> lock(m_mutex);
    m_where = where;
    m_last = std::chrono::steady_clock::now();
  }

 private:
  void watch() {
    std::unique_lock<std::mutex> lock(m_mutex);
    while (!m_wake.wait_for(lock, std::chrono::seconds(1), [this] { return m_stop; })) {
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - m_last).count() < m_seconds) continue;
      std::fflush(stdout);
      std::fprintf(stderr, "soak: FAIL: %s: no progress for %.3g s (hang)\n", m_where.c_str(), m_seconds);
      std::_Exit(1);
    }
  }
  double m_seconds;
  std::mutex m_mutex;
  std::condition_variable m_wake;
  bool m_stop = false;
  std::string m_where = "start";
  std::chrono::steady_clock::time_point m_last = std::chrono::steady_clock::now();
  std::thread m_thread;  // last: starts once the rest is set
};

[[noreturn]] void fail(const std::string& run, int frame, const std::string& what) {
  std::fflush(stdout);
  std::fprintf(stderr, "soak: FAIL: %s frame %d: %s\n", run.c_str(), frame, what.c_str());
  std::exit(1);
}

struct RunResult {
  std::string name;
  int frames = 0;
  double seconds = 0.0, msMax = 0.0;  // stepFrame only, checks not counted
  uint64_t cuts = 0, compactions = 0, drags = 0;
  uint32_t pieces = 0;
  std::size_t tetsInitial = 0, tets = 0;
  int checkpoints = 0;
  RunHealth health;  // at the end
  uint64_t stateHash = 0;  // the same seed and build give the same hash
};

void printCheckpoint(const World& world, const RunResult& r, int frames, const RunHealth& h) {
  std::printf("%s frame %d/%d  t %.1f s  cuts %llu  pieces %u  tets %zu  drags %llu  %.1f ms/frame | speed %.3g m/s "
              "(limit %.3g)  inverted %zu  escaped %zu  non-finite %zu  stretch %.3g  %s\n",
              r.name.c_str(), r.frames, frames, world.time(), static_cast<unsigned long long>(world.fractureEvents()),
              world.pieceCount(), world.mesh().validTetCount(), static_cast<unsigned long long>(r.drags),
              r.seconds * 1000.0 / std::max(1, r.frames), h.maxSpeed, h.speedLimit, h.invertedTets, h.escapedVertices,
              h.nonFinite, h.worstTetStretch,
              h.unstableFrame ? ("unstable since frame " + std::to_string(h.unstableFrame)).c_str() : "stable");
  std::fflush(stdout);
}

// Invariants asserted, health measured and printed.
RunHealth checkpoint(const World& world, const HealthWatch& watch, const InvariantBaseline& baseline,
                     RunResult& r, int frames) {
  if (const std::string broken = brokenInvariant(world, baseline); !broken.empty()) fail(r.name, r.frames, broken);
  const RunHealth h = measureHealth(world, watch);
  ++r.checkpoints;
  printCheckpoint(world, r, frames, h);
  return h;
}

RunResult soakRun(const std::string& name, World& world, int frames, RandomDrags* drags, const Options& options,
                  Watchdog& watchdog) {
  RunResult r;
  r.name = name;
  r.tetsInitial = world.mesh().validTetCount();
  const InvariantBaseline baseline = invariantBaseline(world);
  HealthWatch watch(world);
  for (int frame = 1; frame <= frames; ++frame) {
    watchdog.progress(name + " frame " + std::to_string(frame));
    if (drags) drags->beforeFrame(world);
    const auto t0 = std::chrono::steady_clock::now();
    world.stepFrame();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.seconds += s;
    r.msMax = std::max(r.msMax, s * 1000.0);
    r.frames = frame;
    r.drags = drags ? drags->dragsStarted() : 0;
    if (watch.check(world, frame)) {
      std::printf("%s health: %s\n", name.c_str(), watch.warning().c_str());
      if (options.strict) fail(name, frame, watch.warning() + " (--strict)");
    }
    if (frame % options.checkEvery == 0 || frame == frames)
      r.health = checkpoint(world, watch, baseline, r, frames);
  }
  r.cuts = world.fractureEvents();
  r.compactions = world.compactions();
  r.pieces = world.pieceCount();
  r.tets = world.mesh().validTetCount();
  r.stateHash = world.stateHash();
  return r;
}

void printResult(const RunResult& r) {
  std::printf("%s: %d frames in %.1f s (%.2f ms/frame mean, %.1f max), %llu cuts, %u pieces, %llu compactions, "
              "tets %zu -> %zu, %llu drags, state hash %s; invariants held at %d checkpoints\n",
              r.name.c_str(), r.frames, r.seconds, r.seconds * 1000.0 / std::max(1, r.frames), r.msMax,
              static_cast<unsigned long long>(r.cuts), r.pieces, static_cast<unsigned long long>(r.compactions),
              r.tetsInitial, r.tets, static_cast<unsigned long long>(r.drags), stateHashText(r.stateHash).c_str(),
              r.checkpoints);
  const RunHealth& h = r.health;
  std::printf("%s health at the end: speed %.3g m/s (limit %.3g), inverted tets %zu, escaped %zu, non-finite %zu, "
              "worst tet stretch %.3g; %s\n",
              r.name.c_str(), h.maxSpeed, h.speedLimit, h.invertedTets, h.escapedVertices, h.nonFinite,
              h.worstTetStretch, h.unstableFrame ? h.unstable.c_str() : "never unstable");
}

// A bar of 4 x 1 x 1 cells' proportions and about `tets` tets (6 a cell).
std::string barCells(int tets) {
  const int n = std::max(1, int(std::lround(std::cbrt(tets / 24.0))));
  return "mesh.cells=[" + std::to_string(4 * n) + "," + std::to_string(n) + "," + std::to_string(n) + "]";
}

int soak(const Options& options) {
  Watchdog watchdog(options.hangSeconds);
  std::vector<RunResult> results;
  if (options.frames > 0) {
    const Scene scene = loadScene(options.scene);
    World world = makeSceneWorld(scene);
    const HealthWatch reach(world);
    DragLimits limits;
    limits.maxSpeed = options.dragSpeed;
    RandomDrags drags(world, reach.reach(), options.seed, limits);
    RandomDrags* dragging = options.dragSpeed > 0.0 ? &drags : nullptr;
    std::printf("%s: %d frames, seed %llu, drags up to %.2f m/s, %zu tets\n", scene.name.c_str(), options.frames,
                static_cast<unsigned long long>(options.seed), options.dragSpeed, world.mesh().validTetCount());
    results.push_back(soakRun(scene.name, world, options.frames, dragging, options, watchdog));
  }
  if (options.bigTets > 0 && options.bigFrames > 0) {
    const Scene scene = loadScene(options.bigScene, {barCells(options.bigTets)});
    World world = makeSceneWorld(scene);
    std::printf("%s: %d frames, %zu tets, %zu vertices\n", scene.name.c_str(), options.bigFrames,
                world.mesh().validTetCount(), world.mesh().validVertexCount());
    results.push_back(soakRun(scene.name, world, options.bigFrames, nullptr, options, watchdog));
  }
  std::printf("\nsoak summary\n");
  int unstable = 0;
  for (const RunResult& r : results) {
    printResult(r);
    unstable += r.health.unstableFrame != 0;
  }
  std::printf("soak: PASS: invariants held in %zu runs; health: %s\n", results.size(),
              unstable ? (std::to_string(unstable) + " run(s) turned unstable (reported, not asserted; "
                          "--strict fails on it)").c_str()
                       : "never unstable");
  return 0;
}

}  // namespace

}  // namespace csmfrac::soak

int main(int argc, char** argv) {
  using csmfrac::soak::Options;
  Options options;
  CLI::App app{"csmfrac_soak: long runs of cube_pull with seeded random drags and of a large bar pulled to pieces, "
               "the invariants asserted and the health reported every --check-every frames"};
  app.footer(csmfrac::soak::kFooter);
  app.add_option("--frames", options.frames, "cube_pull frames (0: skip)")->check(CLI::Range(0, 100000000));
  app.add_option("--seed", options.seed, "seed of the random drags");
  app.add_option("--big-tets", options.bigTets, "about this many tets in the bar (0: skip)")
      ->check(CLI::Range(0, 10000000));
  app.add_option("--big-frames", options.bigFrames, "frames of the bar run")->check(CLI::Range(0, 100000000));
  app.add_option("--check-every", options.checkEvery, "frames between checkpoints")->check(CLI::Range(1, 100000000));
  app.add_option("--drag-speed", options.dragSpeed, "fastest drag, m/s (0: no drags)")->check(CLI::Range(0.0, 100.0));
  app.add_option("--hang-seconds", options.hangSeconds, "a frame or checkpoint longer than this fails the run")
      ->check(CLI::Range(0.01, 1e6));
  app.add_option("--scene", options.scene, "the dragged scene");
  app.add_option("--big-scene", options.bigScene, "the bar scene (mesh.cells is set from --big-tets)");
  app.add_flag("--strict", options.strict, "health warnings fail the run too");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "csmfrac_soak: error: %s (see --help)\n", csmfrac::oneLine(e.what()).c_str());
    return 2;
  }
  try {
    return csmfrac::soak::soak(options);
  } catch (const std::exception& e) {
    // An exception is a failure of the run, not of its arguments.
    std::fflush(stdout);
    std::fprintf(stderr, "soak: FAIL: %s\n", csmfrac::oneLine(e.what()).c_str());
    return 1;
  }
}
