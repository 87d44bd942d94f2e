// Turns a validated MeshSource into a raw mesh. The readers and generators
// name their own file and line; for a scene file we add which scene asked,
// because "data/cube494.node: cannot open" alone does not say who wanted it.

#include "csmfrac/error.hpp"
#include "csmfrac/mesh_io.hpp"
#include "csmfrac/scene.hpp"

namespace csmfrac {
namespace {

const char* switchesOrDefault(const std::string& switches) {
  return switches.empty() ? kDefaultTetGenSwitches : switches.c_str();
}

RawTetMesh buildSource(const MeshSource& mesh) {
  switch (mesh.kind) {
    case MeshSource::Kind::File:
      return readMeshFile(mesh.file, switchesOrDefault(mesh.switches));
    case MeshSource::Kind::SingleTet:
      return makeSingleTet(mesh.edgeLength);
    case MeshSource::Kind::GridBox:
      return makeGridBox(mesh.origin, mesh.size, mesh.cells[0], mesh.cells[1], mesh.cells[2]);
    case MeshSource::Kind::TetGenBox:
      return makeTetGenBox(mesh.origin, mesh.size, switchesOrDefault(mesh.switches));
  }
  throw Error(ErrorKind::Usage, "loadSceneMesh: unknown mesh source kind");
}

}  // namespace

RawTetMesh loadSceneMesh(const Scene& scene) {
  if (scene.path.empty()) return buildSource(scene.mesh);
  try {
    return buildSource(scene.mesh);
  } catch (const Error& e) {
    const char* key = scene.mesh.kind == MeshSource::Kind::File ? "mesh.file" : "mesh";
    throw Error(e.kind(), scene.path + ": " + key + ": " + e.what());
  }
}

}  // namespace csmfrac
