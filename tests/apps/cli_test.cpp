// End to end: the csmfrac binary on small scenes, checking every output file
// parses and agrees with summary.json, and that bad input fails cleanly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "csmfrac/error.hpp"
#include "csmfrac/export.hpp"
#include "csmfrac/gpu.hpp"
#include "gpu/test_gpu.hpp"
#include "io/io_test_support.hpp"
#include "render/headless_context.hpp"
#include "render/image.hpp"
#include "test_scenes.hpp"

namespace fs = std::filesystem;

namespace {

struct CommandResult {
  int exitCode = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `prefix` runs the tool under another command (xvfb-run, env).
CommandResult runCli(const std::string& args, const fs::path& dir, const std::string& prefix = "") {
  fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  std::string cmd = prefix + std::string(CSMFRAC_CLI_PATH) + " " + args + " >" + out.string() + " 2>" + err.string();
  int status = std::system(cmd.c_str());
  CommandResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

fs::path freshDir(const std::string& name) { return csmfrac::test::freshTempDir("cli_" + name); }

void writeText(const fs::path& p, const std::string& text) {
  csmfrac::test::writeFile(p.parent_path(), p.filename().string(), text);
}

const char* kBarScene = R"({
  "name": "bar",
  "frames": 12,
  "mesh": {"generator": "grid_box", "origin": [0, 0, 0], "size": [1, 0.25, 0.25], "cells": [4, 1, 1]},
  "material": {"density": 1000, "alpha": 0.9, "iterations": 10},
  "handles": [
    {"name": "left", "type": "fixed", "select": {"box": {"min": [-0.01, -1, -1], "max": [0.01, 1, 1]}}},
    {"name": "right", "type": "scripted", "select": {"box": {"min": [0.99, -1, -1], "max": [1.01, 1, 1]}},
     "keyframes": [{"t": 0, "offset": [0, 0, 0]}, {"t": 0.2, "offset": [0.1, 0, 0]}]}
  ],
  "output": {"every": 5}
})";

int countMatches(const std::string& text, const std::regex& re) {
  return int(std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

}  // namespace

TEST(AppsCli, RunWritesEveryFileAndTheyAgreeWithSummary) {
  fs::path dir = freshDir("run");
  writeText(dir / "bar.json", kBarScene);
  CommandResult r = runCli("run " + (dir / "bar.json").string() + " --out " + (dir / "out").string(), dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("12 frames simulated, 3 written to"), std::string::npos) << r.out;

  nlohmann::json s = nlohmann::json::parse(slurp(dir / "out" / "summary.json"));
  EXPECT_EQ(s["frames"], 12);
  EXPECT_EQ(s["vertices"], 5 * 2 * 2);
  EXPECT_EQ(s["tets"], 4 * 6);
  EXPECT_EQ(s["tets_initial"], 4 * 6);
  // A bar pulled gently: healthy, and every health figure is there.
  const nlohmann::json& health = s["health"];
  EXPECT_EQ(health["unstable_frame"], 0) << health["unstable"];
  EXPECT_EQ(health["escaped_vertices"], 0);
  EXPECT_EQ(health["non_finite_vertices"], 0);
  EXPECT_EQ(health["inverted_tets"], 0);
  EXPECT_EQ(health["surface_edges_over_3x"], 0);
  EXPECT_GT(health["surface_edges"].get<int>(), 0);
  EXPECT_LT(health["max_speed"].get<double>(), health["speed_limit"].get<double>());
  EXPECT_GT(health["worst_tet_stretch"].get<double>(), 0.9);
  EXPECT_LT(health["worst_tet_stretch"].get<double>(), 1.5);
  EXPECT_EQ(s["clusters"], 20);
  EXPECT_EQ(s["pieces"], 1);
  EXPECT_EQ(s["fracture_events"], 0);
  EXPECT_NEAR(double(s["rest_volume_initial"]), 0.0625, 1e-7);
  EXPECT_DOUBLE_EQ(double(s["rest_volume_final"]), double(s["rest_volume_initial"]));
  EXPECT_NEAR(double(s["mass_initial"]), 62.5, 1e-4);
  for (const char* key : {"mean", "p95", "max"}) EXPECT_GE(double(s["ms_per_frame"][key]), 0.0);
  EXPECT_LE(double(s["ms_per_frame"]["mean"]), double(s["ms_per_frame"]["max"]));
  for (const char* stage : {"handles", "sweeps", "integrate", "detect"})
    EXPECT_TRUE(s["stages_ms_per_frame"].contains(stage)) << stage;
  // every 5th frame plus the last: 5, 10, 12
  EXPECT_EQ(s["frames_written"], 3);

  for (int frame : {5, 10, 12}) {
    char name[64];
    std::snprintf(name, sizeof name, "surface_%05d.obj", frame);
    std::string obj = slurp(dir / "out" / "frames" / name);
    EXPECT_EQ(countMatches(obj, std::regex("\no piece_")), 1) << name;
    // the 4x1x1 box surface: 2*(4*1 + 4*1 + 1*1) quads = 18 quads = 36 triangles
    EXPECT_EQ(countMatches(obj, std::regex("\nf ")), 36) << name;
    EXPECT_EQ(countMatches(obj, std::regex("\nv ")), 20) << name;
    // Normals (the pulled bar's faces are nearly flat: a few dozen, far
    // fewer than its 108 corners; ObjOutput.AFlatFacesCornersShareOneNormal
    // counts them at rest).
    EXPECT_GE(countMatches(obj, std::regex("\nvn ")), 6) << name;
    EXPECT_LE(countMatches(obj, std::regex("\nvn ")), 60) << name;
    // Box-mapped UVs (output.uv's default), from rest positions, so the same
    // every frame: the y and z sides give 5 x 2 points each on [0,1]x[0,0.25]
    // and [0,0.25]x[0,1], sharing 4, which are also the ends' 4: 16. Each
    // face's corners are "v/vt/vn".
    EXPECT_EQ(countMatches(obj, std::regex("\nvt ")), 16) << name;
    EXPECT_EQ(countMatches(obj, std::regex("\nf [0-9]+/[0-9]+/[0-9]+ [0-9]+/[0-9]+/[0-9]+ [0-9]+/[0-9]+/[0-9]+")), 36) << name;
    EXPECT_NE(obj.find("usemtl surface"), std::string::npos);
    std::snprintf(name, sizeof name, "rest_surface_%05d.obj", frame);
    EXPECT_EQ(countMatches(slurp(dir / "out" / "frames" / name), std::regex("\nf ")), 36) << name;
    EXPECT_EQ(countMatches(slurp(dir / "out" / "frames" / name), std::regex("\nvn ")), 0) << name;  // none at rest
    std::snprintf(name, sizeof name, "tets_%05d.vtu", frame);
    std::string vtu = slurp(dir / "out" / "frames" / name);
    EXPECT_NE(vtu.find("NumberOfPoints=\"20\" NumberOfCells=\"24\""), std::string::npos) << name;
    // and the same counts as summary.json
    EXPECT_NE(vtu.find("NumberOfCells=\"" + std::to_string(int(s["tets"])) + "\""), std::string::npos) << name;
    EXPECT_EQ(countMatches(obj, std::regex("\no piece_")), int(s["pieces"])) << name;
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "frames" / "surface_00001.obj"));
  std::string pvd = slurp(dir / "out" / "series.pvd");
  EXPECT_EQ(countMatches(pvd, std::regex("<DataSet ")), int(s["frames_written"]));

  std::string csv = slurp(dir / "out" / "timings.csv");
  EXPECT_EQ(countMatches(csv, std::regex("\n")), 1 + int(s["frames"]));  // header + one row per frame
  // last row: fracture events and pieces agree with the summary
  std::string lastRow = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_NE(lastRow.find("," + std::to_string(int(s["fracture_events"])) + "," + std::to_string(int(s["pieces"])) + "\n"),
            std::string::npos)
      << lastRow;
  EXPECT_EQ(csv.rfind("frame,time_s,frame_ms,handles_ms,sweeps_ms,momentum_ms,integrate_ms,contact_ms,detect_ms,fracture_ms,"
                      "fracture_select_ms,fracture_cut_ms,fracture_separate_ms,fracture_rebuild_ms,"
                      "fracture_compact_ms,fracture_events,pieces\n",
                      0),
            0u);
  // The fracture parts are in the summary too, and the state hash.
  for (const char* part : {"select", "cut", "separate", "rebuild", "compact"})
    EXPECT_TRUE(s["fracture_parts_ms_per_frame"].contains(part)) << part;
  EXPECT_EQ(s["state_hash"].get<std::string>().size(), 16u);

  // The last frame's scripted end moved by the keyframed 0.1 in x.
  std::string last = slurp(dir / "out" / "frames" / "surface_00012.obj");
  EXPECT_NE(last.find("v 1.1 "), std::string::npos);
}

// A step that carries a projectile past what it hits is said before the
// first step, once, on a line of its own (src/io/step_advice.cpp).
TEST(AppsCli, RunWarnsOfAStepLongerThanWhatAnImpactHitsIsThick) {
  fs::path dir = freshDir("fast_impact");
  const std::string scene = std::string(CSMFRAC_SOURCE_DIR) + "/scenes/plate_hit.json";
  CommandResult r = runCli("run " + scene + " --out " + (dir / "out").string() +
                               " -q --frames 1 --set solver.dt=0.016666666666666666 --set solver.substeps=1",
                           dir);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(countMatches(r.err, std::regex("csmfrac: warning: [^\\n]*plate_hit.json: object \"ball\" can reach object "
                                           "\"board\" at 10 m/s[^\\n]*solver.substeps 3 keeps the frame")),
            1)
      << r.err;
  r = runCli("run " + scene + " --out " + (dir / "out").string() + " -q --frames 1", dir);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err.find("can reach"), std::string::npos) << r.err;
}

