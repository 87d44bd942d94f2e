// `csmfrac mesh info FILE` and `csmfrac mesh tetrahedralize SURFACE -o OUT` (OUT.node and OUT.ele).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "commands.hpp"
#include "csmfrac/error.hpp"
#include "csmfrac/mesh_io.hpp"

namespace csmfrac::cli {

namespace {

struct MeshArgs {
  std::string file;
  std::string out;
  std::string switches = kDefaultTetGenSwitches;
  TetGenLimits limits{600.0, 0.0, "--tetgen-seconds", "--tetgen-memory-mb"};
};

// A finite number of at least `low` (CLI11's own checks let "nan" through).
CLI::Validator atLeast(double low) {
  return CLI::Validator(
      [low](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !std::isfinite(value) || !(value >= low))
          return "must be a number of at least " + CLI::detail::to_string(low) + ", got " + text;
        return "";
      },
      "NUMBER >= " + CLI::detail::to_string(low));
}

// TetGen's budget, as options of both mesh commands.
void addTetGenLimitOptions(CLI::App* command, MeshArgs& args) {
  command->add_option("--tetgen-seconds", args.limits.seconds, "TetGen's time budget in seconds (default 600)")
      ->check(atLeast(0.001));
  command
      ->add_option("--tetgen-memory-mb", args.limits.memoryMb,
                   "TetGen's memory budget in MB (default: half of this machine's memory)")
      ->check(atLeast(kMinTetGenMemoryMb));
}

// OBJ, STL and PLY are surfaces: `mesh info` reports their own edges
// before it tetrahedralizes them.
bool isSurfaceFile(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  return extension == ".obj" || extension == ".stl" || extension == ".ply";
}

// "closed, consistently oriented", or what is wrong with the surface.
std::string closedness(const std::vector<Tri>& triangles, const SurfaceEdgeCounts& edges) {
  if (const std::string problem = surfaceEdgeProblem(edges); !problem.empty()) return problem;
  return isClosedOriented(triangles) ? "closed, consistently oriented" : "closed, not consistently oriented";
}

void printEdges(const char* label, const SurfaceEdgeCounts& edges) {
  std::printf("%-20s%zu (%zu open in %zu %s, %zu non-manifold)\n", label, edges.edges, edges.openEdges, edges.holes,
              edges.holes == 1 ? "hole" : "holes", edges.nonManifoldEdges);
}

// The surface's own lines; false when it is not closed and manifold, so
// that TetGen would refuse it.
bool printSurfaceInfo(const TriangleSurface& surface) {
  const SurfaceEdgeCounts edges = countSurfaceEdges(surface.triangles);
  std::printf("surface triangles:  %zu, %zu points (%s)\n", surface.triangles.size(), surface.points.size(),
              closedness(surface.triangles, edges).c_str());
  printEdges("surface edges:", edges);
  return surfaceEdgeProblem(edges).empty();
}

void printTetMeshInfo(const TetMesh& mesh, const BuildReport& report) {
  Vec3f lo{std::numeric_limits<float>::max(), std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
  Vec3f hi = -lo;
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (!mesh.vertexValid[v]) continue;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], mesh.restPos[v][k]);
      hi[k] = std::max(hi[k], mesh.restPos[v][k]);
    }
  }
  double minVol = std::numeric_limits<double>::max(), maxVol = 0.0;
  double minEdge = std::numeric_limits<double>::max(), maxEdge = 0.0;
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    minVol = std::min(minVol, mesh.tetRestVolume[t]);
    maxVol = std::max(maxVol, mesh.tetRestVolume[t]);
    const Tet& tet = mesh.tets[t];
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        double e = norm(mesh.restPos[tet[i]] - mesh.restPos[tet[j]]);
        minEdge = std::min(minEdge, e);
        maxEdge = std::max(maxEdge, e);
      }
  }
  BoundarySurface surface = extractBoundary(mesh);
  uint32_t pieces = 0;
  computePieces(mesh, &pieces);
  const SurfaceEdgeCounts edges = countSurfaceEdges(surface.triangles);
  double enclosed = enclosedVolume(mesh.restPos, surface.triangles);

  std::printf("vertices:           %zu (%zu unused)\n", mesh.vertexCount(), report.unusedVertices);
  std::printf("tets:               %zu (%zu re-oriented)\n", mesh.tetCount(), report.reorientedTets);
  std::printf("pieces:             %u\n", pieces);
  std::printf("volume:             %.9g (enclosed by boundary: %.9g)\n", totalRestVolume(mesh), enclosed);
  std::printf("bounding box:       [%g %g %g] - [%g %g %g]\n", lo.x, lo.y, lo.z, hi.x, hi.y, hi.z);
  std::printf("boundary triangles: %zu (%s)\n", surface.triangles.size(), closedness(surface.triangles, edges).c_str());
  printEdges("boundary edges:", edges);
  std::printf("tet volume:         min %.3g, max %.3g\n", minVol, maxVol);
  std::printf("edge length:        min %.3g, max %.3g\n", minEdge, maxEdge);
}

