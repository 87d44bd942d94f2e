// Triangle surface readers: OBJ, STL (ascii and binary) and PLY (ascii and
// both binary byte orders). They produce the closed input surface that
// tetrahedralize() hands to TetGen, so they keep what TetGen needs:
// positions and triangles (polygons fan-triangulated), and, from OBJ, the
// texture coordinates the output carries on and the objects and materials
// csmfrac's own frames name. Everything else in these formats (normals,
// colours, groups) is skipped.
//
// This file only dispatches by extension and applies the check shared by all
// formats; each format's parser lives in its own <format>_reader.cpp.
#include <string>

#include "csmfrac/error.hpp"
#include "csmfrac/mesh_io.hpp"
#include "io/surface_readers.hpp"
#include "io/text_lines.hpp"

namespace csmfrac {

bool io::isSurfaceFile(const std::string& path) {
  const std::string extension = io::fileExtension(path);
  return extension == ".obj" || extension == ".stl" || extension == ".ply";
}

TriangleSurface readSurface(const std::string& path) {
  const std::string extension = io::fileExtension(path);
  TriangleSurface surface;
  if (extension == ".obj") surface = io::readObj(path);
  else if (extension == ".stl") surface = io::readStl(path);
  else if (extension == ".ply") surface = io::readPly(path);
  else {
    throw Error(ErrorKind::Usage, locate(path, 0, "unknown surface extension '" + extension +
                                                      "' (supported: .obj, .stl, .ply)"));
  }
  if (surface.triangles.empty()) throw Error(ErrorKind::Mesh, locate(path, 0, "no triangles in the file"));
  return surface;
}

}  // namespace csmfrac
