// Wavefront OBJ surfaces: "v" positions and "f" faces, and the "o" object
// and "usemtl" material each face is in (csmfrac's own frames name their
// pieces and crack faces so); normals, texture coordinates and groups are
// skipped, since TetGen needs nothing but the closed boundary. Faces may refer to vertices defined later
// in the file, so positive indices are range-checked only once the whole file
// is read, and the error then points back at the face's own line.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "io/surface_readers.hpp"
#include "io/text_lines.hpp"

namespace csmfrac::io {

TriangleSurface readObj(const std::string& path) {
  TextLines in(readFileBytes(path), path, '#');
  TriangleSurface surface;
  surface.source = path;
  // Faces may name vertices defined further down, so positive indices are
  // checked once the whole file is read; triangleLines remembers where each
  // came from.
  std::vector<std::size_t>& triangleLine = surface.triangleLines;
  std::vector<uint32_t> polygon;
  uint32_t object = kInvalidIndex, material = kInvalidIndex;
  std::unordered_map<std::string, uint32_t> objectIndex, materialIndex;
  bool any = false;
  while (in.next()) {
    any = true;
    const std::string_view keyword = in.token(0);
    if (keyword == "v") {
      if (in.size() < 4 || in.size() > 5) {
        in.fail("vertex line has " + std::to_string(in.size() - 1) + " values, expected \"v x y z [w]\"");
      }
      surface.points.push_back({in.finiteReal(1, "x coordinate"), in.finiteReal(2, "y coordinate"),
                                in.finiteReal(3, "z coordinate")});
    } else if (keyword == "f") {
      if (in.size() < 4) in.fail("face with " + std::to_string(in.size() - 1) + " vertices, at least 3 needed");
      polygon.clear();
      for (std::size_t k = 1; k < in.size(); ++k) {
        // "v", "v/vt", "v//vn" and "v/vt/vn" all start with the position index.
        const std::string_view corner = in.token(k);
        const std::string_view index = corner.substr(0, corner.find('/'));
        int64_t v = 0;
        if (!parseInteger(index, v)) in.fail("malformed face vertex '" + std::string(corner) + "'");
        if (v == 0) in.fail("vertex index 0 out of range (OBJ indices start at 1)");
        // Negative indices count back from the most recent vertex.
        const int64_t resolved = v > 0 ? v - 1 : static_cast<int64_t>(surface.points.size()) + v;
        if (resolved < 0 || resolved > int64_t{UINT32_MAX}) {
          in.fail("vertex index " + std::to_string(v) + " out of range (" + std::to_string(surface.points.size()) +
                  " vertices so far)");
        }
        polygon.push_back(static_cast<uint32_t>(resolved));
      }
      addFan(polygon, surface.triangles);
      triangleLine.resize(surface.triangles.size(), in.line());
      surface.triangleObject.resize(surface.triangles.size(), object);
      surface.triangleMaterial.resize(surface.triangles.size(), material);
    } else if (keyword == "o" || keyword == "usemtl") {
      // A name may hold spaces (other tools write them); it is the rest of the line.
      std::string name;
      for (std::size_t k = 1; k < in.size(); ++k) {
        if (k > 1) name += ' ';
        name += in.token(k);
      }
      const bool isObject = keyword == "o";
      std::vector<std::string>& names = isObject ? surface.objects : surface.materials;
      auto& index = isObject ? objectIndex : materialIndex;
      const auto [it, added] = index.emplace(name, uint32_t(names.size()));
      if (added) names.push_back(name);
      if (added && isObject) surface.objectLines.push_back(in.line());
      (isObject ? object : material) = it->second;
    }
  }
  if (!any) in.fail("empty file, expected 'v' and 'f' lines");
  for (std::size_t t = 0; t < surface.triangles.size(); ++t) {
    for (uint32_t v : surface.triangles[t]) {
      if (v >= surface.points.size()) {
        failAt(path, triangleLine[t], "vertex index " + std::to_string(std::uint64_t{v} + 1) + " out of range (the file has " +
                                          std::to_string(surface.points.size()) + " vertices)");
      }
    }
  }
  return surface;
}

}  // namespace csmfrac::io