// The GPU backend from the command line: the device list, --backend
// vulkan writing the backend's traffic into summary.json, and "auto"
// warning once where it runs on the CPU.
TEST(AppsCli, GpuListAndTheBackendOptions) {
  fs::path dir = freshDir("gpu");
  writeText(dir / "bar.json", kBarScene);
  const std::string bar = (dir / "bar.json").string();
  CommandResult r = runCli("gpu list", dir);
  if (!csmfrac::gpuBackendBuilt()) {
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("has no Vulkan backend"), std::string::npos) << r.err;
    return;
  }
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out.rfind("0: ", 0), 0u) << r.out;
  r = runCli("run " + bar + " --out " + (dir / "out").string() + " -q --frames 3 --backend vulkan --gpu " +
                 std::to_string(csmfrac::test::testGpu()) +
                 " --set solver.sweep=jacobi",
             dir);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["backend"]["name"], "vulkan");
  EXPECT_EQ(summary["backend"]["steps"], 3);
  EXPECT_EQ(summary["backend"]["submits_per_step"], 1.0);
  EXPECT_GT(summary["backend"]["upload_bytes"].get<double>(), 0.0);
  r = runCli("run " + bar + " --out " + (dir / "out").string() + " -q --frames 1 --backend auto", dir);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(countMatches(r.err, std::regex("csmfrac: warning: [^\\n]*bar.json: solver.backend \"auto\" runs on the "
                                           "CPU: the GPU runs the \"jacobi\" and \"gauss_seidel_colored\" sweeps, not the "
                                           "sequential \"gauss_seidel\"")),
            1)
      << r.err;
  r = runCli("run " + bar + " --out " + (dir / "out").string() + " -q --frames 1 --backend vulkan", dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("solver.backend: \"vulkan\" runs the \"jacobi\" and \"gauss_seidel_colored\" sweeps"),
            std::string::npos)
      << r.err;
  r = runCli("run " + bar + " -q --backend metal", dir);
  EXPECT_EQ(r.exitCode, 2);
}

// A GPU lost in the middle of a run (CSMFRAC_GPU_FAULT, the test hook):
// one line naming it, exit 1, and the frames already written intact.
TEST(AppsCli, AGpuLostMidRunEndsItWithOneLine) {
  if (!csmfrac::gpuBackendBuilt()) GTEST_SKIP() << "this build has no Vulkan backend";
  fs::path dir = freshDir("gpu_lost");
  writeText(dir / "bar.json", kBarScene);
  const std::string args = "run " + (dir / "bar.json").string() + " --out " + (dir / "out").string() +
                           " -q --frames 6 --backend vulkan --set solver.sweep=jacobi --set output.every=1 --gpu " +
                           std::to_string(csmfrac::test::testGpu());
  CommandResult r = runCli(args, dir, "CSMFRAC_GPU_FAULT=device_lost@4 ");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(r.err, "csmfrac: error: " + (dir / "bar.json").string() +
                       ": solver: GPU backend: submitting the step (vkQueueSubmit): the GPU was lost "
                       "(VK_ERROR_DEVICE_LOST: a driver reset or a hang)\n");
  EXPECT_TRUE(fs::exists(dir / "out" / "frames" / "surface_00003.obj"));
  EXPECT_FALSE(fs::exists(dir / "out" / "frames" / "surface_00004.obj"));
  r = runCli(args, dir, "CSMFRAC_GPU_FAULT=out_of_memory ");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("of GPU memory (vkAllocateMemory): out of GPU memory (VK_ERROR_OUT_OF_DEVICE_MEMORY)"),
            std::string::npos)
      << r.err;
  r = runCli(args, dir, "CSMFRAC_GPU_FAULT=melt ");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("CSMFRAC_GPU_FAULT: \"melt\" is not device_lost[@N] or out_of_memory[@N]"), std::string::npos)
      << r.err;
}

