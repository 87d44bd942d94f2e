// Scene files: defaults, every validation rule (each error must name the key
// path at fault), --set overrides, syntax errors with line/column, the
// shipped scenes, and docs/scenes.md kept in step with the code.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "csmfrac/error.hpp"
#include "csmfrac/mesh_io.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"

namespace csmfrac {
namespace {

namespace fs = std::filesystem;

const std::string kSource = "t.json";
const std::string kMinimal = R"({"mesh": {"generator": "single_tet"}})";

// A scene with a valid mesh plus the given top-level members.
std::string withMesh(const std::string& members) {
  return R"({"mesh": {"generator": "single_tet"}, )" + members + "}";
}

// A scene with one handle (plus the mesh).
std::string withHandle(const std::string& handle) { return withMesh(R"("handles": [)" + handle + "]"); }

struct Failure {
  bool thrown = false;
  ErrorKind kind = ErrorKind::Usage;
  std::string message;
};

Failure failureOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  Failure failure;
  try {
    parseScene(text, kSource, "scenes", overrides);
  } catch (const Error& e) {
    failure.thrown = true;
    failure.kind = e.kind();
    failure.message = e.what();
  }
  return failure;
}

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

// The common case: a Scene error whose message starts with the file and
// names `path`, and contains `detail`.
void expectSceneError(const std::string& text, const std::string& path, const std::string& detail,
                      const std::vector<std::string>& overrides = {}) {
  SCOPED_TRACE(text);
  const Failure failure = failureOf(text, overrides);
  ASSERT_TRUE(failure.thrown) << "expected an error naming " << path;
  EXPECT_EQ(failure.kind, ErrorKind::Scene) << failure.message;
  EXPECT_EQ(failure.message.rfind(kSource + ": ", 0), 0u) << failure.message;
  EXPECT_TRUE(contains(failure.message, path));
  EXPECT_TRUE(contains(failure.message, detail));
}

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

fs::path sourceDir() { return fs::path(CSMFRAC_SOURCE_DIR); }

// A fresh folder under the system temp dir, removed at the end of the test.
class SceneFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    m_dir = fs::temp_directory_path() / (std::string("csmfrac_scene_") + info->name());
    fs::remove_all(m_dir);
    fs::create_directories(m_dir);
  }
  void TearDown() override { fs::remove_all(m_dir); }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path path = m_dir / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  fs::path m_dir;
};

bool inBox(const Vec3d& p, const Selection& s) {
  for (int a = 0; a < 3; ++a) {
    if (p[a] < s.boxMin[a] || p[a] > s.boxMax[a]) return false;
  }
  return true;
}

// ---- defaults -----------------------------------------------------------------

TEST(SceneDefaults, MinimalSceneHasEveryDefault) {
  const Scene scene = parseScene(kMinimal, "scenes/my_scene.json", "scenes");
  EXPECT_EQ(scene.path, "");
  EXPECT_EQ(scene.name, "my_scene");
  EXPECT_EQ(scene.description, "");
  EXPECT_EQ(scene.frames, 300);
  EXPECT_EQ(scene.mesh.kind, MeshSource::Kind::SingleTet);
  EXPECT_EQ(scene.mesh.edgeLength, 1.0);

  const MaterialSettings& m = scene.world.material;
  EXPECT_EQ(m.density, 1000.0);
  EXPECT_EQ(m.alpha, 0.9);
  EXPECT_EQ(m.iterations, 100);
  EXPECT_EQ(m.damping, 10.0);

  const SolverSettings& s = scene.world.solver;
  EXPECT_EQ(s.sweep, SweepType::GaussSeidel);
  EXPECT_EQ(s.dtSeconds, 1.0 / 60.0);
  EXPECT_EQ(s.gravity, (Vec3d{0.0, -9.81, 0.0}));
  EXPECT_EQ(s.threads, 1);
  EXPECT_EQ(s.substeps, 1);
  EXPECT_EQ(s.rotationIterations, 2);
  EXPECT_EQ(s.coldRotationIterations, 30);
  EXPECT_EQ(s.damping, 0.0);

  const FractureSettings& f = scene.world.fracture;
  EXPECT_TRUE(f.enabled);
  EXPECT_EQ(f.mode, FractureMode::Thesis);
  EXPECT_EQ(f.maxPerStep, 1);
  EXPECT_EQ(f.cooldownSteps, 10);
  EXPECT_EQ(f.threshold, 1.5);
  EXPECT_EQ(f.snap, 0.05);
  EXPECT_EQ(f.priorityRatio, 0.5);
  EXPECT_EQ(f.minPiece, 2.0);
  EXPECT_TRUE(f.run);
  EXPECT_EQ(f.runFraction, 0.25);
  EXPECT_EQ(f.recoil, 0.0);

  EXPECT_TRUE(scene.world.handles.empty());
  EXPECT_EQ(scene.output.dir, "out/my_scene");
  EXPECT_EQ(scene.output.every, 1);
  EXPECT_TRUE(scene.output.surfaceObj);
  EXPECT_TRUE(scene.output.restObj);
  EXPECT_TRUE(scene.output.vtu);
}

TEST(SceneDefaults, WritingEveryDefaultGivesTheSameScene) {
  const std::string full = R"({
    "name": "my_scene", "description": "", "frames": 300,
    "mesh": {"generator": "single_tet", "edge": 1},
    "material": {"density": 1000, "alpha": 0.9, "iterations": 100, "damping": 10},
    "solver": {"sweep": "gauss_seidel", "backend": "cpu", "dt": 0.016666666666666666,
               "gravity": [0, -9.81, 0], "threads": 1, "substeps": 1, "rotation_iterations": 2,
               "cold_rotation_iterations": 30, "damping": 0, "chebyshev_rho": 0.999},
    "fracture": {"enabled": true, "mode": "thesis", "max_per_step": 1, "cooldown_steps": 10,
                 "threshold": 1.5, "snap": 0.05, "priority_ratio": 0.5, "min_piece": 2, "run": true,
                 "run_fraction": 0.25, "recoil": 0},
    "handles": [],
    "output": {"dir": "out/my_scene", "every": 1, "surface_obj": true, "rest_obj": true, "vtu": true}
  })";
  const Scene a = parseScene(kMinimal, "my_scene.json", "");
  const Scene b = parseScene(full, "other.json", "");
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.mesh.edgeLength, b.mesh.edgeLength);
  EXPECT_EQ(a.world.material.density, b.world.material.density);
  EXPECT_EQ(a.world.material.alpha, b.world.material.alpha);
  EXPECT_EQ(a.world.material.iterations, b.world.material.iterations);
  EXPECT_EQ(a.world.solver.dtSeconds, b.world.solver.dtSeconds);
  EXPECT_EQ(a.world.solver.gravity, b.world.solver.gravity);
  EXPECT_EQ(a.world.solver.rotationIterations, b.world.solver.rotationIterations);
  EXPECT_EQ(a.world.solver.coldRotationIterations, b.world.solver.coldRotationIterations);
  EXPECT_EQ(a.world.solver.chebyshevRho, b.world.solver.chebyshevRho);
  EXPECT_EQ(a.world.fracture.threshold, b.world.fracture.threshold);
  EXPECT_EQ(a.world.fracture.cooldownSteps, b.world.fracture.cooldownSteps);
  EXPECT_EQ(a.world.fracture.snap, b.world.fracture.snap);
  EXPECT_EQ(a.world.fracture.priorityRatio, b.world.fracture.priorityRatio);
  EXPECT_EQ(a.world.fracture.minPiece, b.world.fracture.minPiece);
  EXPECT_EQ(a.world.fracture.run, b.world.fracture.run);
  EXPECT_EQ(a.world.fracture.runFraction, b.world.fracture.runFraction);
  EXPECT_EQ(a.world.fracture.recoil, b.world.fracture.recoil);
  EXPECT_EQ(a.output.dir, b.output.dir);
}

TEST(SceneDefaults, NameDefaultsToStemAndSetsOutputDir) {
  EXPECT_EQ(parseScene(kMinimal, "a/b/pull.test.json", "").name, "pull.test");
  EXPECT_EQ(parseScene(kMinimal, "", "").name, "scene");
  const Scene named = parseScene(withMesh(R"("name": "bar")"), kSource, "");
  EXPECT_EQ(named.name, "bar");
  EXPECT_EQ(named.output.dir, "out/bar");
  const Scene dir = parseScene(withMesh(R"("name": "bar", "output": {"every": 3})"), kSource, "");
  EXPECT_EQ(dir.output.dir, "out/bar");
  EXPECT_EQ(dir.output.every, 3);
}

