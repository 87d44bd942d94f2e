// Wavefront OBJ surfaces: "v" positions, "vt" texture coordinates and "f"
// faces, and the "o" object and "usemtl" material each face is in (csmfrac's
// own frames name their pieces and crack faces so); normals and groups are
// skipped, since TetGen needs nothing but the closed boundary and csmfrac
// computes its own shading normals. Faces may refer to vertices defined
// later in the file, so positive indices are range-checked only once the
// whole file is read, and the error then points back at the face's own line.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "io/surface_readers.hpp"
#include "io/text_lines.hpp"

namespace csmfrac::io {

namespace {

// An OBJ index ("3", or "-1" for the most recent) of a `what` ("vertex",
// "texture coordinate"; `plural` its plural), `count` of them defined so far, made 0-based.
// Positive ones past `count` may still be defined further down: the caller
// checks them once the whole file is read.
uint32_t resolveIndex(TextLines& in, std::string_view corner, std::string_view index, std::size_t count,
                      const char* what, const char* plural) {
  int64_t v = 0;
  if (!parseInteger(index, v)) in.fail("malformed face vertex '" + std::string(corner) + "'");
  if (v == 0) in.fail(std::string(what) + " index 0 out of range (OBJ indices start at 1)");
  const int64_t resolved = v > 0 ? v - 1 : static_cast<int64_t>(count) + v;
  // kInvalidIndex itself marks a missing texture coordinate, so it is out too.
  if (resolved < 0 || resolved >= int64_t{UINT32_MAX}) {
    in.fail(std::string(what) + " index " + std::to_string(v) + " out of range (" + std::to_string(count) + " " + plural +
            " so far)");
  }
  return static_cast<uint32_t>(resolved);
}

// An "f" line's polygon, as a fan of triangles, with its corners' texture
// coordinates where it has them ("v", "v/vt", "v//vn" and "v/vt/vn").
void readFace(TextLines& in, TriangleSurface& surface, std::vector<uint32_t>& polygon,
              std::vector<uint32_t>& polygonUv) {
  if (in.size() < 4) in.fail("face with " + std::to_string(in.size() - 1) + " vertices, at least 3 needed");
  polygon.clear();
  polygonUv.clear();
  for (std::size_t k = 1; k < in.size(); ++k) {
    const std::string_view corner = in.token(k);
    const std::size_t slash = corner.find('/');
    polygon.push_back(resolveIndex(in, corner, corner.substr(0, slash), surface.points.size(), "vertex", "vertices"));
    const std::size_t slash2 = slash == std::string_view::npos ? slash : corner.find('/', slash + 1);
    const std::string_view uv =
        slash == std::string_view::npos ? std::string_view{} : corner.substr(slash + 1, slash2 - slash - 1);
    polygonUv.push_back(uv.empty() ? kInvalidIndex
                                   : resolveIndex(in, corner, uv, surface.texcoords.size(), "texture coordinate",
                                                  "texture coordinates"));
  }
  const std::size_t before = surface.triangles.size();
  addFan(polygon, surface.triangles);
  // The per-triangle list starts with the first face that has a vt.
  const bool anyUv = std::any_of(polygonUv.begin(), polygonUv.end(), [](uint32_t t) { return t != kInvalidIndex; });
  if (!anyUv && surface.triangleTexcoords.empty()) return;
  surface.triangleTexcoords.resize(before, {kInvalidIndex, kInvalidIndex, kInvalidIndex});
  addFan(polygonUv, surface.triangleTexcoords);
}

}  // namespace

TriangleSurface readObj(const std::string& path) {
  TextLines in(readFileBytes(path), path, '#');
  TriangleSurface surface;
  surface.source = path;
  // Faces may name vertices defined further down, so positive indices are
  // checked once the whole file is read; triangleLines remembers where each
  // came from.
  std::vector<std::size_t>& triangleLine = surface.triangleLines;
  std::vector<uint32_t> polygon, polygonUv;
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
    } else if (keyword == "vt") {
      if (in.size() < 2 || in.size() > 4) {
        in.fail("texture coordinate line has " + std::to_string(in.size() - 1) + " values, expected \"vt u [v [w]]\"");
      }
      const double u = in.finiteReal(1, "u coordinate"), v = in.size() > 2 ? in.finiteReal(2, "v coordinate") : 0.0;
      if (std::fabs(u) > std::numeric_limits<float>::max() || std::fabs(v) > std::numeric_limits<float>::max())
        in.fail("texture coordinate out of range (at most 3.4e38 in size, a float's limit)");
      surface.texcoords.push_back({float(u), float(v)});
    } else if (keyword == "f") {
      readFace(in, surface, polygon, polygonUv);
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
    if (t >= surface.triangleTexcoords.size()) continue;
    for (uint32_t v : surface.triangleTexcoords[t]) {
      if (v != kInvalidIndex && v >= surface.texcoords.size()) {
        failAt(path, triangleLine[t], "texture coordinate index " + std::to_string(std::uint64_t{v} + 1) +
                                          " out of range (the file has " + std::to_string(surface.texcoords.size()) +
                                          " texture coordinates)");
      }
    }
  }
  if (!surface.triangleTexcoords.empty())
    surface.triangleTexcoords.resize(surface.triangles.size(), {kInvalidIndex, kInvalidIndex, kInvalidIndex});
  return surface;
}

}  // namespace csmfrac::io