// `bench --backend vulkan`: the scenes on the GPU and the micro-benchmarks,
// in the table and the JSON report.
TEST(AppsCli, BenchOnTheGpuRunsTheMicroBenchmarks) {
  if (!csmfrac::gpuBackendBuilt()) GTEST_SKIP() << "this build has no Vulkan backend";
  fs::path dir = freshDir("bench_gpu");
  const std::string json = (dir / "bench.json").string();
  CommandResult r = runCli("bench --backend vulkan --micro-only --grids 600 --repeats 1 --gpu " +
                               std::to_string(csmfrac::test::testGpu()) + " --json " + json,
                           dir,
                           "cd " + std::string(CSMFRAC_SOURCE_DIR) + " && ");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("GPU micro-benchmarks on "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Convergence on cube494"), std::string::npos) << r.out;
  const nlohmann::json report = nlohmann::json::parse(slurp(json));
  ASSERT_EQ(report.size(), 2u);
  EXPECT_EQ(report[0]["mesh"], "cube494");
  EXPECT_EQ(report[0]["tets"], 1944);
  EXPECT_EQ(report[0]["iterations"], 100);
  EXPECT_EQ(report[0]["convergence"].size(), 7u);
  // Coloured Gauss-Seidel converges faster per iteration than plain Jacobi.
  EXPECT_LT(report[0]["convergence"][3]["gauss_seidel_colored"].get<double>(),
            report[0]["convergence"][3]["jacobi"].get<double>());
  EXPECT_EQ(report[1]["mesh"], "grid 5^3");
  EXPECT_EQ(report[1]["tets"], 750);
  EXPECT_EQ(report[1]["upload_bytes_per_step"], 216 * 12);  // the positions
  EXPECT_GT(report[1]["cut_upload_bytes"].get<double>(), 0.0);
  EXPECT_LT(report[1]["cut_upload_bytes"].get<double>(), report[1]["full_upload_bytes"].get<double>());
  r = runCli("bench --backend vulkan --sweeps gauss_seidel scenes/cube_pull.json", dir,
             "cd " + std::string(CSMFRAC_SOURCE_DIR) + " && ");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("\"gauss_seidel\" (the sequential sweep) runs on the CPU only"), std::string::npos) << r.err;
  r = runCli("bench --micro-only", dir, "cd " + std::string(CSMFRAC_SOURCE_DIR) + " && ");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("add --backend vulkan"), std::string::npos) << r.err;
}

TEST(AppsCli, OverridesAndShorthandsApply) {
  fs::path dir = freshDir("overrides");
  writeText(dir / "bar.json", kBarScene);
  CommandResult r = runCli("run " + (dir / "bar.json").string() + " --out " + (dir / "out").string() +
                               " --frames 3 --threads 2 --set solver.sweep=jacobi --set output.every=1 --quiet",
                           dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, "");  // --quiet
  nlohmann::json s = nlohmann::json::parse(slurp(dir / "out" / "summary.json"));
  EXPECT_EQ(s["frames"], 3);
  EXPECT_EQ(s["frames_written"], 3);
}

TEST(AppsCli, BadInputGivesOneLineAndLeavesEarlierOutputAlone) {
  fs::path dir = freshDir("bad");
  writeText(dir / "bar.json", kBarScene);
  ASSERT_EQ(runCli("run " + (dir / "bar.json").string() + " --out " + (dir / "out").string() + " -q", dir).exitCode, 0);
  const std::string summaryBefore = slurp(dir / "out" / "summary.json");

  CommandResult r = runCli("run " + (dir / "bar.json").string() + " --out " + (dir / "out").string() +
                               " --set material.alhpa=0.5",
                           dir);
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.err.find("material.alhpa"), std::string::npos) << r.err;
  EXPECT_EQ(countMatches(r.err, std::regex("\n")), 1) << r.err;

  r = runCli("run " + (dir / "missing.json").string() + " --out " + (dir / "out").string(), dir);
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;
  EXPECT_EQ(countMatches(r.err, std::regex("\n")), 1) << r.err;

  writeText(dir / "badmesh.json", R"({"mesh": {"file": "nope.node"}})");
  r = runCli("run " + (dir / "badmesh.json").string() + " --out " + (dir / "out").string(), dir);
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.err.find("nope"), std::string::npos) << r.err;

  EXPECT_EQ(slurp(dir / "out" / "summary.json"), summaryBefore);

  // A run that fails half way (it diverges) leaves no summary of another run.
  r = runCli("run " + (dir / "bar.json").string() + " --out " + (dir / "out").string() +
                 " --set solver.dt=1 --set \"solver.gravity=[0,-1e37,0]\"",
             dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("simulation diverged at step"), std::string::npos) << r.err;
  // The run warned once when it turned unstable, then failed with one error.
  EXPECT_EQ(countMatches(r.err, std::regex("\n")), 2) << r.err;
  EXPECT_EQ(r.err.rfind("csmfrac: warning: " + (dir / "bar.json").string() + ": unstable from frame ", 0), 0u) << r.err;
  EXPECT_EQ(countMatches(r.err, std::regex("error: ")), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir / "out" / "timings.csv"));

  r = runCli("run", dir);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("scene"), std::string::npos) << r.err;
}

// A mistyped command or option is named, with the closest one it could
// have meant, in one line and with the usage status.
TEST(AppsCli, MistypedCommandsAndOptionsGetADidYouMean) {
  fs::path dir = freshDir("did_you_mean");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"runn scene.json", "unknown command 'runn': did you mean 'run'?"},
      {"", "a command is required (run, mesh, bench, export, gpu, render, view)"},
      {"foo", "unknown command 'foo' (the commands are run, mesh, bench, export, gpu, render, view)"},
      {"mesh inf x.node", "unknown command 'mesh inf': did you mean 'mesh info'?"},
      {"mesh", "'mesh' needs a command (info, tetrahedralize)"},
      {"run scene.json --output x", "unknown option '--output': did you mean '--out'?"},
      {"run scene.json --frmes=4", "unknown option '--frmes': did you mean '--frames'?"},
      {"render scene.json --pices", "unknown option '--pices': did you mean '--pieces'?"},
      {"--versin", "unknown option '--versin': did you mean '--version'?"},
  };
  for (const auto& [args, message] : cases) {
    CommandResult r = runCli(args, dir);
    EXPECT_EQ(r.exitCode, 2) << args;
    EXPECT_EQ(r.err, "csmfrac: error: " + message + " (see csmfrac --help)\n") << args;
  }
  // No guess after `--`, for an ambiguous prefix (--s: --set or --strict),
  // or before the command: CLI11's own one line, still status 2.
  for (const std::string args : {"run scene.json -- --output x", "run scene.json --s", "-x run", "-- run"}) {
    CommandResult r = runCli(args, dir);
    EXPECT_EQ(r.exitCode, 2) << args;
    EXPECT_EQ(r.err.find("did you mean"), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(countMatches(r.err, std::regex("\n")), 1) << args;
  }
}

// The same scene twice: identical summary.json (timings aside) and
// identical OBJ bytes, fracture included.
TEST(AppsCli, SameSceneTwiceGivesIdenticalOutput) {
  fs::path dir = freshDir("twice");
  const std::string scene = csmfrac::test::shippedScenePath("single_tet");
  for (const char* out : {"a", "b"})
    ASSERT_EQ(runCli("run " + scene + " -q --set output.vtu=false --out " + (dir / out).string(), dir).exitCode, 0);
  nlohmann::json a = nlohmann::json::parse(slurp(dir / "a" / "summary.json"));
  nlohmann::json b = nlohmann::json::parse(slurp(dir / "b" / "summary.json"));
  for (nlohmann::json* j : {&a, &b})
    for (const char* key : {"ms_per_frame", "ms_per_frame_before_first_fracture", "stages_ms_per_frame",
                            "fracture_parts_ms_per_frame", "output_seconds"})
      j->erase(key);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a["fracture_events"], 2);
  EXPECT_EQ(a["pieces"], 3);
  for (int frame : {1, 75, 150}) {
    char name[64];
    std::snprintf(name, sizeof name, "frames/surface_%05d.obj", frame);
    EXPECT_EQ(slurp(dir / "a" / name), slurp(dir / "b" / name)) << name;
  }
  std::string last = slurp(dir / "a" / "frames" / "surface_00150.obj");
  EXPECT_EQ(countMatches(last, std::regex("\no piece_")), 3);
  EXPECT_NE(last.find("usemtl fracture"), std::string::npos);
}