TEST(SceneDefaults, ToStringMatchesSceneSpellings) {
  EXPECT_STREQ(toString(SweepType::GaussSeidel), "gauss_seidel");
  EXPECT_STREQ(toString(SweepType::Jacobi), "jacobi");
  EXPECT_STREQ(toString(FractureMode::Thesis), "thesis");
  EXPECT_STREQ(toString(FractureMode::Multi), "multi");
  const Scene scene = parseScene(withMesh(R"("solver": {"sweep": "jacobi"}, "fracture": {"mode": "multi"})"),
                                 kSource, "");
  EXPECT_EQ(scene.world.solver.sweep, SweepType::Jacobi);
  EXPECT_EQ(scene.world.fracture.mode, FractureMode::Multi);
}

// ---- mesh sources --------------------------------------------------------------

TEST(SceneMesh, FileIsResolvedAgainstTheSceneFolder) {
  const Scene scene = parseScene(R"({"mesh": {"file": "../data/cube.node"}})", kSource, "proj/scenes");
  EXPECT_EQ(scene.mesh.kind, MeshSource::Kind::File);
  EXPECT_EQ(scene.mesh.file, "proj/data/cube.node");
  EXPECT_EQ(scene.mesh.switches, "");
  EXPECT_EQ(parseScene(R"({"mesh": {"file": "m.msh"}})", kSource, "").mesh.file, "m.msh");
  EXPECT_EQ(parseScene(R"({"mesh": {"file": "/abs/m.MSH"}})", kSource, "scenes").mesh.file, "/abs/m.MSH");
  const Scene surface = parseScene(R"({"mesh": {"file": "bunny.obj", "switches": "pq1.2a0.01"}})", kSource, "s");
  EXPECT_EQ(surface.mesh.file, "s/bunny.obj");
  EXPECT_EQ(surface.mesh.switches, "pq1.2a0.01");
}

TEST(SceneMesh, Generators) {
  const Scene tet = parseScene(R"({"mesh": {"generator": "single_tet", "edge": 2.5}})", kSource, "");
  EXPECT_EQ(tet.mesh.kind, MeshSource::Kind::SingleTet);
  EXPECT_EQ(tet.mesh.edgeLength, 2.5);

  const Scene grid = parseScene(
      R"({"mesh": {"generator": "grid_box", "origin": [1, 2, 3], "size": [4, 5, 6], "cells": [7, 8, 9]}})",
      kSource, "");
  EXPECT_EQ(grid.mesh.kind, MeshSource::Kind::GridBox);
  EXPECT_EQ(grid.mesh.origin, (Vec3d{1, 2, 3}));
  EXPECT_EQ(grid.mesh.size, (Vec3d{4, 5, 6}));
  EXPECT_EQ(grid.mesh.cells[0], 7);
  EXPECT_EQ(grid.mesh.cells[1], 8);
  EXPECT_EQ(grid.mesh.cells[2], 9);

  const Scene gridDefaults = parseScene(R"({"mesh": {"generator": "grid_box"}})", kSource, "");
  EXPECT_EQ(gridDefaults.mesh.origin, (Vec3d{0, 0, 0}));
  EXPECT_EQ(gridDefaults.mesh.size, (Vec3d{1, 1, 1}));
  EXPECT_EQ(gridDefaults.mesh.cells[0], 4);

  const Scene box = parseScene(R"({"mesh": {"generator": "tetgen_box", "size": [2, 1, 1]}})", kSource, "");
  EXPECT_EQ(box.mesh.kind, MeshSource::Kind::TetGenBox);
  EXPECT_EQ(box.mesh.switches, kDefaultTetGenSwitches);
  EXPECT_EQ(box.mesh.size, (Vec3d{2, 1, 1}));
  const Scene boxSwitches =
      parseScene(R"({"mesh": {"generator": "tetgen_box", "switches": "pq1.2"}})", kSource, "");
  EXPECT_EQ(boxSwitches.mesh.switches, "pq1.2");
}

TEST(SceneMesh, Errors) {
  expectSceneError("{}", "mesh", "missing required key");
  expectSceneError(R"({"mesh": 3})", "mesh", "expected an object, got 3");
  expectSceneError(R"({"mesh": {}})", "mesh", "needs \"file\" or \"generator\"");
  expectSceneError(R"({"mesh": {"file": "a.node", "generator": "grid_box"}})", "mesh", "not both");
  expectSceneError(R"({"mesh": {"generatr": "grid_box"}})", "unknown key \"mesh.generatr\"", "allowed here");
  expectSceneError(R"({"mesh": {"generator": "cube"}})", "mesh.generator",
                   "\"cube\" is not one of \"single_tet\", \"grid_box\" or \"tetgen_box\"");
  expectSceneError(R"({"mesh": {"generator": 1}})", "mesh.generator", "expected a string, got 1");
  expectSceneError(R"({"mesh": {"generator": "grid_box", "reorder": "hilbert"}})", "mesh.reorder",
                   "\"hilbert\" is not one of \"none\" or \"morton\"");
  expectSceneError(R"({"mesh": {"generator": "grid_box", "edge": 1}})", "mesh.edge",
                   "is not used by generator \"grid_box\"");
  expectSceneError(R"({"mesh": {"generator": "single_tet", "cells": [1, 1, 1]}})", "mesh.cells",
                   "is not used by generator \"single_tet\"");
  expectSceneError(R"({"mesh": {"generator": "grid_box", "switches": "pq"}})", "mesh.switches",
                   "is not used by generator");
  expectSceneError(R"({"mesh": {"generator": "tetgen_box", "cells": [1, 1, 1]}})", "mesh.cells",
                   "is not used by generator");
  expectSceneError(R"({"mesh": {"generator": "single_tet", "edge": 0}})", "mesh.edge",
                   "0 is out of range (0, inf)");
  expectSceneError(R"({"mesh": {"generator": "grid_box", "size": [1, -2, 1]}})", "mesh.size.1",
                   "-2 is out of range (0, inf)");
  expectSceneError(R"({"mesh": {"generator": "grid_box", "origin": [1, 2]}})", "mesh.origin",
                   "expected an array of 3 numbers, got an array of 2 elements");
  expectSceneError(R"({"mesh": {"generator": "grid_box", "cells": [4, 0, 4]}})", "mesh.cells.1",
                   "0 is out of range [1, 1000]");
  expectSceneError(R"({"mesh": {"generator": "grid_box", "cells": [4, 2.5, 4]}})", "mesh.cells.1",
                   "expected an integer, got 2.5");
  expectSceneError(R"({"mesh": {"generator": "grid_box", "cells": 4}})", "mesh.cells",
                   "expected an array of 3 integers, got 4");
  expectSceneError(R"({"mesh": {"file": "a.node", "edge": 1}})", "mesh.edge", "only used with \"generator\"");
  expectSceneError(R"({"mesh": {"file": ""}})", "mesh.file", "must not be empty");
  expectSceneError(R"({"mesh": {"file": "cube.txt"}})", "mesh.file", "no supported extension");
  expectSceneError(R"({"mesh": {"file": "cube"}})", "mesh.file", "no supported extension");
  expectSceneError(R"({"mesh": {"file": "cube.node", "switches": "pq"}})", "mesh.switches",
                   "only used when \"file\" is a surface");
  expectSceneError(R"({"mesh": {"file": "cube.stl", "switches": 1.4}})", "mesh.switches", "expected a string");
}

// Each axis is within [1, 1000], but the product is not: 6e9 tets would
// overflow the 32-bit indices and ask for ~96 GB.
TEST(SceneMesh, GridBoxTotalTetCountIsLimited) {
  const Failure huge = failureOf(R"({"mesh": {"generator": "grid_box", "cells": [1000, 1000, 1000]}})");
  ASSERT_TRUE(huge.thrown);
  EXPECT_EQ(huge.kind, ErrorKind::Scene);
  EXPECT_EQ(huge.message,
            "t.json: mesh.cells: [1000,1000,1000] gives 6000000000 tetrahedra (6 per cell), more than the limit "
            "of 67108864");
  const Failure viaSet = failureOf(R"({"mesh": {"generator": "grid_box"}})", {"mesh.cells=[1000,1000,12]"});
  ASSERT_TRUE(viaSet.thrown);
  EXPECT_EQ(viaSet.message,
            "t.json: mesh.cells: [1000,1000,12] gives 72000000 tetrahedra (6 per cell), more than the limit "
            "of 67108864");
  // 66,000,000 tets is within the limit (parsed only; no mesh is built).
  const Scene edge = parseScene(R"({"mesh": {"generator": "grid_box", "cells": [1000, 1000, 11]}})", kSource, "");
  EXPECT_EQ(edge.mesh.cells[2], 11);
}

