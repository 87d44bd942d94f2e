// Reading and writing meshes: TetGen .node/.ele, Gmsh .msh (2.2 and 4.1
// ASCII), triangle surfaces (OBJ, STL ascii/binary, PLY ascii/binary) and
// their tetrahedralization through the TetGen library. The generators are
// in csmfrac/generators.hpp (included here).
// Every reader throws csmfrac::Error naming the file and line at fault.
#pragma once

#include <string>

#include "csmfrac/generators.hpp"
#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

// A triangle soup read from a surface file (vertices merged where a format
// repeats them, e.g. STL).
struct TriangleSurface {
  std::vector<Vec3d> points;
  std::vector<Tri> triangles;
  std::string source;
  // OBJ only: the names of its "o" objects and "usemtl" materials, the line
  // of each object's first "o", and for each triangle the index of the
  // object and material it is in (kInvalidIndex before the first such line)
  // and the line of its face. Empty for other formats.
  std::vector<std::string> objects, materials;
  std::vector<std::size_t> objectLines, triangleLines;
  std::vector<uint32_t> triangleObject, triangleMaterial;
  // OBJ only: the "vt" texture coordinates, and for each triangle the vt of
  // its three corners (kInvalidIndex for a face written without them).
  // triangleTexcoords is empty when no face has any.
  std::vector<TexCoord> texcoords;
  std::vector<std::array<uint32_t, 3>> triangleTexcoords;
};

// TetGen: `path` may name the .node, the .ele, or the common base name.
// Indices may be 0- or 1-based (taken from the first node index).
RawTetMesh readTetGen(const std::string& path);
// Writes base.node and base.ele (0-based) from the valid part of `mesh`.
// `path` may end in .node or .ele (any case) or be the base name; the
// files written are those tetGenFileNames(path) names.
void writeTetGen(const TetMesh& mesh, const std::string& path);
struct TetGenFileNames {
  std::string node, ele;  // base + ".node", base + ".ele"
};
TetGenFileNames tetGenFileNames(const std::string& path);

// Gmsh ASCII 2.2 or 4.1; tetrahedra (4-node, and corners of 10-node) kept,
// all other elements ignored.
RawTetMesh readGmsh(const std::string& path);

// OBJ, STL (ascii or binary) or PLY (ascii, binary little/big endian).
TriangleSurface readSurface(const std::string& path);


// Tetrahedralizes a closed surface with the TetGen library.
// `switches` as for the tetgen program (e.g. "pq1.414a0.01"; the ones
// csmfrac accepts are listed in docs/scenes.md); "Q" is added. A surface
// that is not closed and manifold (countSurfaceEdges, csmfrac/tet_mesh.hpp)
// is refused before TetGen runs: "<source>: the surface is not closed: 4
// open edges in 1 hole". A surface with texture coordinates gets "M" too
// (no merging of coplanar facets), so that every boundary face lies inside
// one input triangle.
RawTetMesh tetrahedralize(const TriangleSurface& surface, const std::string& switches,
                          const TetGenLimits& limits = {});


// Any supported tet mesh or surface file, chosen by extension
// (.node/.ele, .msh, .obj/.stl/.ply -> tetrahedralized with `switches`).
RawTetMesh readMeshFile(const std::string& path, const std::string& switches = kDefaultTetGenSwitches,
                        const TetGenLimits& limits = {});

}  // namespace csmfrac