TEST(AppsCli, InvertedTetsAreReorientedAndReported) {
  fs::path dir = freshDir("inverted");
  // Two tets sharing a face; the second is listed with negative orientation.
  writeText(dir / "two.node", "5 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n4 0 0 -1\n");
  writeText(dir / "two.ele", "2 4 0\n0 0 1 2 3\n1 0 1 2 4\n");
  writeText(dir / "two.json", R"({"frames": 2, "mesh": {"file": "two.node"},
    "handles": [{"type": "fixed", "select": {"ids": [0]}}]})");
  CommandResult r = runCli("run " + (dir / "two.json").string() + " --out " + (dir / "out").string(), dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("1 inverted tets in the mesh were re-oriented"), std::string::npos) << r.err;
  nlohmann::json s = nlohmann::json::parse(slurp(dir / "out" / "summary.json"));
  EXPECT_EQ(s["mesh_reoriented_tets"], 1);
  EXPECT_EQ(s["tets"], 2);
  EXPECT_NEAR(double(s["rest_volume_initial"]), 2.0 / 6.0, 1e-7);
}

TEST(AppsCli, MeshInfoAndTetrahedralize) {
  fs::path dir = freshDir("mesh");
  // A unit cube as OBJ quads.
  writeText(dir / "cube.obj",
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
            "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  CommandResult r = runCli("mesh tetrahedralize " + (dir / "cube.obj").string() + " -o " +
                               (dir / "cube.node").string() + " --switches pq1.414a0.01",
                           dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "cube.node"));
  EXPECT_TRUE(fs::exists(dir / "cube.ele"));

  r = runCli("mesh info " + (dir / "cube.node").string(), dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("volume:             1 "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("closed, consistently oriented"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pieces:             1"), std::string::npos) << r.out;

  writeText(dir / "broken.node", "3 3 0 0\n0 0 0 0\n1 1 0 0\n");
  r = runCli("mesh info " + (dir / "broken.node").string(), dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("broken.node"), std::string::npos) << r.err;
  EXPECT_EQ(countMatches(r.err, std::regex("\n")), 1) << r.err;
}

namespace {

// A unit cube as OBJ quads, and the same cube without its top face (z = 1).
const char* kCubeObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
const char* kOpenCubeObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

}  // namespace

// `export --glb` writes a frame of a run already made: the last by
// default, a chosen one with --frame; and says clearly what it cannot do.
TEST(AppsCli, ExportWritesAGlbOfARunsFrame) {
  fs::path dir = freshDir("export");
  writeText(dir / "bar.json", kBarScene);
  const std::string out = (dir / "out").string();
  ASSERT_EQ(runCli("run " + (dir / "bar.json").string() + " --out " + out + " -q", dir).exitCode, 0);
  CommandResult r = runCli("export " + out + " --glb", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, "csmfrac: frame 12 of " + out + " written to " + out + "/export/surface_00012.glb\n");
  EXPECT_EQ(csmfrac::glbProblem(slurp(dir / "out" / "export" / "surface_00012.glb")), "");
  r = runCli("export " + out + " --glb --frame 5 -o " + (dir / "five.glb").string(), dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(csmfrac::glbProblem(slurp(dir / "five.glb")), "");

  r = runCli("export " + out + " --glb --frame 7", dir);  // output.every is 5: frame 7 was not written
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(r.err, "csmfrac: error: " + out + "/frames/surface_00007.obj: no such frame in the run (the scene's "
                   "output.every or output.surface_obj may have left it out)\n");
  r = runCli("export " + out, dir);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(r.err, "csmfrac: error: export: say which format to write (--glb)\n");
  r = runCli("export " + (dir / "nothing").string() + " --glb", dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("nothing: not a run folder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "export" / "surface_00007.glb"));
}

// -o takes the base name, the .node or the .ele (any case); the message
// names the two files written, and no others appear.
TEST(AppsCli, MeshTetrahedralizeNamesBothFilesItWrites) {
  const fs::path dir = freshDir("mesh_out_names");
  writeText(dir / "cube.obj", kCubeObj);
  const struct {
    const char* out;
    const char* base;
  } cases[] = {{"a", "a"}, {"b.node", "b"}, {"c.ele", "c"}, {"d.ELE", "d"}, {"e.1", "e.1"}};
  for (const auto& c : cases) {
    const CommandResult r = runCli("mesh tetrahedralize " + (dir / "cube.obj").string() + " -o " +
                                       (dir / c.out).string() + " --switches pq1.414a0.1",
                                   dir);
    ASSERT_EQ(r.exitCode, 0) << c.out << ": " << r.err;
    const std::string node = (dir / (std::string(c.base) + ".node")).string();
    const std::string ele = (dir / (std::string(c.base) + ".ele")).string();
    const std::string tail = ", written to " + node + " and " + ele + "\n";
    ASSERT_GE(r.out.size(), tail.size()) << r.out;
    EXPECT_EQ(r.out.substr(r.out.size() - tail.size()), tail) << c.out;
    EXPECT_EQ(r.out.rfind((dir / "cube.obj").string() + ": 12 surface triangles -> ", 0), 0u) << r.out;
    EXPECT_TRUE(fs::exists(node)) << c.out;
    EXPECT_TRUE(fs::exists(ele)) << c.out;
  }
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) files += entry.path().extension() != ".txt" ? 1 : 0;
  EXPECT_EQ(files, 1u + 2u * std::size(cases));  // cube.obj and the pairs, no c.ele.ele or d.ELE.node
}

// An open surface is refused before TetGen runs, by `mesh tetrahedralize`
// and by a scene's mesh.file alike, naming its open edges and holes.
TEST(AppsCli, AnOpenSurfaceIsRefusedNamingItsOpenEdgesAndHoles) {
  const fs::path dir = freshDir("mesh_open");
  writeText(dir / "cube_open.obj", kOpenCubeObj);
  const std::string obj = (dir / "cube_open.obj").string();
  CommandResult r = runCli("mesh tetrahedralize " + obj + " -o " + (dir / "x.node").string(), dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(r.err, "csmfrac: error: " + obj + ": the surface is not closed: 4 open edges in 1 hole\n");
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(dir / "x.node"));
  EXPECT_FALSE(fs::exists(dir / "x.ele"));

  writeText(dir / "open.json", R"({"frames": 2, "mesh": {"file": "cube_open.obj"},
    "handles": [{"type": "fixed", "select": {"ids": [0]}}]})");
  r = runCli("run " + (dir / "open.json").string() + " --out " + (dir / "out").string(), dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(r.err, "csmfrac: error: " + (dir / "open.json").string() + ": mesh.file: " + obj +
                       ": the surface is not closed: 4 open edges in 1 hole\n");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// `mesh info` reports a surface file's own edges (an open one is described,
// not tetrahedralized) and a tet mesh's boundary: closed, manifold, open
// edges.
TEST(AppsCli, MeshInfoReportsWhetherSurfacesAndBoundariesAreClosed) {
  const fs::path dir = freshDir("mesh_info_closed");
  writeText(dir / "cube.obj", kCubeObj);
  writeText(dir / "cube_open.obj", kOpenCubeObj);
  CommandResult r = runCli("mesh info " + (dir / "cube.obj").string() + " --switches pq1.414a0.1", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\nsurface triangles:  12, 8 points (closed, consistently oriented)\n"
                       "surface edges:      18 (0 open in 0 holes, 0 non-manifold)\nvertices:"),
            std::string::npos)
      << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("\nboundary triangles: [0-9]+ \\(closed, consistently oriented\\)\n"
                                                  "boundary edges:     [0-9]+ \\(0 open in 0 holes, 0 non-manifold\\)\n")))
      << r.out;

  r = runCli("mesh info " + (dir / "cube_open.obj").string(), dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, "file:               " + (dir / "cube_open.obj").string() +
                       "\n"
                       "surface triangles:  10, 8 points (not closed: 4 open edges in 1 hole)\n"
                       "surface edges:      17 (4 open in 1 hole, 0 non-manifold)\n"
                       "tets:               none (TetGen needs a closed, manifold surface)\n");
  EXPECT_EQ(r.err, "");

  // Two tets that share only the edge 0-1: a valid mesh whose boundary is
  // closed but not manifold (that edge has four boundary triangles).
  writeText(dir / "edge.node", "6 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n4 0 -1 0\n5 0 0 -1\n");
  writeText(dir / "edge.ele", "2 4 0\n0 0 1 2 3\n1 0 1 4 5\n");
  r = runCli("mesh info " + (dir / "edge.node").string(), dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\nboundary triangles: 8 (not manifold: 1 edge shared by more than two faces)\n"
                       "boundary edges:     11 (0 open in 0 holes, 1 non-manifold)\n"),
            std::string::npos)
      << r.out;
}

namespace {

// `csmfrac bench` runs each scene with both sweeps, writes nothing but its
// report, and puts the thesis's figures beside the scenes that have them.
TEST(AppsCli, BenchRunsBothSweepsAndWritesItsReport) {
  const fs::path dir = freshDir("bench");
  writeText(dir / "bar.json", kBarScene);
  const std::string tet = csmfrac::test::shippedScenePath("single_tet");
  CommandResult r = runCli("bench " + (dir / "bar.json").string() + " " + tet + " --frames 6 --threads 2 --json " +
                               (dir / "report.json").string(),
                           dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(slurp(dir / "report.json"));
  ASSERT_EQ(report.size(), 4u);  // 2 scenes x 2 sweeps
  EXPECT_EQ(report[0]["scene"], "bar");
  EXPECT_EQ(report[0]["sweep"], "gauss_seidel");
  EXPECT_EQ(report[0]["threads"], 1);
  EXPECT_EQ(report[1]["sweep"], "jacobi");
  EXPECT_EQ(report[1]["threads"], 2);
  for (const auto& e : report) {
    EXPECT_EQ(e["frames"], 6);
    EXPECT_TRUE(e["stages_ms_per_frame"].contains("sweeps"));
    EXPECT_GT(e["ms_per_frame"]["mean"].get<double>(), 0.0);
  }
  EXPECT_FALSE(report[0].contains("thesis"));
  EXPECT_EQ(report[2]["scene"], "single_tet");
  EXPECT_EQ(report[2]["thesis"]["mean"], 2.7);
  EXPECT_EQ(report[2]["thesis"]["unit"], "ms/frame");
  EXPECT_NE(r.out.find("faster by"), std::string::npos);
  // The timings table (tests/apps/bench_table_test.cpp tests its making):
  // names, a line of units, a rule, and rows that keep to the rule's columns.
  std::istringstream table(r.out);
  std::vector<std::string> lines;
  for (std::string line; std::getline(table, line) && !line.empty() && line.rfind("ms/frame:", 0) != 0;)
    lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u + 4u * 13u) << r.out;  // header, units, rule; per run its row, 7 stages, 5 fracture parts
  EXPECT_EQ(lines[0].rfind("scene / stage", 0), 0u) << r.out;
  EXPECT_EQ(countMatches(lines[1], std::regex("ms/frame")), 4) << r.out;
  for (const std::string& line : lines) {
    EXPECT_LE(line.size(), lines[2].size()) << line;
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (lines[2][i] != ' ') continue;  // inside a column
      EXPECT_EQ(line[i], ' ') << "off its column at " << i << ": " << line << "\n" << r.out;
    }
  }
  EXPECT_FALSE(fs::exists(dir / "out"));  // no output directory: the scene's output.dir was not created
  EXPECT_FALSE(fs::exists("out/bar"));
}

TEST(AppsCli, BenchRefusesAnUnknownSweepBeforeRunning) {
  const fs::path dir = freshDir("bench_bad");
  writeText(dir / "bar.json", kBarScene);
  CommandResult r = runCli("bench " + (dir / "bar.json").string() + " --sweeps gauss_seidel,pbd", dir);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(r.err, "csmfrac: error: --sweeps: \"pbd\" is not one of \"gauss_seidel\", \"jacobi\" or \"gauss_seidel_colored\"\n");
  EXPECT_EQ(r.out, "");
  CommandResult missing = runCli("bench " + (dir / "nope.json").string(), dir);
  EXPECT_EQ(missing.exitCode, 1);
  EXPECT_NE(missing.err.find("nope.json"), std::string::npos);
}

// Offscreen rendering needs an EGL context: skipped, with the reason, where
// none can be made.
std::string noOffscreenGl() {
  try {
    csmfrac::render::HeadlessContext::create();
    return "";
  } catch (const csmfrac::Error& e) {
    return e.what();
  }
}

TEST(AppsCli, RenderWritesFramesAndAContactSheet) {
  if (const std::string why = noOffscreenGl(); !why.empty()) GTEST_SKIP() << why;
  const fs::path dir = freshDir("render");
  writeText(dir / "bar.json", kBarScene);  // 12 frames
  fs::create_directories(dir / "out");
  writeText(dir / "out" / "frame_00099.png", "stale");  // from an earlier render: removed
  writeText(dir / "out" / "notes.txt", "mine");         // not ours: kept
  const std::string out = (dir / "out").string();
  CommandResult r = runCli("render " + (dir / "bar.json").string() + " --out " + out +
                               " --every 5 --size 160x120 --no-video --quiet",
                           dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, "contact sheet: " + out + "/contact_sheet.png\n");
  for (const char* name : {"frame_00000.png", "frame_00005.png", "frame_00010.png", "frame_00012.png"}) {
    ASSERT_TRUE(fs::exists(dir / "out" / name)) << name;
    const csmfrac::render::Image frame = csmfrac::render::readImage((dir / "out" / name).string());
    EXPECT_EQ(frame.width, 160);
    EXPECT_EQ(frame.height, 120);
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "frame_00099.png"));
  EXPECT_TRUE(fs::exists(dir / "out" / "notes.txt"));
  EXPECT_FALSE(fs::exists(dir / "out" / "render.mp4"));
  // 4 frames, at full size below 320 wide, 4 to a row with 4-pixel gaps.
  const csmfrac::render::Image sheet = csmfrac::render::readImage((dir / "out" / "contact_sheet.png").string());
  EXPECT_EQ(sheet.width, 4 * 160 + 5 * 4);
  EXPECT_EQ(sheet.height, 120 + 2 * 4);
}