// ---- top level, material, solver, fracture, output ----------------------------

TEST(SceneErrors, TopLevel) {
  const Failure notObject = failureOf("[1, 2]");
  ASSERT_TRUE(notObject.thrown);
  EXPECT_EQ(notObject.kind, ErrorKind::Scene);
  EXPECT_EQ(notObject.message, "t.json: expected a JSON object at the top level, got an array of 2 elements");
  const Failure null = failureOf("null", {"mesh.generator=single_tet"});
  ASSERT_TRUE(null.thrown);
  EXPECT_EQ(null.message, "t.json: expected a JSON object at the top level, got null");

  const Failure unknown = failureOf(withMesh(R"("materal": {})"));
  ASSERT_TRUE(unknown.thrown);
  EXPECT_EQ(unknown.kind, ErrorKind::Scene);
  EXPECT_EQ(unknown.message,
            "t.json: unknown key \"materal\" (allowed here: name, description, frames, mesh, objects, transform, initial, "
            "material, solver, fracture, handles, colliders, contact, output)");

  expectSceneError(withMesh(R"("name": 5)"), "name", "expected a string, got 5");
  expectSceneError(withMesh(R"("name": "")"), "name", "must not be empty");
  expectSceneError(withMesh(R"("name": "a/b")"), "name", "must be a single folder name");
  expectSceneError(withMesh(R"("name": "..")"), "name", "must be a single folder name");
  expectSceneError(withMesh(R"("description": ["x"])"), "description", "expected a string, got an array");
  expectSceneError(withMesh(R"("frames": 0)"), "frames", "0 is out of range [1, 10000000]");
  expectSceneError(withMesh(R"("frames": 10000001)"), "frames", "10000001 is out of range [1, 10000000]");
  expectSceneError(withMesh(R"("frames": 18446744073709551615)"), "frames", "is out of range");
  expectSceneError(withMesh(R"("frames": 1e30)"), "frames", "expected an integer");
  expectSceneError(withMesh(R"("frames": 10.0)"), "frames", "expected an integer, got 10.0");
  expectSceneError(withMesh(R"("frames": "10")"), "frames", "expected an integer, got \"10\"");
}

TEST(SceneErrors, ExactMessageFormat) {
  const Failure alpha = failureOf(withMesh(R"("material": {"alpha": 1.5})"));
  ASSERT_TRUE(alpha.thrown);
  EXPECT_EQ(alpha.message, "t.json: material.alpha: 1.5 is out of range (0, 1]");

  const Failure typo = failureOf(withMesh(R"("material": {"alhpa": 0.5})"));
  ASSERT_TRUE(typo.thrown);
  EXPECT_EQ(typo.message, "t.json: unknown key \"material.alhpa\" (allowed here: density, alpha, iterations, damping, youngs_modulus)");

  const Failure youngs = failureOf(withMesh(R"("material": {"youngs_modulus": 1e-40})"));
  ASSERT_TRUE(youngs.thrown);
  EXPECT_EQ(youngs.message, "t.json: material.youngs_modulus: 1e-40 is out of range 0 or [1, 1e+12]");

  const Failure type = failureOf(withMesh(R"("material": {"alpha": "high"})"));
  ASSERT_TRUE(type.thrown);
  EXPECT_EQ(type.message, "t.json: material.alpha: expected a number, got \"high\"");
}

struct RangeCase {
  const char* path;   // dotted key path
  const char* value;  // JSON text
  const char* range;  // expected range text
};

// Each out-of-range value is tested twice: written in the file and given as
// an override, and both must give the same message.
TEST(SceneErrors, OutOfRangeNamesPathValueAndRange) {
  const RangeCase cases[] = {
      {"material.density", "0", "[1e-06, 1e+09]"},
      {"material.density", "-1", "[1e-06, 1e+09]"},
      // Beyond float range: 1e300 became inf and 1e-300 zero in the masses.
      {"material.density", "1e+300", "[1e-06, 1e+09]"},
      {"material.density", "1e-300", "[1e-06, 1e+09]"},
      {"material.density", "1000000001", "[1e-06, 1e+09]"},
      {"material.alpha", "0", "(0, 1]"},
      {"material.alpha", "1.5", "(0, 1]"},
      {"material.iterations", "0", "[1, 10000]"},
      {"material.iterations", "10001", "[1, 10000]"},
      {"solver.dt", "0", "(0, 1]"},
      {"solver.dt", "2", "(0, 1]"},
      {"solver.threads", "0", "[1, 256]"},
      {"solver.threads", "257", "[1, 256]"},
      {"solver.substeps", "0", "[1, 1000]"},
      {"solver.substeps", "1001", "[1, 1000]"},
      {"solver.rotation_iterations", "0", "[1, 100]"},
      {"solver.rotation_iterations", "101", "[1, 100]"},
      {"solver.cold_rotation_iterations", "0", "[1, 1000]"},
      {"solver.cold_rotation_iterations", "1001", "[1, 1000]"},
      {"material.damping", "-1", "[0, 1000)"},
      {"material.damping", "1000", "[0, 1000)"},
      {"solver.damping", "-0.5", "[0, 1000)"},
      {"solver.damping", "1000", "[0, 1000)"},
      {"solver.chebyshev_rho", "-0.1", "[0, 0.99999]"},
      {"solver.chebyshev_rho", "0.999999", "[0, 0.99999]"},
      {"fracture.max_per_step", "0", "[1, 1000]"},
      {"fracture.max_per_step", "1001", "[1, 1000]"},
      {"fracture.cooldown_steps", "-1", "[0, 100000]"},
      {"fracture.cooldown_steps", "100001", "[0, 100000]"},
      {"fracture.threshold", "1", "(1, inf)"},
      {"fracture.threshold", "0.5", "(1, inf)"},
      {"output.every", "0", "[1, 2147483647]"},
      {"fracture.snap", "0.5", "[0, 0.45]"},
      {"fracture.priority_ratio", "-0.1", "[0, 1]"},
      {"fracture.priority_ratio", "1.5", "[0, 1]"},
      {"fracture.run_fraction", "-1", "[0, 1]"},
      {"fracture.run_fraction", "2", "[0, 1]"},
      {"fracture.recoil", "-0.5", "[0, 1]"},
      {"fracture.recoil", "1.01", "[0, 1]"},
      {"fracture.neck", "-0.1", "[0, 1]"},
      {"fracture.neck", "1.5", "[0, 1]"},
      {"fracture.min_piece", "-1", "[0, 1000]"},
      {"fracture.min_piece", "1001", "[0, 1000]"},
  };
  for (const RangeCase& c : cases) {
    const std::string path = c.path;
    const std::string section = path.substr(0, path.find('.'));
    const std::string key = path.substr(path.find('.') + 1);
    const std::string expected =
        "t.json: " + path + ": " + std::string(c.value) + " is out of range " + c.range;

    const Failure inFile = failureOf(withMesh("\"" + section + "\": {\"" + key + "\": " + c.value + "}"));
    ASSERT_TRUE(inFile.thrown) << path << "=" << c.value;
    EXPECT_EQ(inFile.kind, ErrorKind::Scene);
    EXPECT_EQ(inFile.message, expected);

    const Failure viaSet = failureOf(kMinimal, {path + "=" + c.value});
    ASSERT_TRUE(viaSet.thrown) << path << "=" << c.value;
    EXPECT_EQ(viaSet.message, expected);
  }
}

TEST(SceneErrors, ValuesAtTheEdgeOfTheirRangeAreAccepted) {
  const Scene scene = parseScene(kMinimal, kSource, "",
                                 {"material.alpha=1", "material.density=1e9", "material.iterations=10000",
                                  "solver.dt=1",
                                  "solver.threads=256", "solver.damping=0", "solver.chebyshev_rho=0", "fracture.cooldown_steps=0",
                                  "fracture.threshold=1.000001", "frames=10000000", "solver.substeps=1000"});
  EXPECT_EQ(scene.world.material.alpha, 1.0);
  EXPECT_EQ(scene.world.material.density, 1e9);
  EXPECT_EQ(parseScene(kMinimal, kSource, "", {"material.density=1e-6"}).world.material.density, 1e-6);
  EXPECT_EQ(scene.world.material.iterations, 10000);
  EXPECT_EQ(scene.world.solver.dtSeconds, 1.0);
  EXPECT_EQ(scene.world.solver.threads, 256);
  EXPECT_EQ(scene.world.solver.chebyshevRho, 0.0);
  EXPECT_EQ(scene.world.fracture.cooldownSteps, 0);
  EXPECT_EQ(scene.world.fracture.threshold, 1.000001);
  EXPECT_EQ(scene.frames, 10000000);
  EXPECT_EQ(scene.world.solver.substeps, 1000);
  EXPECT_EQ(parseScene(kMinimal, kSource, "", {"fracture.neck=0"}).world.fracture.neck, 0.0);
  EXPECT_EQ(parseScene(kMinimal, kSource, "", {"fracture.neck=1"}).world.fracture.neck, 1.0);
}