// A tet mesh file is reported as read; a surface first by its own edges,
// then, when it is closed, as the mesh TetGen makes of it.
int meshInfo(const MeshArgs& args) {
  RawTetMesh raw;
  if (isSurfaceFile(args.file)) {
    const TriangleSurface surface = readSurface(args.file);
    std::printf("file:               %s\n", oneLine(args.file).c_str());
    if (!printSurfaceInfo(surface)) {
      std::printf("tets:               none (TetGen needs a closed, manifold surface)\n");
      return 0;
    }
    raw = tetrahedralize(surface, args.switches, args.limits);
  } else {
    raw = readMeshFile(args.file, args.switches, args.limits);
    std::printf("file:               %s\n", oneLine(args.file).c_str());
  }
  BuildReport report;
  const TetMesh mesh = buildTetMesh(raw, 1.0, &report);
  printTetMeshInfo(mesh, report);
  return 0;
}

int meshTetrahedralize(const MeshArgs& args) {
  TriangleSurface surface = readSurface(args.file);
  RawTetMesh raw = tetrahedralize(surface, args.switches, args.limits);
  raw.source = args.file;
  TetMesh mesh = buildTetMesh(raw);  // validate before writing anything
  writeTetGen(mesh, args.out);
  const TetGenFileNames written = tetGenFileNames(args.out);
  std::printf("%s: %zu surface triangles -> %zu vertices, %zu tets (switches \"%s\"), volume %.9g, written to %s and %s\n",
              oneLine(args.file).c_str(), surface.triangles.size(), mesh.validVertexCount(), mesh.validTetCount(),
              oneLine(args.switches).c_str(), totalRestVolume(mesh), oneLine(written.node).c_str(),
              oneLine(written.ele).c_str());
  return 0;
}

}  // namespace

void addMeshCommands(CLI::App& app, Action& action) {
  CLI::App* mesh = app.add_subcommand("mesh", "Inspect and tetrahedralize meshes");
  mesh->require_subcommand(1);

  auto infoArgs = std::make_shared<MeshArgs>();
  CLI::App* info = mesh->add_subcommand("info", "Print counts, volume and checks of a mesh or surface file");
  info->add_option("file", infoArgs->file, ".node/.ele, .msh, or a surface (.obj/.stl/.ply)")->required();
  info->add_option("--switches", infoArgs->switches, "TetGen switches for surface files");
  addTetGenLimitOptions(info, *infoArgs);
  info->callback([infoArgs, &action] { action = [infoArgs] { return meshInfo(*infoArgs); }; });

  auto tetArgs = std::make_shared<MeshArgs>();
  CLI::App* tet = mesh->add_subcommand("tetrahedralize", "Tetrahedralize a closed surface with TetGen");
  tet->add_option("surface", tetArgs->file, "Surface file (.obj, .stl, .ply)")->required();
  tet->add_option("-o,--out", tetArgs->out, "Output: OUT, OUT.node or OUT.ele; writes OUT.node and OUT.ele")->required();
  tet->add_option("--switches", tetArgs->switches, "TetGen switches (default pq1.414)");
  addTetGenLimitOptions(tet, *tetArgs);
  tet->callback([tetArgs, &action] { action = [tetArgs] { return meshTetrahedralize(*tetArgs); }; });
}

}  // namespace csmfrac::cli