// --from draws a run already made, from its files: every Nth frame it
// wrote (it wrote 5, 10 and 12), and the last, with labelled sheet tiles;
// and says so when it is given no run, or a scene as well.
TEST(AppsCli, RenderFromARunDrawsItsWrittenFrames) {
  if (const std::string why = noOffscreenGl(); !why.empty()) GTEST_SKIP() << why;
  const fs::path dir = freshDir("render_from");
  writeText(dir / "bar.json", kBarScene);  // 12 frames, output every 5
  const std::string run = (dir / "run").string();
  ASSERT_EQ(runCli("run " + (dir / "bar.json").string() + " --out " + run + " -q", dir).exitCode, 0);
  CommandResult r = runCli("render --from " + run + " --every 1 --size 160x120 --no-video --quiet", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, "contact sheet: " + run + "/render/contact_sheet.png\n");
  for (const char* name : {"frame_00005.png", "frame_00010.png", "frame_00012.png"})
    EXPECT_TRUE(fs::exists(dir / "run" / "render" / name)) << name;
  EXPECT_FALSE(fs::exists(dir / "run" / "render" / "frame_00000.png"));  // a run writes no frame 0
  const csmfrac::render::Image sheet = csmfrac::render::readImage((dir / "run" / "render" / "contact_sheet.png").string());
  EXPECT_EQ(sheet.width, 3 * 160 + 4 * 4);
  // The label's ink (light grey) is in the top left corner of the first tile.
  int ink = 0;
  for (int y = 4; y < 24; ++y)
    for (int x = 4; x < 120; ++x) ink += sheet.pixel(x, y)[0] == 226 && sheet.pixel(x, y)[2] == 234;
  EXPECT_GT(ink, 30);
  // Every second written frame, and the last: 5 and 12.
  r = runCli("render --from " + run + " --every 2 --size 160x120 --no-video --quiet --out " + (dir / "two").string(), dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "two" / "frame_00005.png"));
  EXPECT_FALSE(fs::exists(dir / "two" / "frame_00010.png"));
  EXPECT_TRUE(fs::exists(dir / "two" / "frame_00012.png"));

  r = runCli("render --no-video", dir);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(r.err, "csmfrac: error: render: give a scene to simulate or --from RUN_DIR to draw, not both or neither\n");
  r = runCli("render " + (dir / "bar.json").string() + " --from " + run, dir);
  EXPECT_EQ(r.exitCode, 2);
  r = runCli("render --from " + run + " --set frames=3", dir);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--set, --frames, --threads, --backend and --gpu do not apply"), std::string::npos) << r.err;
  r = runCli("render --from " + (dir / "nothing").string(), dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("nothing: not a run folder"), std::string::npos) << r.err;
}