TEST(SceneErrors, WrongTypesNamePathAndType) {
  expectSceneError(withMesh(R"("material": [])"), "material", "expected an object, got an empty array");
  expectSceneError(withMesh(R"("material": {"iterations": 5.5})"), "material.iterations",
                   "expected an integer, got 5.5");
  expectSceneError(withMesh(R"("solver": {"dt": "fast"})"), "solver.dt", "expected a number, got \"fast\"");
  expectSceneError(withMesh(R"("solver": {"dt": true})"), "solver.dt", "expected a number, got true");
  expectSceneError(withMesh(R"("solver": {"gravity": [0, -9.81]})"), "solver.gravity",
                   "expected an array of 3 numbers");
  expectSceneError(withMesh(R"("solver": {"gravity": [0, "down", 0]})"), "solver.gravity.1",
                   "expected a number, got \"down\"");
  expectSceneError(withMesh(R"("solver": {"gravity": {"y": -9.81}})"), "solver.gravity",
                   "expected an array of 3 numbers, got an object");
  expectSceneError(withMesh(R"("solver": {"sweep": "gs"})"), "solver.sweep",
                   "\"gs\" is not one of \"gauss_seidel\", \"jacobi\" or \"gauss_seidel_colored\"");
  expectSceneError(withMesh(R"("solver": {"sweep": 0})"), "solver.sweep", "expected a string, got 0");
  expectSceneError(withMesh(R"("solver": {"backend": "cuda"})"), "solver.backend",
                   "there is no CUDA backend; the GPU backend is \"vulkan\"");
  expectSceneError(withMesh(R"("solver": {"backend": "gpu"})"), "solver.backend",
                   "\"gpu\" is not one of \"cpu\", \"vulkan\" or \"auto\"");
  expectSceneError(withMesh(R"("solver": {"backend": "vulkan"})"), "solver.backend",
                   "\"vulkan\" runs the \"jacobi\" and \"gauss_seidel_colored\" sweeps, not the sequential "
                   "\"gauss_seidel\"");
  // The compliant model runs on the GPU as well.
  EXPECT_NO_THROW(parseScene(withMesh(R"("solver": {"backend": "vulkan", "sweep": "jacobi"}, "material": {"youngs_modulus": 1e6})"), "t.json", "."));
  expectSceneError(withMesh(R"("solver": {"gpu": -1})"), "solver.gpu", "out of range");
  expectSceneError(withMesh(R"("solver": {"thread": 4})"), "unknown key \"solver.thread\"", "threads");
  expectSceneError(withMesh(R"("fracture": {"enabled": 1})"), "fracture.enabled", "expected true or false, got 1");
  expectSceneError(withMesh(R"("fracture": {"run": "yes"})"), "fracture.run", "expected true or false, got \"yes\"");
  expectSceneError(withMesh(R"("fracture": {"mode": "single"})"), "fracture.mode",
                   "\"single\" is not one of \"thesis\" or \"multi\"");
  expectSceneError(withMesh(R"("fracture": {"gamma": 1.5})"), "unknown key \"fracture.gamma\"", "threshold");
  expectSceneError(withMesh(R"("fracture": null)"), "fracture", "expected an object, got null");
  expectSceneError(withMesh(R"("output": {"dir": ""})"), "output.dir", "must not be empty");
  expectSceneError(withMesh(R"("output": {"vtu": "yes"})"), "output.vtu", "expected true or false, got \"yes\"");
  expectSceneError(withMesh(R"("output": {"surface_obj": 0})"), "output.surface_obj", "expected true or false");
  expectSceneError(withMesh(R"("output": {"rest_obj": null})"), "output.rest_obj", "expected true or false");
  expectSceneError(withMesh(R"("output": {"every": 2.0})"), "output.every", "expected an integer");
  expectSceneError(withMesh(R"("output": {"formats": "obj"})"), "unknown key \"output.formats\"", "allowed here");
  expectSceneError(withMesh(R"("output": {"format": "obj"})"), "output.format", "\"obj\" is not one of \"binary\" or \"ascii\"");
}

// ---- handles --------------------------------------------------------------------

TEST(SceneHandles, AllThreeTypes) {
  const Scene scene = parseScene(withMesh(R"("handles": [
      {"type": "fixed", "select": {"box": {"min": [0, 0.9, 0], "max": [1, 1, 1]}}},
      {"name": "pull", "type": "scripted", "select": {"sphere": {"center": [0, 0, 0], "radius": 0.1}},
       "keyframes": [{"t": 0, "offset": [0, 0, 0]}, {"t": 1.5, "offset": [0, -1, 0.5]}]},
      {"name": "push", "type": "force", "select": {"ids": [3, 0, 4294967295]}, "force": [1, 2, 3],
       "start": 0.5, "end": 2}
    ])"),
                                 kSource, "");
  const std::vector<HandleSpec>& h = scene.world.handles;
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0].name, "handle0");
  EXPECT_EQ(h[0].type, HandleSpec::Type::Fixed);
  EXPECT_EQ(h[0].select.kind, Selection::Kind::Box);
  EXPECT_EQ(h[0].select.boxMin, (Vec3d{0, 0.9, 0}));
  EXPECT_EQ(h[0].select.boxMax, (Vec3d{1, 1, 1}));
  EXPECT_TRUE(h[0].keyframes.empty());

  EXPECT_EQ(h[1].name, "pull");
  EXPECT_EQ(h[1].type, HandleSpec::Type::Scripted);
  EXPECT_EQ(h[1].select.kind, Selection::Kind::Sphere);
  EXPECT_EQ(h[1].select.radius, 0.1);
  ASSERT_EQ(h[1].keyframes.size(), 2u);
  EXPECT_EQ(h[1].keyframes[1].timeSeconds, 1.5);
  EXPECT_EQ(h[1].keyframes[1].offset, (Vec3d{0, -1, 0.5}));

  EXPECT_EQ(h[2].type, HandleSpec::Type::Force);
  EXPECT_EQ(h[2].select.kind, Selection::Kind::Ids);
  EXPECT_EQ(h[2].select.ids, (std::vector<uint32_t>{3, 0, 4294967295u}));
  EXPECT_EQ(h[2].force, (Vec3d{1, 2, 3}));
  EXPECT_EQ(h[2].startSeconds, 0.5);
  EXPECT_EQ(h[2].endSeconds, 2.0);

  const Scene open = parseScene(
      withHandle(R"({"type": "force", "select": {"ids": [1]}, "force": [0, 1, 0]})"), kSource, "");
  EXPECT_EQ(open.world.handles[0].startSeconds, 0.0);
  EXPECT_TRUE(std::isinf(open.world.handles[0].endSeconds));
}

TEST(SceneHandles, RotationKeysOfScriptedHandles) {
  const std::string box = R"("select": {"box": {"min": [0, 0, 0], "max": [1, 1, 1]}})";
  const Scene twisted = parseScene(withHandle(R"({"type": "scripted", )" + box + R"(, "axis": [2, 0, 0],
      "pivot": [0.5, 0.5, 0.5], "keyframes": [{"t": 0, "offset": [0, 0, 0]},
      {"t": 2, "offset": [0, 0, 0], "angle": 180}]})"),
                                   kSource, "");
  const HandleSpec& h = twisted.world.handles[0];
  EXPECT_EQ(h.axis, (Vec3d{1, 0, 0}));  // normalized
  ASSERT_TRUE(h.pivot.has_value());
  EXPECT_EQ(*h.pivot, (Vec3d{0.5, 0.5, 0.5}));
  EXPECT_EQ(h.keyframes[0].angleDegrees, 0.0);
  EXPECT_EQ(h.keyframes[1].angleDegrees, 180.0);

  const Scene plain = parseScene(
      withHandle(R"({"type": "scripted", )" + box + R"(, "keyframes": [{"t": 0, "offset": [0, 0, 0]}]})"), kSource, "");
  EXPECT_EQ(plain.world.handles[0].axis, (Vec3d{0, 0, 1}));
  EXPECT_FALSE(plain.world.handles[0].pivot.has_value());

  expectSceneError(withHandle(R"({"type": "scripted", )" + box + R"(, "axis": [0, 0, 0],
      "keyframes": [{"t": 0, "offset": [0, 0, 0]}]})"),
                   "handles.0.axis", "must not be zero");
  expectSceneError(withHandle(R"({"type": "scripted", )" + box + R"(,
      "keyframes": [{"t": 0, "offset": [0, 0, 0], "angle": 1e9}]})"),
                   "handles.0.keyframes.0.angle", "");
  expectSceneError(withHandle(R"({"type": "fixed", )" + box + R"(, "axis": [1, 0, 0]})"), "handles.0.axis",
                   "only allowed for \"scripted\" handles");
  expectSceneError(withHandle(R"({"type": "force", )" + box + R"(, "force": [1, 0, 0], "pivot": [0, 0, 0]})"),
                   "handles.0.pivot", "only allowed for \"scripted\" handles");
}

