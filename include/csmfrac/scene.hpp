// Scene files (JSON, docs/scenes.md): parsed into plain description structs
// first, validated with errors that name the key path, and turned into a
// mesh and a World second.
#pragma once

#include <string>
#include <vector>

#include "csmfrac/export.hpp"
#include "csmfrac/generators.hpp"
#include "csmfrac/settings.hpp"
#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

struct MeshSource {
  enum class Kind { File, SingleTet, GridBox, TetGenBox };
  Kind kind = Kind::File;
  std::string file;      // File: resolved against the scene's folder
  std::string switches;  // File (surfaces) and TetGenBox
  TetGenLimits tetgen;   // File (surfaces) and TetGenBox: TetGen's budget
  double edgeLength = 1.0;              // SingleTet
  Vec3d origin{0, 0, 0}, size{1, 1, 1};  // GridBox, TetGenBox
  int cells[3] = {4, 4, 4};              // GridBox
  bool reorderMorton = false;            // renumber the vertices along a Morton curve at load
};

struct OutputSettings {
  std::string dir;         // default: out/<scene name>, relative to the working directory
  int every = 1;           // write every Nth frame (the last frame always)
  bool surfaceObj = true;  // frames/surface_NNNNN.obj
  bool restObj = true;     // frames/rest_surface_NNNNN.obj
  bool vtu = true;         // frames/tets_NNNNN.vtu + series.pvd
  bool glb = false;        // frames/surface_NNNNN.glb (binary glTF 2.0)
  bool uv = true;          // texture coordinates in the surface OBJ and GLB (TexcoordSource, export.hpp)
  VtuEncoding format = VtuEncoding::Binary;  // "binary" or "ascii": how the VTU frames hold their arrays
};

// Where the mesh is put in the world: scaled and turned about the origin of
// its own coordinates, then moved. Everything else in a scene (selections, pivots,
// colliders) is in world coordinates, after this placement.
struct Placement {
  Vec3d translate{};
  AxisAngle rotate;
  double scale = 1.0;  // uniform, > 0
  bool identity() const {
    return scale == 1.0 && rotate.degrees == 0.0 && translate.x == 0.0 && translate.y == 0.0 && translate.z == 0.0;
  }
};

// One object of a scene of several ("objects"): its own mesh, placement
// and initial motion; its handles are in WorldSettings::handles, their
// selections limited to its vertices when the meshes are loaded.
struct SceneObject {
  std::string name;
  MeshSource mesh;
  Placement transform;
  InitialMotion initial;
  ObjectMaterial material;           // its own density, modulus and fracture, where given
  std::vector<std::size_t> handles;  // indices into WorldSettings::handles
};

struct Scene {
  std::string path;  // file the scene came from ("" for text)
  std::string name;
  std::string description;
  MeshSource mesh;  // the single-object form (with objects: the first object's)
  Placement transform;
  std::vector<SceneObject> objects;  // empty: one object, `mesh` and `transform`
  WorldSettings world;
  int frames = 300;
  OutputSettings output;
};

// Overrides are "key.path=value"; the value is read as JSON when it parses
// (numbers, true/false, arrays, quoted strings) and as a bare string otherwise.
// Array elements are addressed by index: "handles.1.keyframes.0.t=0.5".
Scene loadScene(const std::string& path, const std::vector<std::string>& overrides = {});
Scene parseScene(const std::string& jsonText, const std::string& sourceName,
                 const std::string& baseDir, const std::vector<std::string>& overrides = {});

// Builds the raw mesh the scene asks for (reads the file or runs the
// generator), renumbered along a Morton curve when mesh.reorder is
// "morton"; `newIds`, when given, gets the new id of every vertex of the
// source (empty when nothing was renumbered); `inputSurface`, when given,
// gets the surface file the mesh was tetrahedralized from (left as it was
// for any other source).
// With objects, their meshes are placed and put one after the other (no
// input surface is given back), and `objectStarts`, when given, gets the
// first vertex of each (and the vertex count last).
RawTetMesh loadSceneMesh(const Scene& scene, std::vector<uint32_t>* newIds = nullptr,
                         TriangleSurface* inputSurface = nullptr, std::vector<uint32_t>* objectStarts = nullptr);

// The scene's world settings for its loaded mesh: handles that select
// vertex ids (the source's numbering) get the ids of the renumbered mesh;
// with objects (`objectStarts` from loadSceneMesh), each object's handles
// select only its vertices and its initial motion moves only them.
WorldSettings sceneWorldSettings(const Scene& scene, const std::vector<uint32_t>& newIds,
                                 const std::vector<uint32_t>& objectStarts = {});

}  // namespace csmfrac