TEST(AppsCli, RenderMakesAnMp4WhenFfmpegIsInstalled) {
  if (const std::string why = noOffscreenGl(); !why.empty()) GTEST_SKIP() << why;
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "ffmpeg is not installed (bash scripts/install-deps.sh --video)";
  const fs::path dir = freshDir("render_mp4");
  writeText(dir / "bar.json", kBarScene);
  const std::string out = (dir / "out").string();
  CommandResult r = runCli("render " + (dir / "bar.json").string() + " --out " + out + " --every 2 --size 160x120", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("video: " + out + "/render.mp4"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(dir / "out" / "render.mp4"));
  EXPECT_GT(fs::file_size(dir / "out" / "render.mp4"), 1000u);
}

// Without ffmpeg the video that was asked for is missing, and --quiet does
// not hide that: one warning on stderr, and the PNGs are still written.
TEST(AppsCli, RenderWithoutFfmpegWarnsEvenWhenQuiet) {
  if (const std::string why = noOffscreenGl(); !why.empty()) GTEST_SKIP() << why;
  const fs::path dir = freshDir("render_no_ffmpeg");
  writeText(dir / "bar.json", kBarScene);
  const std::string out = (dir / "out").string();
  CommandResult r = runCli("render " + (dir / "bar.json").string() + " --out " + out + " --every 6 --size 160x120 -q",
                           dir, "env PATH=/nonexistent ");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err,
            "csmfrac: warning: no video: ffmpeg is not installed (scripts/install-deps.sh --video installs it; "
            "--no-video skips the video)\n");
  EXPECT_TRUE(fs::exists(dir / "out" / "contact_sheet.png"));
  EXPECT_FALSE(fs::exists(dir / "out" / "render.mp4"));
}

TEST(AppsCli, RenderRefusesBadOptionsBeforeWriting) {
  const fs::path dir = freshDir("render_bad");
  writeText(dir / "bar.json", kBarScene);
  const std::string scene = (dir / "bar.json").string(), out = (dir / "out").string();
  CommandResult size = runCli("render " + scene + " --out " + out + " --size 800by600", dir);
  EXPECT_EQ(size.exitCode, 2);
  EXPECT_EQ(size.err,
            "csmfrac: error: --size: \"800by600\" is not WIDTHxHEIGHT with each in [16, 8192] (e.g. 800x600)\n");
  CommandResult camera = runCli("render " + scene + " --out " + out + " --camera 30,95", dir);
  EXPECT_EQ(camera.exitCode, 2);
  EXPECT_EQ(camera.err, "csmfrac: error: --camera: \"30,95\" is not AZ,EL[,DIST] (degrees, elevation in [-89, 89], "
                        "distance > 0)\n");
  CommandResult garbage = runCli("render " + scene + " --out " + out + " --camera 30,20,abc", dir);
  EXPECT_EQ(garbage.exitCode, 2);
  EXPECT_NE(garbage.err.find("--camera: \"30,20,abc\" is not AZ,EL[,DIST]"), std::string::npos) << garbage.err;
  CommandResult missing = runCli("render " + (dir / "missing.json").string() + " --out " + out, dir);
  EXPECT_EQ(missing.exitCode, 1);
  EXPECT_NE(missing.err.find("missing.json"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// The viewer runs under Xvfb (a virtual X display): skipped, with the
// reason, where xvfb-run is missing.
bool haveXvfb() { return std::system("command -v xvfb-run >/dev/null 2>&1") == 0; }

const char* kHeldBarScene = R"({
  "name": "held_bar",
  "frames": 100,
  "mesh": {"generator": "grid_box", "origin": [-1, 0, -0.25], "size": [2, 0.5, 0.5], "cells": [8, 2, 2]},
  "material": {"iterations": 10},
  "solver": {"gravity": [0, 0, 0]},
  "fracture": {"enabled": false},
  "handles": [{"type": "fixed", "select": {"box": {"min": [-2, -1, -1], "max": [-0.99, 1, 1]}}}]
})";

TEST(AppsCli, ViewerUnderXvfbDragsAVertexWritesAScreenshotAndExits) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed (Debian: xvfb, xauth)";
  const fs::path dir = freshDir("view");
  writeText(dir / "bar.json", kHeldBarScene);
  const std::string shot = (dir / "shot.png").string(), report = (dir / "report.json").string();
  // Pressed at the window's centre (the bar's middle) at frame 5, dragged
  // 120 pixels right and 80 up over 20 frames, held to frame 40.
  CommandResult r = runCli("view " + (dir / "bar.json").string() +
                               " --size 640x480 --frames 40 --drag '5:320,240->440,160' --screenshot " + shot +
                               " --report " + report,
                           dir, "xvfb-run -a -s '-screen 0 800x600x24' ");
  if (r.exitCode == 1 && (r.err.find("cannot create a window") != std::string::npos ||
                          r.err.find("cannot open a window") != std::string::npos))
    GTEST_SKIP() << "no OpenGL 3.3 window under Xvfb: " << r.err;
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const csmfrac::render::Image image = csmfrac::render::readImage(shot);
  EXPECT_EQ(image.width, 640);
  EXPECT_EQ(image.height, 480);
  int bright = 0;  // the lit bar and the panel
  for (std::size_t i = 0; i + 2 < image.rgb.size(); i += 3) bright += image.rgb[i + 2] > 120 ? 1 : 0;
  EXPECT_GT(bright, 640 * 480 / 100);

  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["frames"], 40);
  EXPECT_EQ(j["steps"], 40);
  ASSERT_TRUE(j["grab"].is_object()) << j.dump();
  const auto& g = j["grab"];
  EXPECT_GE(g["vertices"].get<int>(), 1);
  // Held where the mouse left it: the vertex sits on its target ...
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(g["end"][k].get<double>(), g["target"][k].get<double>(), 1e-5);
  // ... which moved with the mouse: 120 right and 80 up on the screen (the
  // vertex is the hit triangle's corner nearest the click, a few pixels off it).
  EXPECT_EQ(g["mouse_start"], nlohmann::json::array({320.0, 240.0}));
  EXPECT_NEAR(g["start_pixel"][0].get<double>(), 320.0, 40.0);
  EXPECT_NEAR(g["start_pixel"][1].get<double>(), 240.0, 40.0);
  EXPECT_NEAR(g["end_pixel"][0].get<double>() - g["start_pixel"][0].get<double>(), 120.0, 6.0);
  EXPECT_NEAR(g["end_pixel"][1].get<double>() - g["start_pixel"][1].get<double>(), -80.0, 6.0);
  double moved = 0.0;
  for (int k = 0; k < 3; ++k) moved += std::pow(g["end"][k].get<double>() - g["start"][k].get<double>(), 2);
  EXPECT_GT(std::sqrt(moved), 0.2);

  // The same drag pressed on the background orbits: 0.3 degrees a pixel,
  // from the default azimuth 35 and elevation 22; nothing is grabbed.
  CommandResult orbit = runCli("view " + (dir / "bar.json").string() +
                                   " --size 640x480 --frames 30 --drag '2:20,20->120,70' --report " + report,
                               dir, "xvfb-run -a -s '-screen 0 800x600x24' ");
  ASSERT_EQ(orbit.exitCode, 0) << orbit.err;
  std::ifstream in2(report);
  const nlohmann::json o = nlohmann::json::parse(in2);
  EXPECT_TRUE(o["grab"].is_null());
  EXPECT_NEAR(o["camera"]["azimuth"].get<double>(), 35.0 - 0.3 * 100, 1e-4);
  EXPECT_NEAR(o["camera"]["elevation"].get<double>(), 22.0 + 0.3 * 50, 1e-4);
}