TEST(SceneHandles, Errors) {
  const std::string box = R"("select": {"box": {"min": [0, 0, 0], "max": [1, 1, 1]}})";
  expectSceneError(withMesh(R"("handles": {})"), "handles", "expected an array, got an object");
  expectSceneError(withMesh(R"("handles": [3])"), "handles.0", "expected an object, got 3");
  expectSceneError(withHandle("{" + box + "}"), "handles.0.type", "missing required key");
  expectSceneError(withHandle(R"({"type": "pinned", )" + box + "}"), "handles.0.type",
                   "\"pinned\" is not one of \"fixed\", \"scripted\" or \"force\"");
  expectSceneError(withHandle(R"({"type": "fixed"})"), "handles.0.select", "missing required key");
  expectSceneError(withHandle(R"({"type": "fixed", "selct": {}})"), "unknown key \"handles.0.selct\"",
                   "allowed here");
  expectSceneError(withHandle(R"({"name": "", "type": "fixed", )" + box + "}"), "handles.0.name",
                   "must not be empty");
  expectSceneError(withHandle(R"({"type": "fixed", "select": {}})"), "handles.0.select",
                   "needs exactly one of \"box\", \"sphere\" or \"ids\", got 0");
  expectSceneError(withHandle(R"({"type": "fixed", "select": {"ids": [1], "sphere": {}}})"),
                   "handles.0.select", "needs exactly one of");
  expectSceneError(withHandle(R"({"type": "fixed", "select": {"cube": {}}})"),
                   "unknown key \"handles.0.select.cube\"", "box, sphere, ids");
  expectSceneError(withHandle(R"({"type": "fixed", "select": {"box": {"min": [0, 0, 0]}}})"),
                   "handles.0.select.box.max", "missing required key");
  expectSceneError(withHandle(R"({"type": "fixed", "select": {"box": {"min": [0, 0, 0], "max": [1, 1, 1],
                   "mx": 1}}})"),
                   "unknown key \"handles.0.select.box.mx\"", "min, max");
  expectSceneError(withHandle(R"({"type": "fixed", "select": {"box": {"min": [0, 0, "a"], "max": [1, 1, 1]}}})"),
                   "handles.0.select.box.min.2", "expected a number");
  expectSceneError(withHandle(R"({"type": "fixed", "select": {"sphere": {"center": [0, 0, 0]}}})"),
                   "handles.0.select.sphere.radius", "missing required key");
  expectSceneError(withHandle(R"({"type": "fixed", "select": {"sphere": {"center": [0, 0, 0], "radius": 0}}})"),
                   "handles.0.select.sphere.radius", "0 is out of range (0, inf)");
  expectSceneError(withHandle(R"({"type": "fixed", "select": {"sphere": {"radius": 1}}})"),
                   "handles.0.select.sphere.center", "missing required key");
  expectSceneError(withHandle(R"({"type": "fixed", "select": {"ids": []}})"), "handles.0.select.ids",
                   "must list at least one vertex id");
  expectSceneError(withHandle(R"({"type": "fixed", "select": {"ids": [1, -1]}})"), "handles.0.select.ids.1",
                   "-1 is out of range [0, 4294967295]");
  expectSceneError(withHandle(R"({"type": "fixed", "select": {"ids": [4294967296]}})"),
                   "handles.0.select.ids.0", "is out of range [0, 4294967295]");
  expectSceneError(withHandle(R"({"type": "fixed", "select": {"ids": [1.5]}})"), "handles.0.select.ids.0",
                   "expected a non-negative integer, got 1.5");
  expectSceneError(withHandle(R"({"type": "fixed", "select": {"ids": 1}})"), "handles.0.select.ids",
                   "expected an array, got 1");

  // Type-specific keys.
  expectSceneError(withHandle(R"({"type": "scripted", )" + box + "}"), "handles.0.keyframes",
                   "missing required key");
  expectSceneError(withHandle(R"({"type": "scripted", "keyframes": [], )" + box + "}"), "handles.0.keyframes",
                   "must list at least one keyframe");
  expectSceneError(withHandle(R"({"type": "fixed", "keyframes": [{"t": 0, "offset": [0, 0, 0]}], )" + box + "}"),
                   "handles.0.keyframes", "only allowed for \"scripted\" handles (this one is \"fixed\")");
  expectSceneError(withHandle(R"({"type": "force", "force": [0, 0, 0], "keyframes": [], )" + box + "}"),
                   "handles.0.keyframes", "only allowed for \"scripted\" handles (this one is \"force\")");
  expectSceneError(withHandle(R"({"type": "fixed", "force": [0, 1, 0], )" + box + "}"), "handles.0.force",
                   "only allowed for \"force\" handles");
  expectSceneError(withHandle(R"({"type": "scripted", "keyframes": [{"t": 0, "offset": [0, 0, 0]}],
                   "start": 1, )" + box + "}"),
                   "handles.0.start", "only allowed for \"force\" handles (this one is \"scripted\")");
  expectSceneError(withHandle(R"({"type": "fixed", "end": 1, )" + box + "}"), "handles.0.end",
                   "only allowed for \"force\" handles");
  expectSceneError(withHandle(R"({"type": "force", )" + box + "}"), "handles.0.force", "missing required key");
  expectSceneError(withHandle(R"({"type": "force", "force": [1, 2], )" + box + "}"), "handles.0.force",
                   "expected an array of 3 numbers");
  expectSceneError(withHandle(R"({"type": "force", "force": [0, 1, 0], "start": -1, )" + box + "}"),
                   "handles.0.start", "-1 is out of range [0, inf)");
  expectSceneError(withHandle(R"({"type": "force", "force": [0, 1, 0], "start": 2, "end": 1, )" + box + "}"),
                   "handles.0.end", "1 must be greater than start (2)");
  expectSceneError(withHandle(R"({"type": "force", "force": [0, 1, 0], "end": 0, )" + box + "}"),
                   "handles.0.end", "must be greater than start");

  // Keyframes.
  const auto scripted = [&](const std::string& keyframes) {
    return withHandle(R"({"type": "scripted", "keyframes": )" + keyframes + ", " + box + "}");
  };
  expectSceneError(scripted(R"({"t": 0})"), "handles.0.keyframes", "expected an array, got an object");
  expectSceneError(scripted(R"([{"t": 0}])"), "handles.0.keyframes.0.offset", "missing required key");
  expectSceneError(scripted(R"([{"offset": [0, 0, 0]}])"), "handles.0.keyframes.0.t", "missing required key");
  expectSceneError(scripted(R"([{"t": -0.5, "offset": [0, 0, 0]}])"), "handles.0.keyframes.0.t",
                   "-0.5 is out of range [0, inf)");
  expectSceneError(scripted(R"([{"t": 0, "offset": [0, 0, 0]}, {"t": 1, "offset": [0, 0, 0]},
                               {"t": 1, "offset": [1, 0, 0]}])"),
                   "handles.0.keyframes.2.t", "1 must be greater than the previous keyframe's t (1)");
  expectSceneError(scripted(R"([{"t": 1, "offset": [0, 0, 0]}, {"t": 0.5, "offset": [0, 0, 0]}])"),
                   "handles.0.keyframes.1.t", "must be greater than the previous keyframe's t");
  expectSceneError(scripted(R"([{"t": 0, "offset": [0, 0, 0], "ease": "in"}])"),
                   "unknown key \"handles.0.keyframes.0.ease\"", "t, offset");
  expectSceneError(scripted(R"([{"t": 0, "offset": 0}])"), "handles.0.keyframes.0.offset",
                   "expected an array of 3 numbers, got 0");
}

