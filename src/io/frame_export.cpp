// Reading back a run's frames (csmfrac's own surface OBJs) and writing them
// in another format: `csmfrac export RUN --glb --frame N`.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "csmfrac/error.hpp"
#include "csmfrac/export.hpp"
#include "csmfrac/mesh_io.hpp"

namespace csmfrac {

namespace fs = std::filesystem;

namespace {

std::string surfaceObjName(int frame, const char* ext) {
  char name[64];
  std::snprintf(name, sizeof name, "surface_%05d.%s", frame, ext);
  return name;
}

// K of "piece_K", or kInvalidIndex.
uint32_t pieceIdOf(const std::string& name) {
  if (name.rfind("piece_", 0) != 0 || name.size() == 6 || name.size() > 16) return kInvalidIndex;
  uint64_t id = 0;
  for (std::size_t i = 6; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return kInvalidIndex;
    id = id * 10 + uint64_t(name[i] - '0');
  }
  return id < kInvalidIndex ? uint32_t(id) : kInvalidIndex;
}

}  // namespace

SurfaceFrame readSurfaceFrame(const std::string& objPath) {
  const TriangleSurface obj = readSurface(objPath);
  SurfaceFrame frame;
  frame.positions.reserve(obj.points.size());
  for (const Vec3d& p : obj.points) frame.positions.push_back(p.cast<float>());
  if (obj.triangleObject.size() != obj.triangles.size())
    throw Error(ErrorKind::Mesh, objPath + ": not a csmfrac surface OBJ (no \"o piece_K\" objects)");
  std::vector<uint32_t> objectId(obj.objects.size());
  for (std::size_t k = 0; k < obj.objects.size(); ++k) {
    objectId[k] = pieceIdOf(obj.objects[k]);
    if (objectId[k] == kInvalidIndex)
      throw Error(ErrorKind::Mesh, objPath + ": object \"" + obj.objects[k] + "\" is not named piece_K (K a piece id)");
  }
  BoundarySurface& s = frame.surface;
  s.triangles = obj.triangles;
  for (std::size_t i = 0; i < obj.triangles.size(); ++i) {
    const uint32_t object = obj.triangleObject[i], material = obj.triangleMaterial[i];
    if (object == kInvalidIndex)
      throw Error(ErrorKind::Mesh, objPath + ": triangle " + std::to_string(i + 1) + " comes before any \"o piece_K\" line");
    s.piece.push_back(objectId[object]);
    const bool crack = material != kInvalidIndex && obj.materials[material] == "fracture";
    s.tags.push_back(crack ? FaceTag::Crack : FaceTag::Surface);
  }
  return frame;
}

std::vector<int> runSurfaceFrames(const std::string& runDir) {
  const fs::path frames = fs::path(runDir) / "frames";
  std::error_code ec;
  if (!fs::is_directory(frames, ec))
    throw Error(ErrorKind::Io, runDir + ": not a run folder (it has no frames/ folder; csmfrac run --out makes one)");
  std::vector<int> out;
  for (const auto& entry : fs::directory_iterator(frames, ec)) {
    const std::string name = entry.path().filename().string();
    int frame = 0;
    char tail[8] = {};
    if (std::sscanf(name.c_str(), "surface_%d.%7s", &frame, tail) == 2 && std::string(tail) == "obj" &&
        name == surfaceObjName(frame, "obj"))
      out.push_back(frame);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string exportFrameGlb(const std::string& runDir, int frame, const std::string& outPath) {
  const fs::path obj = fs::path(runDir) / "frames" / surfaceObjName(frame, "obj");
  std::error_code ec;
  if (!fs::is_regular_file(obj, ec))
    throw Error(ErrorKind::Io, obj.string() + ": no such frame in the run (the scene's output.every or " +
                                   "output.surface_obj may have left it out)");
  const SurfaceFrame surface = readSurfaceFrame(obj.string());
  const std::string path = outPath.empty() ? (fs::path(runDir) / "frames" / surfaceObjName(frame, "glb")).string() : outPath;
  requireWritableFile(path);
  const std::string glb = surfaceGlb(surface.surface, surface.positions, "csmfrac export of " + obj.string());
  if (const std::string problem = glbProblem(glb); !problem.empty())
    throw Error(ErrorKind::Io, path + ": the GLB written would be invalid: " + problem);
  writeFileAtomic(path, glb);
  return path;
}

}  // namespace csmfrac