TEST(AppsCli, ViewerThrowsABallThatKnocksTheCubeAway) {
  // A 0.5 m cube at rest on a floor; --throw presses T with the mouse at
  // the window's centre (the cube) at frame 5: the ball flies from the eye
  // and pushes the cube away. Without the throw it stays put.
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed (Debian: xvfb, xauth)";
  const fs::path dir = freshDir("view_throw");
  writeText(dir / "cube.json", R"({"frames": 100,
  "mesh": {"generator": "grid_box", "origin": [-0.25, 0, -0.25], "size": [0.5, 0.5, 0.5], "cells": [4, 4, 4]},
  "colliders": [{"type": "plane"}], "fracture": {"enabled": false}})");
  auto centreAfter = [&](const std::string& extra, int& thrown) {
    const std::string report = (dir / "report.json").string();
    CommandResult r = runCli("view " + (dir / "cube.json").string() + " --size 640x480 --frames 90 " + extra +
                                 " --report " + report,
                             dir, "xvfb-run -a -s '-screen 0 800x600x24' ");
    if (r.exitCode == 1 && r.err.find("window") != std::string::npos) return std::vector<double>{};
    EXPECT_EQ(r.exitCode, 0) << r.err;
    std::ifstream in(report);
    const nlohmann::json j = nlohmann::json::parse(in);
    thrown = j["thrown"].get<int>();
    return j["center_of_mass"].get<std::vector<double>>();
  };
  int thrown = -1;
  const std::vector<double> still = centreAfter("", thrown);
  if (still.empty()) GTEST_SKIP() << "no OpenGL 3.3 window under Xvfb";
  EXPECT_EQ(thrown, 0);
  const std::vector<double> hit = centreAfter("--throw '5:320,240'", thrown);
  ASSERT_EQ(hit.size(), 3u);
  EXPECT_EQ(thrown, 1);
  EXPECT_NEAR(std::hypot(still[0], still[2]), 0.0, 0.01);  // at rest where it was
  EXPECT_GT(std::hypot(hit[0] - still[0], hit[2] - still[2]), 0.1);  // knocked along the floor
  EXPECT_EQ(runCli("view " + (dir / "cube.json").string() + " --throw 5:x", dir).err,
            "csmfrac: error: --throw: \"5:x\" is not FRAME:X,Y (window pixels, e.g. 10:640,400)\n");
}

TEST(AppsCli, ViewerRefusesBadOptionsAndSaysWhenThereIsNoDisplay) {
  const fs::path dir = freshDir("view_bad");
  writeText(dir / "bar.json", kHeldBarScene);
  const std::string scene = (dir / "bar.json").string();
  CommandResult drag = runCli("view " + scene + " --frames 2 --drag '5:320,240-440,160'", dir);
  EXPECT_EQ(drag.exitCode, 2);
  EXPECT_EQ(drag.err, "csmfrac: error: --drag: \"5:320,240-440,160\" is not FRAME:X,Y->X,Y (window pixels, e.g. "
                      "10:640,400->800,300)\n");
  CommandResult shot = runCli("view " + scene + " --screenshot x.png", dir);
  EXPECT_EQ(shot.exitCode, 2);
  EXPECT_EQ(shot.err, "csmfrac: error: --screenshot needs --frames N (the frame after which the window is written)\n");
  CommandResult folder = runCli("view " + scene + " --frames 2 --report " + (dir / "no" / "r.json").string(), dir);
  EXPECT_EQ(folder.exitCode, 1);
  EXPECT_EQ(folder.err, "csmfrac: error: --report: " + (dir / "no" / "r.json").string() + ": the folder " +
                            (dir / "no").string() + " does not exist\n");
  CommandResult noDisplay = runCli("view " + scene + " --frames 2", dir, "env -u DISPLAY -u WAYLAND_DISPLAY ");
  EXPECT_EQ(noDisplay.exitCode, 1);
  // One line: GLFW's own message (its words vary with its version) is part
  // of ours, not printed before it.
  EXPECT_TRUE(std::regex_match(noDisplay.err,
                               std::regex("csmfrac: error: view: cannot open a window( \\(GLFW: [^\n]*\\))?; on a "
                                          "machine without a display use `csmfrac render`, or run the viewer under "
                                          "xvfb-run\n")))
      << noDisplay.err;
  EXPECT_NE(noDisplay.err.find("(GLFW: "), std::string::npos) << noDisplay.err;
}

}  // namespace