TEST(SceneHandles, ErrorsInLaterHandlesUseTheirIndex) {
  const std::string first = R"({"name": "top", "type": "fixed", "select": {"ids": [0]}})";
  const Failure box = failureOf(withMesh(R"("handles": [)" + first + R"(,
      {"type": "fixed", "select": {"box": {"min": [0, 1, 0], "max": [1, 0.5, 1]}}}])"));
  ASSERT_TRUE(box.thrown);
  EXPECT_EQ(box.message,
            "t.json: handles.1.select.box.min: [0,1,0] exceeds max [1,0.5,1] in y "
            "(min must be <= max in every component)");

  expectSceneError(withMesh(R"("handles": [)" + first + "," + first + "]"), "handles.1.name",
                   "\"top\" is already the name of handles.0");
  // Default names take part in the uniqueness check too.
  expectSceneError(withMesh(R"("handles": [{"type": "fixed", "select": {"ids": [0]}},
                                           {"name": "handle0", "type": "fixed", "select": {"ids": [1]}}])"),
                   "handles.1.name", "already the name of handles.0");
}

// ---- syntax and files -------------------------------------------------------------

TEST(SceneSyntax, ErrorsGiveLineAndColumn) {
  const Failure trailing = failureOf("{\n  \"frames\": 10,\n  \"mesh\": }\n");
  ASSERT_TRUE(trailing.thrown);
  EXPECT_EQ(trailing.kind, ErrorKind::Parse);
  EXPECT_EQ(trailing.message.rfind("t.json:3:11: ", 0), 0u) << trailing.message;
  EXPECT_TRUE(contains(trailing.message, "unexpected '}'"));
  EXPECT_FALSE(contains(trailing.message, "[json.exception"));

  const Failure comma = failureOf("{\n  \"frames\": 10,\n}");
  ASSERT_TRUE(comma.thrown);
  EXPECT_EQ(comma.kind, ErrorKind::Parse);
  EXPECT_EQ(comma.message.rfind("t.json:3:1: ", 0), 0u) << comma.message;

  const Failure unclosed = failureOf("{\"name\": \"abc");
  ASSERT_TRUE(unclosed.thrown);
  EXPECT_EQ(unclosed.kind, ErrorKind::Parse);
  EXPECT_EQ(unclosed.message.rfind("t.json:1:", 0), 0u) << unclosed.message;

  const Failure overflow = failureOf("{\n\"frames\": 1e400}");
  ASSERT_TRUE(overflow.thrown);
  EXPECT_EQ(overflow.kind, ErrorKind::Parse);
  EXPECT_EQ(overflow.message.rfind("t.json:2:11: ", 0), 0u) << overflow.message;
  EXPECT_TRUE(contains(overflow.message, "1e400"));
}

TEST(SceneSyntax, EmptyTextIsAClearError) {
  for (const char* text : {"", "  \n\t\n"}) {
    const Failure empty = failureOf(text);
    ASSERT_TRUE(empty.thrown);
    EXPECT_EQ(empty.kind, ErrorKind::Parse);
    EXPECT_EQ(empty.message, "t.json: the scene file is empty (expected a JSON object)");
  }
}

TEST(SceneSyntax, DuplicateKeysAreErrorsNamingThePath) {
  const Failure top = failureOf(R"({"frames": 1, "mesh": {"generator": "single_tet"}, "frames": 2})");
  ASSERT_TRUE(top.thrown);
  EXPECT_EQ(top.kind, ErrorKind::Parse);
  EXPECT_EQ(top.message, "t.json: duplicate key \"frames\"");

  const Failure nested = failureOf(withMesh(R"("material": {"alpha": 0.5, "alpha": 0.6})"));
  ASSERT_TRUE(nested.thrown);
  EXPECT_EQ(nested.message, "t.json: duplicate key \"material.alpha\"");

  const Failure inArray = failureOf(withMesh(R"("handles": [{"name": "a", "type": "fixed", "select": {"ids": [[1], 2]}},
      {"name": "b", "select": {"ids": [1]}, "name": "c"}])"));
  ASSERT_TRUE(inArray.thrown);
  EXPECT_EQ(inArray.message, "t.json: duplicate key \"handles.1.name\"");

  // The same key in different objects is fine.
  EXPECT_NO_THROW(parseScene(withMesh(R"("handles": [{"name": "a", "type": "fixed", "select": {"ids": [0]}},
      {"name": "b", "type": "fixed", "select": {"ids": [1]}}])"),
                             kSource, ""));
}

TEST_F(SceneFiles, UnreadableMissingAndEmptyFiles) {
  const std::string missing = (m_dir / "nope.json").string();
  try {
    loadScene(missing);
    ADD_FAILURE() << "no error for a missing file";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io);
    EXPECT_EQ(std::string(e.what()).rfind(missing + ": cannot open the scene file", 0), 0u) << e.what();
  }
  try {
    loadScene(m_dir.string());
    ADD_FAILURE() << "no error for a directory";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io);
    EXPECT_TRUE(contains(e.what(), "it is a directory"));
  }
  const fs::path empty = write("empty.json", "");
  try {
    loadScene(empty.string());
    ADD_FAILURE() << "no error for an empty file";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Parse);
    EXPECT_EQ(std::string(e.what()), empty.string() + ": the scene file is empty (expected a JSON object)");
  }
}

TEST_F(SceneFiles, LoadSceneResolvesMeshAgainstItsFolderAndNamesItselfInErrors) {
  fs::create_directories(m_dir / "scenes");
  const fs::path path = write("scenes/pull.json", R"({"mesh": {"file": "../data/m.node"},
      "material": {"alpha": 2}})");
  try {
    loadScene(path.string());
    ADD_FAILURE() << "alpha = 2 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ": material.alpha: 2 is out of range (0, 1]");
  }
  const Scene scene = loadScene(path.string(), {"material.alpha=1"});
  EXPECT_EQ(scene.path, path.string());
  EXPECT_EQ(scene.name, "pull");
  EXPECT_EQ(scene.mesh.file, (m_dir / "data" / "m.node").lexically_normal().string());
}

TEST_F(SceneFiles, MeshErrorsNameTheSceneAndKey) {
  const fs::path path = write("broken.json", R"({"mesh": {"file": "missing.node"}})");
  const Scene scene = loadScene(path.string());
  try {
    loadSceneMesh(scene);
    ADD_FAILURE() << "no error for a missing mesh file";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path.string() + ": mesh.file: ", 0), 0u) << message;
    EXPECT_TRUE(contains(message, "missing.node"));
  }
}

// ---- overrides ---------------------------------------------------------------------

TEST(SceneOverrides, ValuesAreJsonOrPlainStrings) {
  const Scene scene = parseScene(kMinimal, kSource, "",
                                 {"material.alpha=0.5", "solver.sweep=jacobi", "name=\"quoted\"",
                                  "solver.gravity=[0, 0, -1]", "fracture.enabled=false", "frames=12",
                                  "description=two words", "output.dir=", "output.dir=out/x"});
  EXPECT_EQ(scene.world.material.alpha, 0.5);
  EXPECT_EQ(scene.world.solver.sweep, SweepType::Jacobi);
  EXPECT_EQ(scene.name, "quoted");
  EXPECT_EQ(scene.world.solver.gravity, (Vec3d{0, 0, -1}));
  EXPECT_FALSE(scene.world.fracture.enabled);
  EXPECT_EQ(scene.frames, 12);
  EXPECT_EQ(scene.description, "two words");
  EXPECT_EQ(scene.output.dir, "out/x");  // the later override wins
}

TEST(SceneOverrides, WholeObjectsAndArrayElements) {
  const std::string scene = withMesh(R"("handles": [
      {"name": "top", "type": "fixed", "select": {"box": {"min": [0, 0, 0], "max": [1, 1, 1]}}},
      {"name": "bottom", "type": "scripted", "select": {"ids": [0]},
       "keyframes": [{"t": 0, "offset": [0, 0, 0]}, {"t": 1, "offset": [0, -1, 0]}]}])");
  const Scene s = parseScene(scene, kSource, "",
                             {"handles.1.keyframes.1.t=0.5", "handles.0.select.box.max.1=2",
                              "handles.1.keyframes.0.offset=[0,0.25,0]", "material={\"iterations\": 7}",
                              "mesh.edge=3"});
  EXPECT_EQ(s.world.handles[1].keyframes[1].timeSeconds, 0.5);
  EXPECT_EQ(s.world.handles[1].keyframes[0].offset, (Vec3d{0, 0.25, 0}));
  EXPECT_EQ(s.world.handles[0].select.boxMax, (Vec3d{1, 2, 1}));
  EXPECT_EQ(s.world.material.iterations, 7);
  EXPECT_EQ(s.mesh.edgeLength, 3.0);

  // An override's value is checked exactly like the file's.
  expectSceneError(scene, "handles.1.keyframes.1.t", "must be greater than the previous keyframe's t",
                   {"handles.1.keyframes.1.t=0"});
  expectSceneError(scene, "handles.0.keyframes", "only allowed for \"scripted\" handles",
                   {"handles.0.keyframes=[]"});
}

