// Surface -> tet mesh through the TetGen library (see tetgen_bridge.cpp), and
// the reader that picks a format from a file's extension.
#include <filesystem>
#include <string>

#include "csmfrac/error.hpp"
#include "csmfrac/mesh_io.hpp"
#include "mesh/tetgen_bridge.hpp"
#include "io/surface_readers.hpp"
#include "io/text_lines.hpp"

namespace csmfrac {

RawTetMesh tetrahedralize(const TriangleSurface& surface, const std::string& switches, const TetGenLimits& limits) {
  std::vector<std::vector<uint32_t>> facets;
  facets.reserve(surface.triangles.size());
  for (const Tri& tri : surface.triangles) facets.push_back({tri[0], tri[1], tri[2]});
  // TetGen merges coplanar facets unless told not to (M), and then may lay a
  // boundary face across two input triangles; with UVs, each must stay
  // inside one, whose UVs it takes (TexcoordSource).
  std::string all = switches;
  if (!surface.triangleTexcoords.empty() && all.find('M') == std::string::npos) all += 'M';
  return tetrahedralizePolygons(surface.points, facets, all, surface.source, limits);
}

RawTetMesh readMeshFile(const std::string& path, const std::string& switches, const TetGenLimits& limits) {
  const std::string extension = io::fileExtension(path);
  if (extension == ".node" || extension == ".ele") return readTetGen(path);
  if (extension == ".msh") return readGmsh(path);
  if (io::isSurfaceFile(path)) return tetrahedralize(readSurface(path), switches, limits);
  // readTetGen accepts a base name ("cube.1" as tetgen names its output);
  // allow it here too when the .node file exists.
  if (std::filesystem::exists(path + ".node")) return readTetGen(path);
  throw Error(ErrorKind::Usage,
              locate(path, 0, "unsupported mesh file extension '" + extension +
                                  "' (supported: .node, .ele, .msh, .obj, .stl, .ply)"));
}

}  // namespace csmfrac
