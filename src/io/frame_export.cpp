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

std::string frameFileName(const char* stem, int frame, const char* ext) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%05d.%s", stem, frame, ext);
  return name;
}

namespace {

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
  std::vector<uint32_t> objectId(obj.objects.size());
  for (std::size_t k = 0; k < obj.objects.size(); ++k) {
    objectId[k] = pieceIdOf(obj.objects[k]);
    if (objectId[k] == kInvalidIndex) {
      const std::string& name = obj.objects[k];
      throw Error(ErrorKind::Mesh, objPath + ":" + std::to_string(obj.objectLines[k]) + ": object \"" +
                                       (name.size() > 64 ? name.substr(0, 64) + "..." : name) +
                                       "\" is not named piece_K (K a piece id): not a surface csmfrac wrote");
    }
  }
  BoundarySurface& s = frame.surface;
  s.triangles = obj.triangles;
  for (std::size_t i = 0; i < obj.triangles.size(); ++i) {
    const uint32_t object = obj.triangleObject[i], material = obj.triangleMaterial[i];
    if (object == kInvalidIndex)
      throw Error(ErrorKind::Mesh, objPath + ":" + std::to_string(obj.triangleLines[i]) +
                                       ": a face before any \"o piece_K\" line: not a surface csmfrac wrote");
    s.piece.push_back(objectId[object]);
    const bool crack = material != kInvalidIndex && obj.materials[material] == "fracture";
    s.tags.push_back(crack ? FaceTag::Crack : FaceTag::Surface);
  }
  // UVs only when every corner has one: a glTF attribute covers all vertices.
  bool everyCorner = !obj.triangleTexcoords.empty();
  for (const auto& corners : obj.triangleTexcoords)
    for (uint32_t t : corners) everyCorner = everyCorner && t != kInvalidIndex;
  if (everyCorner) {
    frame.uv.reserve(3 * obj.triangles.size());
    for (const auto& corners : obj.triangleTexcoords)
      for (uint32_t t : corners) frame.uv.push_back(obj.texcoords[t]);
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
        name == frameFileName("surface", frame, "obj"))
      out.push_back(frame);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string exportFrameGlb(const std::string& runDir, int frame, const std::string& outPath) {
  const fs::path obj = fs::path(runDir) / "frames" / frameFileName("surface", frame, "obj");
  std::error_code ec;
  if (!fs::is_regular_file(obj, ec))
    throw Error(ErrorKind::Io, obj.string() + ": no such frame in the run (the scene's output.every or " +
                                   "output.surface_obj may have left it out)");
  const SurfaceFrame surface = readSurfaceFrame(obj.string());
  // Not beside the OBJ: a run with output.glb has its own, full-precision
  // GLB there, which one made from the OBJ's 7 digits must not replace.
  std::string path = outPath;
  if (path.empty()) {
    const fs::path folder = fs::path(runDir) / "export";
    fs::create_directories(folder, ec);
    if (ec) throw Error(ErrorKind::Io, folder.string() + ": cannot create the folder: " + ec.message());
    path = (folder / frameFileName("surface", frame, "glb")).string();
  }
  requireWritableFile(path);
  const std::string glb = surfaceGlb(surface.surface, surface.positions, "csmfrac export of " + obj.string(), surface.uv);
  if (const std::string problem = glbProblem(glb); !problem.empty())
    throw Error(ErrorKind::Io, path + ": the GLB written would be invalid: " + problem);
  writeFileAtomic(path, glb);
  return path;
}

}  // namespace csmfrac