TEST(SceneOverrides, MissingKeysAreCreatedAndThenValidated) {
  // No "material" in the scene: the override creates it.
  EXPECT_EQ(parseScene(kMinimal, kSource, "", {"material.alpha=0.25"}).world.material.alpha, 0.25);
  expectSceneError(kMinimal, "unknown key \"material.alhpa\"", "allowed here", {"material.alhpa=0.5"});
  expectSceneError(kMinimal, "unknown key \"materal\"", "allowed here", {"materal.alpha=0.5"});
  expectSceneError(kMinimal, "unknown key \"solver.sweeps\"", "allowed here", {"solver.sweeps=jacobi"});
  // Values that do not parse as JSON become strings, and fail as strings.
  expectSceneError(kMinimal, "frames", "expected an integer, got \"1e400\"", {"frames=1e400"});
  expectSceneError(kMinimal, "frames", "expected an integer, got 1e+20", {"frames=100000000000000000000"});
  expectSceneError(kMinimal, "solver.sweep", "\"fast\" is not one of", {"solver.sweep=fast"});
  expectSceneError(kMinimal, "name", "expected a string, got 123", {"name=123"});
  expectSceneError(kMinimal, "frames", "expected an integer, got \"", {"frames=\xff\xfe"});
}

TEST(SceneOverrides, PathErrorsNameTheOverrideAndPath) {
  const std::string scene = withMesh(R"("handles": [
      {"name": "a", "type": "fixed", "select": {"ids": [0]}},
      {"name": "b", "type": "fixed", "select": {"ids": [1]}}])");

  const Failure range = failureOf(scene, {"handles.5.type=fixed"});
  ASSERT_TRUE(range.thrown);
  EXPECT_EQ(range.kind, ErrorKind::Scene);
  EXPECT_EQ(range.message,
            "t.json: --set \"handles.5.type=fixed\": handles.5: index 5 is out of range (valid: 0 to 1)");

  const Failure nested = failureOf(scene, {"handles.0.select.ids.3=4"});
  ASSERT_TRUE(nested.thrown);
  EXPECT_TRUE(contains(nested.message, "handles.0.select.ids.3: index 3 is out of range (valid: 0 to 0)"));

  expectSceneError(kMinimal, "handles.0", "\"handles\" does not exist", {"handles.0.type=fixed"});
  expectSceneError(withMesh(R"("handles": [])"), "handles.0", "the array is empty", {"handles.0.type=fixed"});
  expectSceneError(scene, "handles.first", "expected an array index, got \"first\"", {"handles.first.name=x"});
  expectSceneError(withMesh(R"("frames": 10)"), "--set \"frames.x=1\": frames", "is 10, not an object or array",
                   {"frames.x=1"});

  for (const char* bad : {"material.alpha", "=3", "material..alpha=3", "material.alpha.=3"}) {
    const Failure usage = failureOf(kMinimal, {bad});
    ASSERT_TRUE(usage.thrown) << bad;
    EXPECT_EQ(usage.kind, ErrorKind::Usage) << bad;
    EXPECT_EQ(usage.message.rfind("t.json: --set \"" + std::string(bad) + "\": ", 0), 0u) << usage.message;
  }
}

// ---- shipped scenes -------------------------------------------------------------------

TEST(SceneShipped, SingleTetMatchesThesisTable72) {
  const std::string path = (sourceDir() / "scenes" / "single_tet.json").string();
  const Scene scene = loadScene(path);
  EXPECT_EQ(scene.name, "single_tet");
  EXPECT_FALSE(scene.description.empty());
  EXPECT_EQ(scene.frames, 150);
  EXPECT_EQ(scene.mesh.kind, MeshSource::Kind::SingleTet);
  EXPECT_EQ(scene.mesh.edgeLength, 1.0);
  EXPECT_EQ(scene.world.fracture.threshold, 1.271939);
  EXPECT_EQ(scene.world.material.alpha, 0.9);
  EXPECT_EQ(scene.world.material.iterations, 5);
  EXPECT_EQ(scene.world.solver.dtSeconds, 1.0 / 60.0);
  EXPECT_EQ(scene.world.solver.sweep, SweepType::GaussSeidel);

  // Protocol of §7.1: apex fixed, base pulled down 0.6 over 1 s; then one
  // base corner is pulled 0.6 to +x over 1 s while the other two stay.
  const std::vector<HandleSpec>& h = scene.world.handles;
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0].name, "top");
  EXPECT_EQ(h[0].type, HandleSpec::Type::Fixed);
  EXPECT_EQ(h[1].name, "bottom_left");
  EXPECT_EQ(h[1].type, HandleSpec::Type::Scripted);
  ASSERT_EQ(h[1].keyframes.size(), 2u);
  EXPECT_EQ(h[1].keyframes[1].timeSeconds, 1.0);
  EXPECT_EQ(h[1].keyframes[1].offset, (Vec3d{0, -0.6, 0}));
  EXPECT_EQ(h[2].name, "bottom_right");
  ASSERT_EQ(h[2].keyframes.size(), 3u);
  EXPECT_EQ(h[2].keyframes[0].offset, (Vec3d{0, 0, 0}));
  EXPECT_EQ(h[2].keyframes[1].offset, (Vec3d{0, -0.6, 0}));
  EXPECT_EQ(h[2].keyframes[2].timeSeconds, 2.0);
  EXPECT_EQ(h[2].keyframes[2].offset, (Vec3d{0.6, -0.6, 0}));
}

TEST(SceneShipped, SingleTetHandlesSelectApexAndBase) {
  const Scene scene = loadScene((sourceDir() / "scenes" / "single_tet.json").string());
  const RawTetMesh mesh = loadSceneMesh(scene);
  ASSERT_EQ(mesh.points.size(), 4u);
  int top = 0, bottom = 0, right = 0;
  for (const Vec3d& p : mesh.points) {
    const bool inTop = inBox(p, scene.world.handles[0].select);
    const bool inLeft = inBox(p, scene.world.handles[1].select);
    const bool inRight = inBox(p, scene.world.handles[2].select);
    EXPECT_LE(int(inTop) + int(inLeft) + int(inRight), 1);
    const bool inBottom = inLeft || inRight;
    top += inTop;
    bottom += inBottom;
    right += inRight;
    if (inTop) {
      EXPECT_NEAR(p.y, std::sqrt(2.0 / 3.0), 1e-9);  // apex of the unit regular tet
    }
    if (inBottom) {
      EXPECT_NEAR(p.y, 0.0, 1e-9);
    }
  }
  EXPECT_EQ(top, 1);
  EXPECT_EQ(bottom, 3);
  EXPECT_EQ(right, 1);  // the corner at +x
}

TEST(SceneShipped, CubePullMatchesThesisTable73) {
  const Scene scene = loadScene((sourceDir() / "scenes" / "cube_pull.json").string());
  EXPECT_EQ(scene.name, "cube_pull");
  EXPECT_FALSE(scene.description.empty());
  EXPECT_EQ(scene.frames, 300);
  EXPECT_EQ(scene.mesh.kind, MeshSource::Kind::File);
  EXPECT_EQ(fs::path(scene.mesh.file), (sourceDir() / "data" / "cube494.node").lexically_normal());
  EXPECT_EQ(scene.world.fracture.threshold, 1.5);
  EXPECT_EQ(scene.world.material.alpha, 0.9);
  EXPECT_EQ(scene.world.material.iterations, 100);
  EXPECT_EQ(scene.world.solver.sweep, SweepType::GaussSeidel);
  EXPECT_EQ(scene.world.solver.dtSeconds, 1.0 / 60.0);

  const std::vector<HandleSpec>& h = scene.world.handles;
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0].type, HandleSpec::Type::Fixed);
  EXPECT_EQ(h[0].select.boxMin.y, 0.95);
  for (int i : {1, 2}) {
    EXPECT_EQ(h[i].type, HandleSpec::Type::Scripted);
    EXPECT_EQ(h[i].select.boxMax.y, 0.4);
    ASSERT_GE(h[i].keyframes.size(), 2u);
    EXPECT_EQ(h[i].keyframes[1].timeSeconds, 2.0);
    EXPECT_EQ(h[i].keyframes[1].offset, (Vec3d{0, -0.8, 0}));  // both pull down together
  }
  EXPECT_EQ(h[1].select.boxMax.x, 0.45);
  EXPECT_EQ(h[2].select.boxMin.x, 0.55);
  ASSERT_EQ(h[1].keyframes.size(), 2u);  // the left one then stays
  ASSERT_EQ(h[2].keyframes.size(), 3u);  // the right one moves sideways
  EXPECT_EQ(h[2].keyframes[2].timeSeconds, 4.0);
  EXPECT_EQ(h[2].keyframes[2].offset, (Vec3d{0.8, -0.8, 0}));
}

