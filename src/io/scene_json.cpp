// Scene schema: the keys of a scene file, their types, defaults and ranges
// (docs/scenes.md mirrors it). Text -> JSON -> --set -> these checks -> plain
// structs: no struct holds an unchecked value; each message names its key path.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <limits>

#include "csmfrac/error.hpp"
#include "csmfrac/mesh_io.hpp"
#include "csmfrac/scene.hpp"
#include "io/scene_document.hpp"
#include "io/scene_motion_json.hpp"
#include "io/scene_node.hpp"
#include "io/scene_overrides.hpp"
#include "io/text_lines.hpp"
#include "mesh/tetgen_checks.hpp"

namespace csmfrac {
namespace {
using Json = nlohmann::json;
namespace fs = std::filesystem;
using namespace scene_io;

constexpr RealRange kStiffnessRange{0.0, 1.0, true, false};   // alpha: (0, 1]
constexpr RealRange kTimeStepRange{0.0, 1.0, true, false};    // dt: (0, 1]
constexpr RealRange kDampingRange{0.0, 1000.0, false, true};  // [0, 1000)
constexpr RealRange kThresholdRange{1.0, kInf, true, true};   // gamma: (1, inf)
// kg/m^3, from aerogel-light to well past osmium; masses are floats, so 1e300
// would become inf and 1e-300 zero.
constexpr RealRange kDensityRange{1e-6, 1e9, false, false};
constexpr RealRange kYoungsRange{1.0, 1e12, false, false};  // Pa: 0 (rigid) or [1, 1e12] (diamond's)
constexpr RealRange kSnapRange{0.0, 0.45, false, false};    // snap, seat: [0, 0.45]
constexpr RealRange kUnitRange{0.0, 1.0, false, false};     // priority_ratio, run_fraction, recoil: [0, 1]
constexpr RealRange kMinPieceRange{0.0, 1000.0, false, false};  // min_piece: [0, 1000] median tet volumes
constexpr RealRange kNeckRange{0.0, 1.0, false, false};         // neck: [0, 1] cluster radii
constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
// A run keeps a few bytes of timing per frame; ten million frames (46 hours at 60 fps) stay under a gigabyte.
constexpr std::int64_t kMaxFrames = 10'000'000;
constexpr int kMaxGridCells = 1000;  // per axis; keeps a typo from allocating 10^10 tets
// In all: 2^26 tets (~1 GB of tets, 32-bit indices); makeGridBox has the same limit.
constexpr std::int64_t kMaxGridTets = std::int64_t{1} << 26;

const char* const kTetMeshExtensions[] = {".node", ".ele", ".msh"};
const char* const kSurfaceExtensions[] = {".obj", ".stl", ".ply"};

std::string lowerExtension(const std::string& file) {
  std::string ext = fs::path(file).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

template <std::size_t N>
bool isOneOf(const std::string& ext, const char* const (&list)[N]) {
  return std::any_of(std::begin(list), std::end(list), [&](const char* e) { return ext == e; });
}

std::string resolveAgainst(const std::string& baseDir, const std::string& file) {
  const fs::path path(file);
  if (path.is_absolute() || baseDir.empty()) return path.lexically_normal().string();
  return (fs::path(baseDir) / path).lexically_normal().string();
}

// ---- mesh ------------------------------------------------------------------

// The keys of a mesh TetGen makes: its switches, checked here so that the
// error names the key, and its budget.
void readTetGenKeys(const SceneNode& node, MeshSource& mesh) {
  if (auto switches = node.find("switches")) {
    mesh.switches = switches->string();
    if (const std::string why = checkTetGenSwitches(mesh.switches); !why.empty()) switches->fail(why);
  }
  if (auto v = node.find("tetgen_seconds")) mesh.tetgen.seconds = v->real(kPositive);
  if (auto v = node.find("tetgen_memory_mb")) mesh.tetgen.memoryMb = v->real({kMinTetGenMemoryMb, kInf, false, true});
}

void readMeshFileSource(const SceneNode& node, const std::string& baseDir, MeshSource& mesh) {
  const SceneNode file = node.required("file");
  const std::string name = file.nonEmptyString();
  const std::string ext = lowerExtension(name);
  const bool surface = isOneOf(ext, kSurfaceExtensions);
  if (!surface && !isOneOf(ext, kTetMeshExtensions)) {
    file.fail("\"" + name + "\" has no supported extension (.node, .ele, .msh, .obj, .stl or .ply)");
  }
  if (surface) {
    readTetGenKeys(node, mesh);
  } else {
    for (const char* key : {"switches", "tetgen_seconds", "tetgen_memory_mb"})
      node.rejectKey(key, "only used when \"file\" is a surface (.obj, .stl, .ply) to tetrahedralize");
  }
  mesh.kind = MeshSource::Kind::File;
  mesh.file = resolveAgainst(baseDir, name);
}

void readBoxExtent(const SceneNode& node, MeshSource& mesh) {
  if (auto origin = node.find("origin")) mesh.origin = origin->vec3();
  if (auto size = node.find("size")) mesh.size = size->vec3(kPositive);
}

MeshSource readMesh(const SceneNode& node, const std::string& baseDir) {
  node.expectObject({"file", "switches", "tetgen_seconds", "tetgen_memory_mb", "generator", "edge", "origin", "size",
                     "cells", "reorder"});
  bool reorder = false;
  if (auto v = node.find("reorder")) reorder = v->choice<bool>({{"none", false}, {"morton", true}});
  const bool hasFile = node.has("file");
  const bool hasGenerator = node.has("generator");
  if (hasFile == hasGenerator) {
    node.fail(hasFile ? "give either \"file\" or \"generator\", not both"
                      : "needs \"file\" or \"generator\" (\"single_tet\", \"grid_box\" or \"tetgen_box\")");
  }
  MeshSource mesh;
  if (hasFile) {
    for (const char* key : {"edge", "origin", "size", "cells"}) {
      node.rejectKey(key, "only used with \"generator\", not with \"file\"");
    }
    readMeshFileSource(node, baseDir, mesh);
    mesh.reorderMorton = reorder;
    return mesh;
  }
  const SceneNode generator = node.required("generator");
  mesh.kind = generator.choice<MeshSource::Kind>({{"single_tet", MeshSource::Kind::SingleTet},
                                                  {"grid_box", MeshSource::Kind::GridBox},
                                                  {"tetgen_box", MeshSource::Kind::TetGenBox}});
  const std::string why = "is not used by generator \"" + generator.string() + "\"";
  switch (mesh.kind) {
    case MeshSource::Kind::SingleTet:
      for (const char* key : {"origin", "size", "cells", "switches", "tetgen_seconds", "tetgen_memory_mb"})
        node.rejectKey(key, why);
      if (auto edge = node.find("edge")) mesh.edgeLength = edge->real(kPositive);
      break;
    case MeshSource::Kind::GridBox:
      for (const char* key : {"edge", "switches", "tetgen_seconds", "tetgen_memory_mb"}) node.rejectKey(key, why);
      readBoxExtent(node, mesh);
      if (auto cells = node.find("cells")) {
        if (!cells->json().is_array() || cells->json().size() != 3) {
          cells->fail("expected an array of 3 integers, got " + describeJsonValue(cells->json()));
        }
        const std::vector<SceneNode> counts = cells->elements();
        for (int axis = 0; axis < 3; ++axis) mesh.cells[axis] = counts[axis].integer(1, kMaxGridCells);
        const std::int64_t tets = std::int64_t{6} * mesh.cells[0] * mesh.cells[1] * mesh.cells[2];
        if (tets > kMaxGridTets) {
          cells->fail(cells->json().dump() + " gives " + std::to_string(tets) +
                      " tetrahedra (6 per cell), more than the limit of " + std::to_string(kMaxGridTets));
        }
      }
      break;
    case MeshSource::Kind::TetGenBox:
      for (const char* key : {"edge", "cells"}) node.rejectKey(key, why);
      readBoxExtent(node, mesh);
      mesh.switches = kDefaultTetGenSwitches;
      readTetGenKeys(node, mesh);
      break;
    case MeshSource::Kind::File:
      break;
  }
  mesh.reorderMorton = reorder;
  return mesh;
}

// ---- simulation settings -----------------------------------------------------
MaterialSettings readMaterial(const SceneNode& node) {
  node.expectObject({"density", "alpha", "iterations", "damping", "youngs_modulus"});
  MaterialSettings material;
  if (auto v = node.find("density")) material.density = v->real(kDensityRange);
  if (auto v = node.find("alpha")) material.alpha = v->real(kStiffnessRange);
  if (auto v = node.find("iterations")) material.iterations = v->integer(1, 10000);
  if (auto v = node.find("damping")) material.damping = v->real(kDampingRange);
  if (auto v = node.find("youngs_modulus")) material.youngsModulus = v->realOrZero(kYoungsRange);
  return material;
}

Backend readBackend(const SceneNode& node) {
  if (node.json().is_string() && node.string() == "cuda")
    node.fail("there is no CUDA backend; the GPU backend is \"vulkan\" (docs/gpu.md)");
  return node.choice<Backend>({{toString(Backend::Cpu), Backend::Cpu},
                               {toString(Backend::Vulkan), Backend::Vulkan},
                               {toString(Backend::Auto), Backend::Auto}});
}

SolverSettings readSolver(const SceneNode& node) {
  node.expectObject({"sweep", "backend", "gpu", "dt", "gravity", "threads", "substeps", "rotation_iterations",
                     "cold_rotation_iterations", "damping", "chebyshev_rho"});
  SolverSettings solver;
  if (auto v = node.find("sweep")) {
    solver.sweep = v->choice<SweepType>({{toString(SweepType::GaussSeidel), SweepType::GaussSeidel},
                                         {toString(SweepType::Jacobi), SweepType::Jacobi},
                                         {toString(SweepType::ColoredGaussSeidel), SweepType::ColoredGaussSeidel}});
  }
  if (auto v = node.find("backend")) solver.backend = readBackend(*v);
  if (auto v = node.find("gpu")) solver.gpu = v->integer(0, 63);
  if (auto v = node.find("dt")) solver.dtSeconds = v->real(kTimeStepRange);
  if (auto v = node.find("gravity")) solver.gravity = v->vec3();
  if (auto v = node.find("threads")) solver.threads = v->integer(1, 256);
  if (auto v = node.find("substeps")) solver.substeps = v->integer(1, 1000);
  if (auto v = node.find("rotation_iterations")) solver.rotationIterations = v->integer(1, 100);
  if (auto v = node.find("cold_rotation_iterations")) solver.coldRotationIterations = v->integer(1, 1000);
  if (auto v = node.find("damping")) solver.damping = v->real(kDampingRange);
  if (auto v = node.find("chebyshev_rho")) solver.chebyshevRho = v->real({0.0, 0.99999, false, false});
  return solver;
}

FractureSettings readFracture(const SceneNode& node) {
  node.expectObject({"enabled", "mode", "max_per_step", "cooldown_steps", "threshold", "snap", "seat", "priority_ratio", "min_piece", "run", "run_fraction", "recoil", "neck"});
  FractureSettings fracture;
  if (auto v = node.find("enabled")) fracture.enabled = v->boolean();
  if (auto v = node.find("mode"))
    fracture.mode = v->choice<FractureMode>({{toString(FractureMode::Thesis), FractureMode::Thesis},
                                             {toString(FractureMode::Multi), FractureMode::Multi}});
  if (auto v = node.find("max_per_step")) fracture.maxPerStep = v->integer(1, 1000);
  if (auto v = node.find("cooldown_steps")) fracture.cooldownSteps = v->integer(0, 100000);
  if (auto v = node.find("threshold")) fracture.threshold = v->real(kThresholdRange);
  if (auto v = node.find("snap")) fracture.snap = v->real(kSnapRange);
  if (auto v = node.find("seat")) fracture.seat = v->real(kSnapRange);
  if (auto v = node.find("priority_ratio")) fracture.priorityRatio = v->real(kUnitRange);
  if (auto v = node.find("min_piece")) fracture.minPiece = v->real(kMinPieceRange);
  if (auto v = node.find("run")) fracture.run = v->boolean();
  if (auto v = node.find("run_fraction")) fracture.runFraction = v->real(kUnitRange);
  if (auto v = node.find("recoil")) fracture.recoil = v->real(kUnitRange);
  if (auto v = node.find("neck")) fracture.neck = v->real(kNeckRange);
  return fracture;
}

// ---- scene -------------------------------------------------------------------

std::string defaultOutputDir(const std::string& sceneName) { return "out/" + sceneName; }

OutputSettings readOutput(const SceneNode& node, const std::string& sceneName) {
  node.expectObject({"dir", "every", "surface_obj", "rest_obj", "vtu", "glb", "uv", "format"});
  OutputSettings output;
  output.dir = defaultOutputDir(sceneName);
  if (auto v = node.find("dir")) output.dir = v->nonEmptyString();
  if (auto v = node.find("every")) output.every = v->integer(1, kIntMax);
  const std::pair<const char*, bool*> files[] = {{"surface_obj", &output.surfaceObj}, {"rest_obj", &output.restObj},
                                                  {"vtu", &output.vtu}, {"glb", &output.glb}, {"uv", &output.uv}};
  for (const auto& [key, flag] : files)
    if (auto v = node.find(key)) *flag = v->boolean();
  if (auto v = node.find("format"))
    output.format = v->choice<VtuEncoding>({{"binary", VtuEncoding::Binary}, {"ascii", VtuEncoding::Ascii}});
  return output;
}

// The name becomes the default output folder "out/<name>", so it must be one
// path component.
std::string readName(const SceneNode& node) {
  const std::string name = node.nonEmptyString();
  if (name.find_first_of("/\\") != std::string::npos || name == "." || name == "..") {
    node.fail("\"" + name + "\" must be a single folder name (no '/', '\\', \".\" or \"..\")");
  }
  return name;
}

std::string defaultName(const std::string& sourceName) {
  const std::string stem = fs::path(sourceName).stem().string();
  return stem.empty() ? "scene" : stem;
}

// "objects": each with its own mesh, placement, initial motion and
// handles (appended to the world's, names unique over all of them).
void readObjects(const SceneNode& node, const std::string& baseDir, Scene& scene) {
  const std::vector<SceneNode> elements = node.elements();
  if (elements.empty()) node.fail("must list at least one object");
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const SceneNode& e = elements[i];
    e.expectObject({"name", "mesh", "transform", "initial", "material", "fracture", "handles"});
    SceneObject object;
    object.name = "object" + std::to_string(i);
    if (auto v = e.find("name")) object.name = v->nonEmptyString();
    for (std::size_t j = 0; j < scene.objects.size(); ++j)
      if (scene.objects[j].name == object.name)
        e.failAt("name", "\"" + object.name + "\" is already the name of " + node.childPath(std::to_string(j)));
    object.mesh = readMesh(e.required("mesh", "give \"file\" or \"generator\""), baseDir);
    if (object.mesh.reorderMorton) e.failAt("mesh", "\"reorder\" is not available for objects (only a single mesh)");
    if (auto v = e.find("transform")) object.transform = readPlacement(*v);
    if (auto v = e.find("initial")) object.initial = readInitialMotion(*v);
    if (auto v = e.find("material")) {
      v->expectObject({"density", "youngs_modulus"});
      if (auto d = v->find("density")) object.material.density = d->real(kDensityRange);
      if (auto y = v->find("youngs_modulus")) object.material.youngsModulus = y->realOrZero(kYoungsRange);
    }
    if (auto v = e.find("fracture")) {
      v->expectObject({"enabled", "threshold"});
      if (auto b = v->find("enabled")) object.material.breakable = b->boolean();
      if (auto t = v->find("threshold")) object.material.threshold = t->real(kThresholdRange);
    }
    if (auto v = e.find("handles"))
      for (HandleSpec& h : readHandles(*v, object.name + ".")) {
        for (const HandleSpec& other : scene.world.handles)
          if (other.name == h.name)
            v->fail("handle name \"" + h.name + "\" is used by another object (names are unique in a scene)");
        object.handles.push_back(scene.world.handles.size());
        scene.world.handles.push_back(std::move(h));
      }
    scene.objects.push_back(std::move(object));
  }
  scene.mesh = scene.objects.front().mesh;
}

// solver.backend "vulkan" runs what the GPU backend has: the Jacobi and
// coloured sweeps, rigid or compliant ("auto" falls back to the CPU for the
// sequential sweep).
void checkGpuBackend(const SceneNode& root, const Scene& scene) {
  if (scene.world.solver.backend != Backend::Vulkan) return;
  const SceneNode solver = root.required("solver");
  if (scene.world.solver.sweep == SweepType::GaussSeidel)
    solver.failAt("backend", "\"vulkan\" runs the \"jacobi\" and \"gauss_seidel_colored\" sweeps, not the sequential "
                             "\"gauss_seidel\"; set solver.sweep to one of them (or use \"auto\", which runs "
                             "\"gauss_seidel\" on the CPU)");
}

Scene readScene(const Json& document, const std::string& sourceName, const std::string& baseDir) {
  const SceneNode root(document, "", sourceName);
  if (!document.is_object()) root.fail("expected a JSON object at the top level, got " + describeJsonValue(document));
  root.expectObject({"name", "description", "frames", "mesh", "objects", "transform", "initial", "material", "solver",
                     "fracture", "handles", "colliders", "contact", "output"});
  Scene scene;
  scene.name = defaultName(sourceName);
  if (auto v = root.find("name")) scene.name = readName(*v);
  if (auto v = root.find("description")) scene.description = v->string();
  if (auto v = root.find("frames")) scene.frames = int(v->integer(1, kMaxFrames));
  if (auto objects = root.find("objects")) {
    for (const char* key : {"mesh", "transform", "initial", "handles"})
      root.rejectKey(key, "goes in each object of \"objects\" (give either \"mesh\" or \"objects\")");
    readObjects(*objects, baseDir, scene);
  } else {
    scene.mesh = readMesh(root.required("mesh", "give \"file\" or \"generator\" (or \"objects\")"), baseDir);
  }
  if (auto v = root.find("material")) scene.world.material = readMaterial(*v);
  if (auto v = root.find("solver")) scene.world.solver = readSolver(*v);
  if (auto v = root.find("fracture")) scene.world.fracture = readFracture(*v);
  if (!root.has("objects")) {
    if (auto v = root.find("handles")) scene.world.handles = readHandles(*v);
    if (auto v = root.find("transform")) scene.transform = readPlacement(*v);
    if (auto v = root.find("initial")) scene.world.initial = readInitialMotion(*v);
  }
  if (auto v = root.find("colliders")) scene.world.colliders = readColliders(*v);
  if (auto v = root.find("contact")) scene.world.contact = readContact(*v);
  checkGpuBackend(root, scene);
  scene.output.dir = defaultOutputDir(scene.name);
  if (auto v = root.find("output")) scene.output = readOutput(*v, scene.name);
  return scene;
}

}  // namespace

Scene parseScene(const std::string& jsonText, const std::string& sourceName, const std::string& baseDir,
                 const std::vector<std::string>& overrides) {
  Json document = scene_io::parseSceneDocument(jsonText, sourceName);
  scene_io::applySceneOverrides(document, overrides, sourceName);
  return readScene(document, sourceName, baseDir);
}

Scene loadScene(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string baseDir = fs::path(path).parent_path().string();
  Scene scene = parseScene(io::readFileBytes(path, "the scene file"), path, baseDir, overrides);
  scene.path = path;
  return scene;
}

}  // namespace csmfrac