// A run stopped by SIGINT ends at a frame boundary with exit status 130, a
// summary marked interrupted, timings.csv complete, and no temporary file.
TEST(AppsCli, InterruptedRunStopsCleanlyAndSaysSo) {
  fs::path dir = freshDir("interrupt");
  writeText(dir / "bar.json", kBarScene);
  const fs::path out = dir / "out";
  // Signalled once the run has written its first frame (so the handler is
  // in place), or after 20 s at most.
  // `set -m`: a background job of a script ignores SIGINT otherwise (and
  // csmfrac keeps an ignored SIGINT ignored). Unstopped, the run would end
  // by itself in some 30 s and fail the test.
  const std::string script = "set -m; " + std::string(CSMFRAC_CLI_PATH) + " run " + (dir / "bar.json").string() +
                             " --frames 200000 --set output.every=100000 -q --out " + out.string() + " 2>" +
                             (dir / "err.txt").string() + " & p=$!; for i in $(seq 200); do [ -e " +
                             (out / "timings.csv.tmp").string() +
                             "$p ] && break; sleep 0.1; done; sleep 0.2; kill -INT $p; wait $p; echo $? >" +
                             (dir / "rc.txt").string();
  ASSERT_EQ(std::system(("bash -c '" + script + "' 2>/dev/null").c_str()), 0);  // (bash's job notices)
  EXPECT_EQ(slurp(dir / "rc.txt"), "130\n");
  const std::string err = slurp(dir / "err.txt");
  EXPECT_NE(err.find("interrupted after frame "), std::string::npos) << err;
  EXPECT_EQ(countMatches(err, std::regex("\n")), 1) << err;
  const std::string summary = slurp(out / "summary.json");
  EXPECT_NE(summary.find("\"interrupted\": true"), std::string::npos) << summary;
  const std::string csv = slurp(out / "timings.csv");
  const std::smatch frames = [&] {
    std::smatch m;
    std::regex_search(summary, m, std::regex("\"frames\": ([0-9]+)"));
    return m;
  }();
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(countMatches(csv, std::regex("\n")), std::stoi(frames[1]) + 1);  // the header and one row a frame
  char last[32];
  std::snprintf(last, sizeof last, "surface_%05d.obj", std::stoi(frames[1]));
  EXPECT_TRUE(fs::exists(out / "frames" / last)) << last << ": the frame it stopped at is written";
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

// Errors found after the scene checks (a handle that selects nothing, masses
// past single precision) name the scene and the key, exit 1, and leave the
// earlier run's output whole; an output folder that cannot be one is refused
// before anything is built or written.
TEST(AppsCli, LateErrorsNameSceneAndKeyAndLeaveOutputAlone) {
  fs::path dir = freshDir("late");
  const std::string scene = (dir / "bar.json").string();
  writeText(dir / "bar.json", kBarScene);
  const std::string out = " --out " + (dir / "out").string();
  ASSERT_EQ(runCli("run " + scene + out + " -q", dir).exitCode, 0);
  const std::string summaryBefore = slurp(dir / "out" / "summary.json");

  CommandResult r = runCli("run " + scene + out + " --set \"handles.1.select.box.min=[5,5,5]\"" +
                               " --set \"handles.1.select.box.max=[6,6,6]\"",
                           dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(r.err, "csmfrac: error: " + scene + ": handles.1.select: handle \"right\" selects no vertex of the mesh\n");

  r = runCli("run " + scene + out + " --set \"mesh.size=[1e13,1e13,1e13]\" --set handles=[]", dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(r.err.rfind("csmfrac: error: " + scene + ": mesh: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("outside single-precision range"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir / "out" / "summary.json"), summaryBefore);

  writeText(dir / "a_file", "x");
  r = runCli("run " + scene + " --out " + (dir / "a_file" / "sub").string(), dir);
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(r.err, "csmfrac: error: " + (dir / "a_file" / "sub").string() + ": cannot write output there: its parent " +
                       (dir / "a_file").string() + " exists and is not a folder\n");
  EXPECT_EQ(slurp(dir / "a_file"), "x");
  // The folder is checked before the mesh is read (a mesh can take minutes).
  writeText(dir / "nomesh.json", R"({"mesh": {"file": "nope.node"}})");
  r = runCli("run " + (dir / "nomesh.json").string() + " --out " + (dir / "a_file" / "sub").string(), dir);
  EXPECT_NE(r.err.find("cannot write output there"), std::string::npos) << r.err;
}

// --strict: a run that turned unstable (here a 1e20 N force) finishes, says
// so once, and exits 3; without --strict it exits 0 with the same warning.
TEST(AppsCli, StrictTurnsAnUnstableRunIntoExitStatus3) {
  fs::path dir = freshDir("strict");
  const std::string scene = (dir / "bar.json").string();
  writeText(dir / "bar.json", kBarScene);
  const std::string force =
      " --set \"handles.1={\\\"name\\\": \\\"push\\\", \\\"type\\\": \\\"force\\\", \\\"force\\\": [1e20, 0, 0], "
      "\\\"select\\\": {\\\"box\\\": {\\\"min\\\": [0.99, -1, -1], \\\"max\\\": [1.01, 1, 1]}}}\"";
  CommandResult r = runCli("run " + scene + " -q --out " + (dir / "a").string() + force, dir);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("warning: " + scene + ": unstable from frame 1: "), std::string::npos) << r.err;
  r = runCli("run " + scene + " -q --strict --out " + (dir / "b").string() + force, dir);
  EXPECT_EQ(r.exitCode, 3) << r.err;
  EXPECT_EQ(countMatches(r.err, std::regex("\n")), 1) << r.err;
  EXPECT_TRUE(fs::exists(dir / "b" / "summary.json"));
  EXPECT_EQ(runCli("run " + scene + " -q --strict --out " + (dir / "c").string(), dir).exitCode, 0);
}

// SIGINT while TetGen works: its child is killed with it, nothing is
// written, one line says so, exit status 130.
TEST(AppsCli, InterruptedTetGenLeavesNoChildAndNoFile) {
  fs::path dir = freshDir("interrupt_tetgen");
  writeText(dir / "cube.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
            "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n");
  const fs::path node = dir / "interrupted_big.node";
  // About a million tets: seconds of TetGen, signalled once its child runs.
  const std::string script = "set -m; " + std::string(CSMFRAC_CLI_PATH) + " mesh tetrahedralize " +
                             (dir / "cube.obj").string() + " -o " + node.string() + " --switches pq1.2a2e-6 2>" +
                             (dir / "err.txt").string() +
                             " & p=$!; for i in $(seq 200); do c=$(pgrep -P $p) && break; sleep 0.05; done;" +
                             " sleep 0.3; kill -INT $p; wait $p; echo $? >" + (dir / "rc.txt").string() +
                             "; sleep 0.2; kill -0 $c 2>/dev/null && echo $c >" + (dir / "left.txt").string() +
                             "; true";
  ASSERT_EQ(std::system(("bash -c '" + script + "' 2>/dev/null").c_str()), 0);  // (bash's job notices)
  EXPECT_EQ(slurp(dir / "rc.txt"), "130\n");
  EXPECT_EQ(slurp(dir / "err.txt"),
            "csmfrac: error: " + (dir / "cube.obj").string() + ": TetGen stopped: interrupted\n");
  EXPECT_FALSE(fs::exists(dir / "left.txt")) << "TetGen's child outlived csmfrac";
  EXPECT_FALSE(fs::exists(node));
  EXPECT_FALSE(fs::exists(dir / "interrupted_big.ele"));
}