TEST(SceneShipped, CubePullHandlesSelectTheTopFaceAndTwoLowerBlocks) {
  const Scene scene = loadScene((sourceDir() / "scenes" / "cube_pull.json").string());
  const RawTetMesh mesh = loadSceneMesh(scene);
  // The thesis cube has 494 vertices; TetGen's nearest count is 495 (data/README.md).
  EXPECT_NEAR(double(mesh.points.size()), 494.0, 5.0);
  int top = 0, left = 0, right = 0;
  for (const Vec3d& p : mesh.points) {
    const bool t = inBox(p, scene.world.handles[0].select), l = inBox(p, scene.world.handles[1].select),
               r = inBox(p, scene.world.handles[2].select);
    EXPECT_LE(int(t) + int(l) + int(r), 1);  // no vertex in two handles
    if (t) {
      ++top;
      EXPECT_NEAR(p.y, 1.0, 0.05);
    }
    if (l) {
      ++left;
      EXPECT_LE(p.y, 0.4);
      EXPECT_LE(p.x, 0.45);
    }
    if (r) {
      ++right;
      EXPECT_LE(p.y, 0.4);
      EXPECT_GE(p.x, 0.55);
    }
  }
  EXPECT_GE(top, 4);
  EXPECT_GE(left, 20);
  EXPECT_GE(right, 20);
}

// ---- docs/scenes.md ---------------------------------------------------------------------

std::string docsText() { return readText(sourceDir() / "docs" / "scenes.md"); }

// The first ```json block of the docs.
std::string docsExample() {
  const std::string text = docsText();
  const std::size_t start = text.find("```json\n");
  if (start == std::string::npos) return "";
  const std::size_t body = start + 8;
  return text.substr(body, text.find("```", body) - body);
}

// First-column keys of the key table: lines starting "| `key` |".
std::set<std::string> documentedKeys() {
  std::set<std::string> keys;
  std::istringstream lines(docsText());
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("| `", 0) != 0) continue;
    const std::size_t end = line.find('`', 3);
    const std::string key = line.substr(3, end - 3);
    if (key == "Io" || key == "Parse" || key == "Scene" || key == "Usage") continue;  // error table
    keys.insert(key);
  }
  return keys;
}

// The keys the reader accepts in the object at `path` of `scene` ("" for
// the top level), read from its message for an unknown key there.
std::vector<std::string> keysAllowedAt(const std::string& scene, const std::string& path) {
  const std::string probe = path + (path.empty() ? "" : ".") + "zz_probe";
  const Failure failure = failureOf(scene, {probe + "=1"});
  EXPECT_TRUE(failure.thrown) << probe;
  const std::string marker = "(allowed here: ";
  const std::size_t at = failure.message.find(marker);
  EXPECT_NE(at, std::string::npos) << failure.message;
  if (at == std::string::npos) return {};
  std::istringstream list(failure.message.substr(at + marker.size(), failure.message.size() - at - marker.size() - 1));
  std::vector<std::string> keys;
  for (std::string key; std::getline(list >> std::ws, key, ',');) keys.push_back(key);
  return keys;
}

TEST(SceneDocs, CompleteExampleParses) {
  const std::string example = docsExample();
  ASSERT_FALSE(example.empty());
  const Scene scene = parseScene(example, "docs/scenes.md", "");
  // And it runs: its handles select vertices of the placed mesh, its
  // colliders keep clear of it.
  World world = makeSceneWorld(scene);
  EXPECT_EQ(world.handleVertices().size(), 3u);
  for (const auto& selected : world.handleVertices()) EXPECT_FALSE(selected.empty());
  EXPECT_EQ(scene.name, "example");
  EXPECT_EQ(scene.mesh.kind, MeshSource::Kind::GridBox);
  ASSERT_EQ(scene.world.handles.size(), 3u);
  EXPECT_EQ(scene.world.handles[0].select.kind, Selection::Kind::Box);
  EXPECT_EQ(scene.world.handles[1].select.kind, Selection::Kind::Sphere);
  EXPECT_EQ(scene.world.handles[2].select.kind, Selection::Kind::Ids);
  EXPECT_EQ(scene.world.handles[2].type, HandleSpec::Type::Force);
  EXPECT_EQ(scene.world.fracture.mode, FractureMode::Multi);
  EXPECT_FALSE(scene.output.restObj);
}

// Asks the reader for the keys it accepts at each object (from the unknown
// key message) and compares them with the table, both ways.
TEST(SceneDocs, KeyTableListsExactlyTheKeysTheReaderAccepts) {
  const std::string example = docsExample();
  ASSERT_FALSE(example.empty());
  struct Probe {
    const char* objectPath;  // where to add an unknown key (in the docs example)
    const char* docsPrefix;  // how the table writes that object's keys
  };
  const Probe probes[] = {
      {"", ""},
      {"mesh", "mesh."},
      {"material", "material."},
      {"solver", "solver."},
      {"fracture", "fracture."},
      {"output", "output."},
      {"handles.1", "handles[i]."},
      {"handles.0.select", "handles[i].select."},
      {"handles.0.select.box", "handles[i].select.box."},
      {"handles.1.select.sphere", "handles[i].select.sphere."},
      {"handles.1.keyframes.0", "handles[i].keyframes[k]."},
      {"transform", "transform."},
      {"transform.rotate", "transform.rotate."},
      {"initial", "initial."},
      {"contact", "contact."},
      {"colliders.0", "colliders[i]."},
      {"colliders.1", "colliders[i]."},
      {"colliders.2", "colliders[i]."},
      {"colliders.1.rotate", "colliders[i].rotate."},
      {"colliders.1.keyframes.0", "colliders[i].keyframes[k]."},
  };
  std::set<std::string> accepted;
  for (const Probe& probe : probes)
    for (const std::string& key : keysAllowedAt(example, probe.objectPath)) accepted.insert(probe.docsPrefix + key);
  const std::set<std::string> documented = documentedKeys();
  for (const std::string& key : accepted) EXPECT_TRUE(documented.count(key)) << key << " is not in docs/scenes.md";
  for (const std::string& key : documented) EXPECT_TRUE(accepted.count(key)) << key << " is documented but unknown";
}

// The complete example holds every key of the objects that have no
// alternatives (the mesh has one generator's keys, a selection one kind;
// a handle's keys are those of one of its three handles).
TEST(SceneDocs, CompleteExampleHoldsEveryKey) {
  const nlohmann::json example = nlohmann::json::parse(docsExample());
  nlohmann::json anyHandle = nlohmann::json::object();  // each handle type has keys of its own
  for (const nlohmann::json& handle : example["handles"]) anyHandle.update(handle);
  nlohmann::json anyCollider = nlohmann::json::object();  // so has each collider type
  for (const nlohmann::json& collider : example["colliders"]) anyCollider.update(collider);
  const std::vector<std::pair<std::string, const nlohmann::json*>> objects = {
      {"", &example},
      {"material", &example["material"]},
      {"solver", &example["solver"]},
      {"fracture", &example["fracture"]},
      {"output", &example["output"]},
      {"handles.1", &anyHandle},
      {"handles.1.keyframes.2", &example["handles"][1]["keyframes"][2]},
      {"transform", &example["transform"]},
      {"initial", &example["initial"]},
      {"contact", &example["contact"]},
      {"colliders.1", &anyCollider},
  };
  for (const auto& [path, object] : objects)
    for (const std::string& key : keysAllowedAt(docsExample(), path)) {
      if (path.empty() && key == "objects") continue;  // the alternative to "mesh" (tested in scene_contact_test.cpp)
      EXPECT_TRUE(object->contains(key)) << (path.empty() ? "" : path + ".") << key << " is not in the example";
    }
}

}  // namespace
}  // namespace csmfrac
